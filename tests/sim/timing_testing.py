"""How long metamethod calls last in the simulator (docs/language.md#time: a call
that takes a duration lasts that long on every robot, within 2 ms), measured two
ways on the real programs:

- from what the robot's actuators did: each wheel's command over time, read from
  the Shield-Bot's servo pulses (pin events) or the EV3's motor command writes,
  merged into phases (`wheel_phases`) and set against the phases the calls ask for
  (`expected_phases`);
- from the times of consecutive metamethod calls (`call_steps`).

Used by tests/sim/test_timing.py and bench/timing.py; nothing here imports pytest.
"""

from __future__ import annotations

from itertools import pairwise
from pathlib import Path

TOLERANCE_MS = 2.0          # docs/language.md#time
ROBOTS = ("ShieldBot1", "EV3_1")
TURN_MS_PER_DEGREE = 7      # ShieldBot1 and EV3_1 alike
# A phase shorter than this is no phase: a drive shorter than a servo pulse pair
# sends none on the Shield-Bot, and the EV3 stops its motors for a moment between
# two drives.
SHORTEST_PHASE_MS = 2.0
# A servo pulse this far from stop-us (either way) drives the wheel
SERVO_DEAD_US = 50

# What each metamethod tells the (left, right) wheels: +1 forward, -1 backward, 0
# stop; None: it leaves them as they are.
WHEELS = {"MoveForward": (1, 1), "MoveBackward": (-1, -1), "TurnLeft": (-1, 1),
          "TurnRight": (1, -1), "Idle": (0, 0), "Delay": None}
DECLARATIONS = "".join(
    f"    meta void {name}(int {'degrees' if name.startswith('Turn') else 'time'});\n"
    for name in WHEELS)


def call_ms(name, argument) -> float:
    """How long a call should last: a turn by degrees * TURN_MS_PER_DEGREE; nothing
    for a duration <= 0."""
    ms = argument * TURN_MS_PER_DEGREE if name.startswith("Turn") else argument
    return float(max(ms, 0))


def script(setup=(), loop=(("Idle", 1000),), name="Timing") -> str:
    """A script for both robots: the calls [(metamethod, argument)] of setup(),
    then those of loop()."""

    def body(calls):
        return "".join(f"        {call}({argument});\n" for call, argument in calls)

    return (f"script {name} targets (ArduinoShieldBot, ShieldBot1), "
            f"(LegoMindstormsEV3, EV3_1) {{\n"
            f"    void setup() {{\n{body(setup)}    }}\n"
            f"    void loop() {{\n{body(loop)}    }}\n"
            f"}}\n\nmetamethodscollection {{\n{DECLARATIONS}}}\n")


def write_script(folder, setup=(), loop=(("Idle", 1000),), name="Timing") -> Path:
    path = Path(folder) / f"{name}.commonlang"
    path.write_text(script(setup, loop, name))
    return path


def _sign(value):
    return (value > 0) - (value < 0)


def wheel_commands(sim_run, side, dead_us=SERVO_DEAD_US) -> list:
    """[(t_ms, command)] of one wheel, from its actuator: every servo pulse (its
    width against stop-us; within dead_us of it: stop) or every motor command
    write (run-*: the sign of the last speed_sp; stop: 0)."""
    wheel = sim_run.robot.wheels[side]
    commands = []
    if sim_run.output.target.name == "arduino":
        pin, rise = f"D{wheel.pin}", None
        for event in sim_run.events:
            if event.source != "pin" or event.name != pin:
                continue
            if event.detail == "HIGH":
                rise = event.t_ms
            elif rise is not None:
                offset = (event.t_ms - rise) * 1000.0 - wheel.stop_us
                command = 0 if abs(offset) < dead_us else _sign(offset) * wheel.forward
                commands.append((rise, command))
                rise = None
        return commands
    speed_sp = 0
    for event in sim_run.events:
        if event.source != "motor" or event.name != wheel.port:
            continue
        attribute, _, value = event.detail.partition("=")
        if attribute == "speed_sp":
            speed_sp = int(value)
        elif attribute == "command":
            running = value.startswith("run")
            commands.append((event.t_ms, _sign(speed_sp) * wheel.forward if running else 0))
    return commands


def phases(changes, shortest=SHORTEST_PHASE_MS) -> list:
    """[(start_ms, end_ms, command)] from [(t_ms, command)] (None: unchanged): runs
    of one command, each until the next different one (the last one's end is None);
    a run shorter than `shortest` is left out and its neighbours meet."""
    runs = []
    for t, command in changes:
        if command is None or (runs and runs[-1][1] == command):
            continue
        runs.append((t, command))
    kept = [(t, c) for index, (t, c) in enumerate(runs)
            if index + 1 == len(runs) or runs[index + 1][0] - t >= shortest]
    merged = []
    for t, command in kept:
        if not merged or merged[-1][1] != command:
            merged.append((t, command))
    return [(t, merged[i + 1][0] if i + 1 < len(merged) else None, c)
            for i, (t, c) in enumerate(merged)]


def wheel_phases(sim_run, side) -> list:
    """What one wheel did: [(start_ms, end_ms, command)]."""
    return phases(wheel_commands(sim_run, side))


def expected_phases(calls, side) -> list:
    """What `calls` [(metamethod, argument)] ask of one wheel, from time 0."""
    index = 0 if side == "left" else 1
    changes, t = [], 0.0
    for name, argument in calls:
        wheels = WHEELS[name]
        ms = call_ms(name, argument)
        if ms > 0:
            changes.append((t, None if wheels is None else wheels[index]))
        t += ms
    changes.append((t, "end"))
    return phases(changes)[:-1]


def phase_errors(measured, expected) -> list:
    """[(command, measured ms, expected ms)] of the phases both have an end for;
    ValueError when the commands differ."""
    got = [(c, None if e is None else e - s) for s, e, c in measured]
    want = [(c, e - s) for s, e, c in expected]
    if [c for c, _ in got][:len(want)] != [c for c, _ in want]:
        raise ValueError(f"the wheel did {[c for c, _ in got]}, the calls ask "
                         f"{[c for c, _ in want]}")
    return [(c, ms, want_ms) for (c, ms), (_, want_ms) in zip(got, want) if ms is not None]


def call_phases(sim_run, side, dead_us=SERVO_DEAD_US, early_ms=2.0) -> list:
    """[(MetaCall, ms or None)] for every call that tells the wheel something: how
    long the wheel then did it, from the first change to that command between
    `early_ms` before the call's time (a Shield-Bot's trace line may leave after
    its first pulse) and the next call, to the next different command; None when
    the wheel did not do it (or still does at the end)."""
    runs = phases(wheel_commands(sim_run, side, dead_us), shortest=0.0)
    index = 0 if side == "left" else 1
    calls = sim_run.calls
    out = []
    for number, call in enumerate(calls):
        wheels = WHEELS.get(call.name)
        if wheels is None:
            continue
        until = calls[number + 1].t_ms if number + 1 < len(calls) else float("inf")
        found = [end - start for start, end, command in runs
                 if command == wheels[index] and call.t_ms - early_ms <= start < until
                 and end is not None]
        out.append((call, found[0] if found else None))
    return out


def call_steps(sim_run) -> list:
    """[(MetaCall, step ms to the next call, what the call should last)], every call
    but the last."""
    calls = sim_run.calls
    return [(call, after.t_ms - call.t_ms, call_ms(call.name, call.args[0])
             if call.name in WHEELS else 0.0)
            for call, after in pairwise(calls)]


def iteration_starts(sim_run, first_call) -> list:
    """The times of every call to `first_call` (a loop's first metamethod call)."""
    return [call.t_ms for call in sim_run.calls if call.label() == first_call]
