"""How long each metamethod lasts on each robot, side by side, in the simulator.

    python bench/timing.py [--durations 1,5,19,20,21,30,49,100,630] [--drift-seconds 60]

docs/language.md#time: a metamethod that takes a duration lasts that long on every
robot, within 2 ms. The real programs of small scripts run in `colc sim`'s
simulator (the Shield-Bot's firmware in simavr, the EV3 program on python-ev3dev2
and the virtual clock), and each call is measured two ways:

- *wheels*: how long the left wheel did what the call told it, from the actuator
  trace (the Shield-Bot's servo pulses, the EV3's motor command writes); "-" when
  the wheel never did it (a Shield-Bot drive shorter than one servo pulse pair
  sends none). Delay tells the wheels nothing: only its call step is shown;
- *step*: the time from the call to the next metamethod call, traced lines
  included (on the Shield-Bot a trace line goes out over Serial, on the EV3 a
  printed line costs the virtual clock 0.1 ms).

Every call under test comes between two calls of another kind (Idle(40) around a
drive or a Delay, MoveForward(40) around an Idle), so that the wheels change at its
start and its end. Turns are listed by their time (degrees * 7 ms), for durations that are
whole multiples of 7 ms.

Then the drift: a loop of MoveForward(30); TurnLeft(7); Idle(13) (92 ms asked) for
--drift-seconds on both robots: iterations, the mean iteration, what an iteration
adds to the 92 ms, how far each robot is behind the asked schedule at its last
iteration, and how far apart the two robots are at the last iteration both began.
The Shield-Bot runs once more built without the trace (its iterations read from its
left servo's pulses): the difference is what reporting the calls costs its firmware.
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
sys.path.insert(0, str(ROOT / "tests" / "sim"))

from timing_testing import (
    ROBOTS,
    TURN_MS_PER_DEGREE,
    call_ms,
    call_phases,
    call_steps,
    iteration_starts,
    phases,
    write_script,
)

from commonlang.driver import CompileOptions, compile_file
from commonlang.platforms.arduino.simavr.simulator import run_arduino
from commonlang.sim.simulator import plan, simulate

METAMETHODS = ("MoveForward", "MoveBackward", "TurnLeft", "TurnRight", "Idle", "Delay")
# wide enough that the pulses of older robot files (stretched by the trace's Serial
# interrupts, up to ~150 us) are still read as the command they were meant as
DEAD_US = 150
DRIFT_LOOP = (("MoveForward", 30), ("TurnLeft", 7), ("Idle", 13))
UNTRACED = f"{ROBOTS[0]} untraced"


def sequence(durations):
    """[(metamethod, argument)] of the calls under test, each between separators."""
    calls = []
    for name in METAMETHODS:
        for ms in durations:
            if name.startswith("Turn"):
                if ms % TURN_MS_PER_DEGREE:
                    continue
                argument = ms // TURN_MS_PER_DEGREE
            else:
                argument = ms
            separator = ("MoveForward", 40) if name == "Idle" else ("Idle", 40)
            calls += [separator, (name, argument), separator]
    return calls


def measure(folder, durations):
    """{robot: {(name, argument): (wheels ms or None, step ms)}}, and the seconds it took."""
    calls = sequence(durations)
    script = write_script(folder, calls, name="TimingSequence")
    total = sum(call_ms(n, a) for n, a in calls) + 1000
    started = time.perf_counter()
    runs = {run.robot.config: run for run in simulate(script, duration_ms=total)}
    results = {}
    for robot in ROBOTS:
        run = runs[robot]
        if len(run.calls) < len(calls):
            raise SystemExit(f"{robot}: only {len(run.calls)} of {len(calls)} calls were made")
        wheels = [ms for _, ms in call_phases(run, "left", dead_us=DEAD_US)]
        steps = [step for _, step, _ in call_steps(run)]
        table, wheel_index = {}, 0
        for index, (name, argument) in enumerate(calls[:-1]):
            wheel_ms = None
            if name != "Delay":
                wheel_ms = wheels[wheel_index]
                wheel_index += 1
            if index % 3 == 1:                  # the call under test, not a separator
                table[(name, argument)] = (wheel_ms, steps[index])
        results[robot] = table
    return results, time.perf_counter() - started


def drift(folder, seconds):
    """({robot: [iteration start ms]}, ms asked per iteration, seconds it took): the
    iterations from the calls, and for the Shield-Bot without the trace (its
    firmware built untraced, iterations from its left servo's pulses) as well."""
    script = write_script(folder, (), DRIFT_LOOP, name="TimingDrift")
    started = time.perf_counter()
    runs = {run.robot.config: run for run in simulate(script, duration_ms=seconds * 1000.0)}
    asked = sum(call_ms(n, a) for n, a in DRIFT_LOOP)
    first = f"{DRIFT_LOOP[0][0]} {DRIFT_LOOP[0][1]}"
    starts = {robot: iteration_starts(runs[robot], first) for robot in ROBOTS}
    starts[UNTRACED] = untraced_iterations(script, seconds * 1000.0)
    return starts, asked, time.perf_counter() - started


def untraced_iterations(script, duration_ms):
    """When the untraced Shield-Bot's left wheel started forward, loop after loop."""
    ready = plan(script, only=ROBOTS[0], duration_ms=duration_ms)
    ((_, robot, inputs),) = ready.targets
    (output,) = compile_file(script, CompileOptions(only=ROBOTS[0])).outputs
    events, _ = run_arduino(output, robot, inputs, duration_ms)
    wheel, pin, rise, commands = robot.wheels["left"], f"D{robot.wheels['left'].pin}", None, []
    for event in events:
        if event.source == "pin" and event.name == pin:
            if event.detail == "HIGH":
                rise = event.t_ms
            elif rise is not None:
                offset = (event.t_ms - rise) * 1000.0 - wheel.stop_us
                commands.append((rise, 0 if abs(offset) < DEAD_US else
                                 (1 if offset > 0 else -1) * wheel.forward))
    return [start for start, _, command in phases(commands) if command == 1]


def cell(value):
    return f"{value:9.2f}" if value is not None else f"{'-':>9}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--durations", default="1,5,19,20,21,30,49,100,630",
                        help="milliseconds, comma-separated (default: %(default)s)")
    parser.add_argument("--drift-seconds", type=float, default=60.0)
    args = parser.parse_args(argv)
    durations = [int(d) for d in args.durations.split(",") if d.strip()]
    with tempfile.TemporaryDirectory(prefix="colc-timing-") as folder:
        results, wall = measure(folder, durations)
        starts, asked, drift_wall = drift(folder, args.drift_seconds)
    header = "".join(f" | {robot + ' wheels':>17} {'step':>9}" for robot in ROBOTS)
    print(f"{'call':<18} {'asked':>7}{header}")
    worst = {robot: 0.0 for robot in ROBOTS}
    for (name, argument) in results[ROBOTS[0]]:
        ms = call_ms(name, argument)
        line = f"{name + ' ' + str(argument):<18} {ms:7.0f}"
        for robot in ROBOTS:
            wheels, step = results[robot][(name, argument)]
            line += f" | {cell(wheels):>17} {step:9.2f}"
            errors = [abs(step - ms)] + ([abs(wheels - ms)] if wheels is not None else [])
            worst[robot] = max(worst[robot], *errors)
        print(line)
    print("worst difference from the time asked: " +
          ", ".join(f"{robot} {worst[robot]:.2f} ms" for robot in ROBOTS))
    print()
    print(f"drift: {' '.join(f'{n}({a});' for n, a in DRIFT_LOOP)} for "
          f"{args.drift_seconds:g} s ({asked:g} ms asked per iteration)")
    for robot in (*ROBOTS, UNTRACED):
        times = starts[robot]
        count = len(times) - 1
        mean = (times[-1] - times[0]) / count if count else float("nan")
        behind = times[-1] - times[0] - count * asked
        print(f"  {robot:<19} {len(times):5d} iterations, {mean:8.3f} ms each "
              f"(+{mean - asked:.3f} ms), {behind:8.1f} ms behind the asked schedule "
              f"at the last")
    common = min(len(starts[robot]) for robot in ROBOTS)
    apart = [starts[robot][common - 1] - starts[robot][0] for robot in ROBOTS]
    print(f"  apart at iteration {common}: {abs(apart[0] - apart[1]):.1f} ms "
          f"({ROBOTS[0]} {apart[0] / 1000:.3f} s, {ROBOTS[1]} {apart[1] / 1000:.3f} s "
          f"after their first)")
    print(f"(simulated in {wall + drift_wall:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
