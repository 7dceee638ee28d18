"""The runs of a sweep, and one run on colc's own simulator functions.

make_runs() turns a Sweep into RunSpecs: each run's number, seed, drawn values and
scenario text (written to DIR/scenarios/run-NNNN.toml, the file its replay
command reads). execute_run() is what a Dask worker (or the serial loop) does with
one: plan the compiled script against that scenario (sim.simulator.plan or
sim.fleet.plan_fleet, the functions `colc sim` calls), run it, write the trace as
`colc sim --trace` would, and check every property on it.
"""

from __future__ import annotations

import shlex
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.sim.scenario import load_scenario
from commonlang.sweep import parameters as params
from commonlang.sweep.properties import Outcome, check, read_trace
from commonlang.sweep.scenario_toml import scenario_text

if TYPE_CHECKING:
    from commonlang.sim.fleet import FleetPlan, FleetRun
    from commonlang.sim.simulator import CompiledScript, Plan, SimRun
    from commonlang.sweep.properties import Property
    from commonlang.sweep.sweep_file import Sweep


@dataclass(frozen=True)
class RunSpec:
    """One run of one script: everything a worker needs, nothing it must read."""

    number: int                 # 1-based, the same for every script of the sweep
    script: str                 # the script's path, as given
    seed: int
    values: tuple[tuple[str, Any], ...]     # (parameter key, value as the table shows it)
    scenario_file: str          # DIR/scenarios/run-NNNN.toml
    scenario_text: str
    fleet: bool
    target: str | None
    config_paths: tuple[str, ...] = ()

    def replay(self) -> str:
        """The command that runs this run alone, with its trace and picture."""
        words = ["colc", "sim", self.script]
        if self.fleet:
            words += ["--fleet", "--seed", str(self.seed)]
        if self.target:
            words += ["--target", self.target]
        for folder in self.config_paths:
            words += ["--config-path", folder]
        stem = Path(self.scenario_file).stem
        words += ["--scenario", self.scenario_file, "--trace", f"{stem}.trace",
                  "--plot", f"{stem}.png"]
        return shlex.join(words)


@dataclass(frozen=True)
class RunResult:
    """What one run did: per property an Outcome, in the sweep's order."""

    number: int
    script: str
    outcomes: tuple[Outcome, ...]
    simulated_ms: float
    wall_s: float
    failure: str = ""           # how the program failed, if it did (a diagnostic)

    @property
    def failed(self) -> int:
        return sum(1 for o in self.outcomes if not o.passed)


# one run's scenario: (run number, seed, values shown, scenario path, scenario text)
ScenarioFile = tuple[int, int, tuple[tuple[str, Any], ...], str, str]


def scenario_files(sweep: Sweep, folder: Path) -> list[ScenarioFile]:
    """[(run number, seed, values shown, scenario path, scenario text)], the same for
    every script; ParameterError (as a CompileError at the sweep file) when a
    parameter cannot be applied to the base scenario."""
    points = params.grid_points(sweep.parameters)
    by_key = {p.key: p for p in sweep.parameters}
    out = []
    for number in range(1, sweep.runs + 1):
        seed = params.run_seed(sweep.seed, number)
        try:
            values = params.draw(sweep.parameters, points[(number - 1) % len(points)],
                                 seed, sweep.base)
            scenario = params.apply(sweep.base, sweep.parameters, values)
        except params.ParameterError as exc:
            raise CompileError([Diagnostic(Severity.ERROR, str(exc), sweep.file,
                                           *exc.parameter.at, code="E1103")])
        path = Path(folder) / "scenarios" / f"run-{number:04d}.toml"
        shown = tuple((key, params.shown_value(by_key[key], value)) for key, value in values)
        comment = (f"run {number} of {sweep.file}, seed {seed}: " +
                   ", ".join(f"{k} = {v}" for k, v in shown)) if shown else \
            f"run {number} of {sweep.file}, seed {seed}"
        out.append((number, seed, shown, str(path), scenario_text(scenario, comment)))
    return out


def make_runs(sweep: Sweep, scripts: Iterable[str | Path], scenarios: Sequence[ScenarioFile]
              ) -> list[RunSpec]:
    """[RunSpec]: every script against every run's scenario, script by script."""
    return [RunSpec(number, str(script), seed, shown, path, text, sweep.fleet,
                    sweep.target, sweep.config_paths)
            for script in scripts
            for number, seed, shown, path, text in scenarios]


def check_scenarios(scenarios: Iterable[ScenarioFile]) -> None:
    """Every run's scenario through colc sim's own reader: a parameter value the
    sweep file let through but the scenario refuses is an error before any run."""
    problems = []
    for _, _, _, path, text in scenarios:
        try:
            load_scenario(path, text)
        except CompileError as exc:
            problems.extend(exc.diagnostics)
    if problems:
        raise CompileError(problems)


def simulate(spec: RunSpec, compiled: CompiledScript
             ) -> tuple[str, Plan | FleetPlan, list[SimRun] | FleetRun]:
    """(trace text, the planned run, what ran): one run on colc sim's functions."""
    scenario = load_scenario(spec.scenario_file, spec.scenario_text)
    if spec.fleet:
        from commonlang.sim.fleet import plan_fleet, run_fleet
        from commonlang.sim.fleet import trace_text as fleet_trace_text

        fleet_plan = plan_fleet(spec.script, spec.scenario_file, spec.target, None,
                                spec.config_paths, spec.seed, ready=compiled, scenario=scenario)
        fleet = run_fleet(fleet_plan)
        return fleet_trace_text(fleet_plan, fleet), fleet_plan, fleet
    from commonlang.sim.simulator import plan, run, trace_text

    ready = plan(spec.script, spec.scenario_file, spec.target, None, spec.config_paths,
                 ready=compiled, scenario=scenario)
    runs = run(ready)
    return trace_text(ready, runs), ready, runs


def sim_runs(ran: list[SimRun] | FleetRun) -> list[SimRun]:
    """The SimRuns of what simulate() ran (a FleetRun's, or the list itself)."""
    return list(ran.runs) if hasattr(ran, "runs") else list(ran)


def execute_run(spec: RunSpec, compiled: CompiledScript, properties: Sequence[Property]
                ) -> RunResult:
    """Run one spec and check `properties` on its trace (on a worker, or here)."""
    started = time.perf_counter()
    text, _, ran = simulate(spec, compiled)
    return outcome_of(spec, text, ran, properties, time.perf_counter() - started)


ATTEMPTS = 3


def unsimulated(spec: RunSpec, properties: Sequence[Property], error: CompileError,
                attempts: int) -> RunResult:
    """The row of a run the simulators could not finish (a runner that did not keep
    up with its deadline on a machine busy with other work, a tool that failed)
    `attempts` times: every property failed at no line, and why in `failure`."""
    first = error.diagnostics[0] if error.diagnostics else None
    why = f"{first.message}" if first else str(error)
    return RunResult(spec.number, spec.script,
                     tuple(Outcome(False, 0.0, 0, "") for _ in properties), 0.0, 0.0,
                     f"not simulated ({attempts} attempts): {why}")


def outcome_of(spec: RunSpec, text: str, ran: list[SimRun] | FleetRun,
               properties: Sequence[Property], wall_s: float) -> RunResult:
    runs = sim_runs(ran)
    kinds = dict(zip(ran.names, (r.robot.kind for r in runs))) if hasattr(ran, "names") \
        else {}
    trace = read_trace(text, kinds)
    failure = "; ".join(f"{d.location}: {d.message}" for r in runs for d in r.failure)
    return RunResult(spec.number, spec.script, tuple(check(p, trace) for p in properties),
                     max(r.end.t_ms for r in runs), round(wall_s, 3), failure)
