"""Benchmark of `colc sim`: simulated seconds per wall-clock second, per target.

    python bench/bench_sim.py [--arduino-seconds 20] [--ev3-seconds 120] [--repeat 3]

Every example runs under its scenario (examples/scenarios/, the pairing the tests
use), stretched to the durations given. Two figures per run: *run* is the program
alone (the firmware in simavr; the EV3 runner process, its start included), *total*
adds what colc does around it (compiling the script, building the sketch with the
cached core). The median of --repeat runs counts. Targets: at least 2x real time in
simavr and 50x on the EV3 virtual clock; the exit status is 1 if a run misses its.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from unittest import mock

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from commonlang.diagnostics import CompileError  # noqa: E402
from commonlang.platforms.arduino.simavr import harness as avr, simulator as arduino
from commonlang.platforms.ev3dev import simulator as ev3  # noqa: E402
from commonlang.sim.simulator import plan  # noqa: E402

EXAMPLES = {"MyScript": "whisker.toml", "BumpCounter": "bumps.toml", "Patrol": "obstacle.toml"}
GOALS = {"arduino": 2.0, "python_ev3": 50.0}


class _Timed:
    """Wraps a function and remembers how long its last call took."""

    def __init__(self, function):
        self.function, self.seconds = function, 0.0

    def __call__(self, *args, **kwargs):
        start = time.perf_counter()
        try:
            return self.function(*args, **kwargs)
        finally:
            self.seconds = time.perf_counter() - start


def measure(script, scenario, target, seconds):
    """(run wall seconds, total wall seconds) of one simulation of `seconds`."""
    start = time.perf_counter()
    ready = plan(script, scenario, target, seconds * 1000.0)
    ((output, robot, inputs, _simulator),) = ready.targets
    if output.target.name == "arduino":
        timed = _Timed(avr.run_firmware)
        with mock.patch.object(arduino, "run_firmware", timed):     # time simavr alone
            arduino.run_arduino(output, robot, inputs, ready.duration_ms)
        run = timed.seconds
    else:
        run_start = time.perf_counter()
        ev3.run_ev3(output, robot, inputs, ready.duration_ms)
        run = time.perf_counter() - run_start
    return run, time.perf_counter() - start


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arduino-seconds", type=float, default=20.0)
    parser.add_argument("--ev3-seconds", type=float, default=120.0)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    durations = {"arduino": args.arduino_seconds, "python_ev3": args.ev3_seconds}
    targets = {"ShieldBot1": "arduino", "EV3_1": "python_ev3"}
    # warm up: the simavr harness and the Arduino core are built once, then cached
    measure(ROOT / "examples" / "MyScript.commonlang",
            ROOT / "examples" / "scenarios" / "whisker.toml", "ShieldBot1", 0.1)
    print(f"{'target':<12} {'example':<12} {'simulated':>10} {'run':>8} {'x real':>8} "
          f"{'total':>8} {'x real':>8}  goal")
    status = 0
    for config, target in targets.items():
        seconds = durations[target]
        for name, scenario in EXAMPLES.items():
            script = ROOT / "examples" / f"{name}.commonlang"
            try:
                samples = [measure(script, ROOT / "examples" / "scenarios" / scenario,
                                   config, seconds) for _ in range(args.repeat)]
            except CompileError as exc:
                print(f"{config:<12} {name:<12} failed: {exc}")
                status = 1
                continue
            run = statistics.median(s[0] for s in samples)
            total = statistics.median(s[1] for s in samples)
            factor = seconds / run
            ok = factor >= GOALS[target]
            status |= not ok
            print(f"{config:<12} {name:<12} {seconds:>9.1f}s {run:>7.2f}s {factor:>7.1f}x "
                  f"{total:>7.2f}s {seconds / total:>7.1f}x  >= {GOALS[target]:g}x "
                  f"{'ok' if ok else 'MISSED'}")
    return status


if __name__ == "__main__":
    sys.exit(main())
