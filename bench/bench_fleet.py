"""Benchmark of `colc sim --fleet`: simulated seconds per wall-clock second for fleets
of 1, 2, 3 and 4 robots, beside the same robots simulated one at a time.

    python bench/bench_fleet.py [--seconds 20]

The fleets are examples/Messages.commonlang grown a robot at a time: the EV3
coordinator; then an EV3 follower; then the Shield-Bot follower (simavr behind the
bridge logic); then a helper, on the Raspberry Pi (gpiozero's mock pins) when the
colc-raspberrypi plug-in is installed, else on a second EV3. The coordinator's
touch sensor is pressed at 2.5 s, so every run carries messages and driving; the
last row runs the four robots in an arena (walls, per-robot starts, every bumper
and distance sensor read from the world at every lockstep step). *fleet* is the
whole run_fleet (every process started, the lockstep, the traces read); *one at a
time* is the same robots through plain `colc sim` (no broker, no arena), one after
the other, the reference: the lockstep's cost is the difference. The issue's goal
is at least 1x real time for four robots; the exit status is 1 if a four-robot
fleet misses it.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from commonlang.sim.fleet import plan_fleet, run_fleet
from commonlang.sim.simulator import plan, run

MESSAGES = ROOT / "examples" / "Messages.commonlang"
SCENARIO = """
duration = "{seconds}s"
[inputs.Coordinator]
touch = [[0, false], ["2.5s", true], ["2.7s", false]]
"""
ARENA = """
[arena]
width_mm = 3000
height_mm = 2000
obstacles = [[1400, 900, 1600, 1100]]
[start.Coordinator]
x_mm = 300
y_mm = 300
[start."Follower/ShieldBot1"]
x_mm = 1000
y_mm = 600
[start."Follower/EV3_1"]
x_mm = 2000
y_mm = 600
[start.Helper]
x_mm = 1500
y_mm = 1600
"""
PI_PAIR = "(RaspberryPi, ExampleRaspberryPiRobot)"
SECOND_FOLLOWER = """
script Helper targets {helper} {{
    void setup() {{
        StartConnection();
        Subscribe("fleet/follower");
    }}

    void loop() {{
        StartConnection();
        if (ReceivedMessage("go")) {{
            MoveForward(300);
            Publish("fleet/coordinator", "done");
        }}
        if (ReceivedMessage("TurnRight")) {{
            TurnRight(45);
        }}
        Delay(20);
    }}
}}
"""
FLEETS = [(1, ("Coordinator",), ""), (2, ("Coordinator", "Follower/EV3_1"), ""),
          (3, ("Coordinator", "Follower"), ""), (4, ("Coordinator", "Follower", "Helper"), ""),
          (4, ("Coordinator", "Follower", "Helper"), "arena")]


def helper_pair() -> str:
    """The Pi when its plug-in (and gpiozero) can be loaded, else an EV3."""
    from commonlang import plugins

    try:
        import gpiozero  # noqa: F401

        plugins.named(plugins.SIMULATORS, "gpiozero-mock")
        return PI_PAIR
    except Exception:
        return "(LegoMindstormsEV3, EV3_1)"


def fleet_file(folder: Path, helper: str) -> Path:
    text = MESSAGES.read_text(encoding="utf-8")
    at = text.index("metamethodscollection")
    path = folder / "Fleet4.commonlang"
    path.write_text(text[:at] + SECOND_FOLLOWER.format(helper=helper) + "\n" + text[at:],
                    encoding="utf-8")
    return path


def measure(script, scenario, names):
    """(simulated s, fleet wall s, one-at-a-time wall s) for the robots `names` select."""
    ready = [plan_fleet(script, scenario, name) for name in names]
    robots = [robot for p in ready for robot in p.robots]
    fleet_plan = ready[0]
    fleet_plan.robots = robots
    start = time.perf_counter()
    fleet = run_fleet(fleet_plan)
    fleet_wall = time.perf_counter() - start
    start = time.perf_counter()
    for name in names:
        run(plan(script, scenario, name))
    single_wall = time.perf_counter() - start
    return fleet_plan.duration_ms / 1000.0, fleet_wall, single_wall, len(fleet.runs)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    args = parser.parse_args()
    status = 0
    with tempfile.TemporaryDirectory() as folder:
        helper = helper_pair()
        script = fleet_file(Path(folder), helper)
        scenarios = {"": Path(folder) / "bench.toml", "arena": Path(folder) / "arena.toml"}
        scenarios[""].write_text(SCENARIO.format(seconds=args.seconds), encoding="utf-8")
        scenarios["arena"].write_text(SCENARIO.format(seconds=args.seconds) + ARENA,
                                      encoding="utf-8")
        print(f"the helper (fourth robot): {helper}")
        print(f"{'robots':>9}  {'simulated':>9}  {'fleet':>16}  {'one at a time':>16}")
        for size, names, variant in FLEETS:
            simulated, fleet_wall, single_wall, count = measure(script, scenarios[variant],
                                                                names)
            assert count == size, (count, size)
            label = f"{size} {variant}".strip()
            print(f"{label:>9}  {simulated:>8.0f}s  {fleet_wall:>6.2f}s "
                  f"{simulated / fleet_wall:>6.1f}x   {single_wall:>6.2f}s "
                  f"{simulated / single_wall:>6.1f}x")
            if size == 4 and simulated / fleet_wall < 1.0:
                status = 1
                print(f"the four-robot fleet ({label}) is slower than real time "
                      f"(goal: at least 1x)")
    return status


if __name__ == "__main__":
    sys.exit(main())
