"""Running a team in the simulated fleet, for tests/sim/test_sim_teams.py and
bench/bench_teams.py: the real generated programs (the Shield-Bot's firmware in
simavr, the EV3's program on python-ev3dev2) compiled once, run under any number
of network seeds in this process, and read back robot by robot."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from commonlang.sim.fleet import plan_fleet, run_fleet

ROOT = Path(__file__).resolve().parents[2]
RELAY = ROOT / "examples" / "Relay.commonlang"
CROSSING = ROOT / "tests" / "sim" / "fixtures" / "Crossing.commonlang"
DETOUR = ROOT / "tests" / "sim" / "fixtures" / "Detour.commonlang"


def scenario(folder: Path, text: str) -> Path:
    path = folder / "team.toml"
    path.write_text(text, encoding="utf-8")
    return path


class TeamRun:
    """One fleet run's events, by robot configuration ('EV3_1')."""

    def __init__(self, fleet):
        self.fleet = fleet
        self.events = {name.split("/")[1]: run.events for name, run in
                       zip(fleet.names, fleet.runs)}

    def lines(self, robot, source=None) -> list:
        """(t_ms, 'name detail') of a robot's events, of one source if given."""
        return [(e.t_ms, f"{e.name} {e.detail}".rstrip()) for e in self.events[robot]
                if source is None or e.source == source]

    def first(self, robot, source, text) -> float | None:
        return next((t for t, line in self.lines(robot, source) if line.startswith(text)),
                    None)

    def calls(self, robot) -> list:
        return [line for _, line in self.lines(robot, "meta")
                if line.split(" ")[0] in ("GoTo", "PickUp", "PutDown")]


def run_team(script: Path, scenario_path: Path, seeds=(0,)) -> list:
    """A TeamRun per seed, the programs compiled once."""
    plan = plan_fleet(script, scenario_path)
    return [TeamRun(run_fleet(dataclasses.replace(plan, seed=seed))) for seed in seeds]


def relay_completed(run: TeamRun) -> float | None:
    """When the Relay's hand-over had completed: the Shield-Bot's hand-over
    acknowledged and its goal over (its next Idle), the EV3 has put the cup down in
    the office; None if any of that is missing."""
    acked = run.first("ShieldBot1", "team", "handover g1handover1#1 acknowledged by")
    put = run.first("EV3_1", "meta", "PutDown 3 2")
    if acked is None or put is None:
        return None
    idle = next((t for t, line in run.lines("ShieldBot1", "meta")
                 if line.startswith("Idle") and t > acked), None)
    return None if idle is None else max(idle, put)
