"""The hand-written twins of the examples (bench/handwritten/) behave like the
programs colc generates for them, so that bench/bench_firmware.py compares the sizes
of two programs that do the same thing.

Each pair runs in simavr under the example's scenario, both untraced and with the
same input schedule: their servo pulses must make the same wheel moves (a change of
a wheel's command: forward, stop, backward) at the same times, within the 2 ms of
docs/language.md#time, and they must print the same lines at the same times. A twin that drives
in whole 20 ms servo frames (a 630 ms turn taking 640 ms) drifts out of step within
a few seconds and fails.
"""

from __future__ import annotations

import shutil

import pytest
from colc_testing import ROOT
from sim_testing import EXAMPLE_SCENARIOS, SCENARIOS
from timing_testing import SERVO_DEAD_US, TOLERANCE_MS

from commonlang.platforms.arduino import compile_sketch
from commonlang.driver import CompileOptions, compile_file
from commonlang.platforms.arduino.simavr.firmware_run import prepare, servo_pulses
from commonlang.platforms.arduino.simavr.harness import run_firmware
from commonlang.sim.simulator import plan

HANDWRITTEN = ROOT / "bench" / "handwritten"
TWINS = {"MyScript": "MyScriptByHand", "BumpCounter": "BumpCounterByHand",
         "Patrol": "PatrolByHand"}


def _run(sketch, board, timeout=120):
    """Compile the sketch folder and run it in simavr on the board's schedule."""
    firmware = compile_sketch(sketch, board=board.profile.name)
    return run_firmware(firmware.elf, board.profile.mcu, board.profile.clock_hz,
                        board.end_cycle, board.schedule, timeout=timeout)


def _moves(run, robot, board):
    """{side: [(t_ms, command)]}: every change of a wheel's command (+1 forward, -1
    backward, 0 stop: a pulse within SERVO_DEAD_US of stop-us) and when its pulses
    stop for longer than a servo waits (30 ms)."""
    moves = {}
    for side, wheel in sorted(robot.wheels.items()):
        port, bit = board.pins.port_bit(wheel.pin, robot.kind_file)
        changes, last, last_end = [], None, None
        for start, end, width in servo_pulses(run.pins, port, bit, board.cycles_per_ms):
            if last_end is not None and start - last_end > 30:
                changes.append((last_end + 30, None))
                last = None
            offset = width - wheel.stop_us
            command = 0 if abs(offset) < SERVO_DEAD_US else (1 if offset > 0 else -1) * wheel.forward
            if command != last:
                changes.append((start, command))
                last = command
            last_end = end
        moves[side] = changes
    return moves


def _lines(run, board):
    """[(t_ms, text)] of the serial output: a line's time is when its first byte left."""
    lines, buffer, start = [], bytearray(), None
    for cycle, byte in run.uart:
        start = cycle if start is None else start
        if byte == 10:
            lines.append((start / board.cycles_per_ms, buffer.decode().rstrip("\r")))
            buffer, start = bytearray(), None
        else:
            buffer.append(byte)
    return lines


def _apart(ours, theirs):
    """The (mine, theirs) of two timelines [(t_ms, what)] that differ in what happens
    or are more than TOLERANCE_MS apart."""
    if [w for _, w in ours] != [w for _, w in theirs]:
        return [("different events", [w for _, w in ours], [w for _, w in theirs])]
    return [(a, b) for a, b in zip(ours, theirs) if abs(a[0] - b[0]) > TOLERANCE_MS]


@pytest.fixture(scope="module", params=sorted(TWINS))
def pair(request, tmp_path_factory):
    """(example, generated run, twin run, robot, board) of one example."""
    name = request.param
    script = ROOT / "examples" / f"{name}.commonlang"
    planned = plan(script, SCENARIOS / EXAMPLE_SCENARIOS[name], only="ShieldBot1")
    ((traced, robot, inputs, _),) = planned.targets
    board = prepare(traced, robot, inputs, planned.duration_ms)
    # the generated program as `colc build` writes it: untraced, like its twin
    (output,) = compile_file(script, CompileOptions(only="ShieldBot1")).outputs
    folder = tmp_path_factory.mktemp(name)
    generated = folder / f"{name}ShieldBot1"
    generated.mkdir()
    (generated / f"{name}ShieldBot1.ino").write_text(output.text, encoding="utf-8")
    twin = shutil.copytree(HANDWRITTEN / TWINS[name], folder / TWINS[name])
    return name, _run(generated, board), _run(twin, board), robot, board


def test_the_twin_moves_its_wheels_like_the_generated_program(pair):
    name, generated, twin, robot, board = pair
    ours, theirs = _moves(generated, robot, board), _moves(twin, robot, board)
    for side in ours:
        assert len(ours[side]) >= 3, (name, side, ours[side])     # it really drove
        assert _apart(ours[side], theirs[side]) == [], (name, side)


def test_the_twin_prints_what_the_generated_program_prints(pair):
    name, generated, twin, _, board = pair
    ours, theirs = _lines(generated, board), _lines(twin, board)
    if name == "BumpCounter":
        assert [text for _, text in ours] == ["ready", "bumps: 1", "bumps: 2"]
    assert _apart(ours, theirs) == []
