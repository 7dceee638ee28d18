"""`colc sim` on the real firmware: the tracing build of a micro:bit program runs on
Debian's MicroPython firmware in QEMU (qemu_board.py), fed over the emulated UART
with the stand-in board/colc_standin.py, which records the program's calls into
what QEMU does not emulate (the motor driver's I2C chip, the sensors) and writes
the trace over the UART; this side turns those records into trace events and
wheel speeds (buggy_model.py).
"""

from __future__ import annotations

import ast
import re
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from colc_microbit import buggy_model, program_pieces
from colc_microbit.qemu_board import Board
from commonlang.platform.errors import firmware_error
from commonlang.platform.simulator import ProgramFailed, finished, input_events, program_event

if TYPE_CHECKING:
    from commonlang.platform.deployer import Output
    from commonlang.platform.sim_robot import SimRobot
    from commonlang.platform.simulator import Inputs, RunnerRecord, Speeds
    from commonlang.platform.trace import Event

BOARD = Path(__file__).resolve().parent / "board"
RECORD = b"\x1e"
WHAT = "the micro:bit program"
CHOICE = "COLC_MICROBIT_SIMULATOR"         # simulator.py reads it
# wall seconds a simulated second may take at most (a loop that never sleeps runs
# on without end; QEMU's instruction clock runs several times faster than that)
WALL_S_PER_SIM_S = 4.0
# a line of the program: in main.py, or in one of its pieces (program_pieces.py),
# whose lines are numbered as the program's
_PIN_CONSTANT = re.compile(r"^[A-Z][A-Z0-9_]*_PIN = (\d+)$", re.MULTILINE)
_TRACEBACK_LINE = re.compile(r'File "(?:__main__|<string>)", line (\d+)')


def board_spec(robot: SimRobot, inputs: Inputs, duration_ms: float) -> dict[str, Any]:
    """What the stand-in needs: the program, the run's length, the scenario."""
    return {"duration_ms": float(duration_ms),
            "levels": buggy_model.pin_levels(robot, inputs),
            "echoes": buggy_model.echo_distances(robot, inputs)}


def board_literal(spec: dict, program: str = "") -> str:
    """The spec as the stand-in reads it: a tuple literal, for the fewest bytes of
    the board's heap (see board/colc_trace.py), with the pins the program's
    configuration names (its X_PIN constants), which the stand-in looks up ahead."""
    def series(table):
        return {pin: tuple(round(n) for point in points for n in point)
                for pin, points in table.items()}

    pins = tuple(sorted({int(n) for n in _PIN_CONSTANT.findall(program)}))
    # one table: a pin is a sensor's (its level) or an echo's (the distance)
    return repr((int(spec["duration_ms"] * 1000),
                 {**series(spec["levels"]), **series(spec["echoes"])}, pins))


# the stand-in's other parts, each sent only to a program that needs it
PARTS = {"colc_part.py": ("",), "colc_absent.py": ("_colc_default(", "_colc_skipped(")}


def needed_lines(standin: str, program: str) -> str:
    """The stand-in without its "# [if X]" ... "# [end]" sections whose X (words
    separated by |) the program does not mention: every line costs the heap."""
    kept, keep = [], True
    for line in standin.splitlines():
        if line.startswith("# [if "):
            keep = any(word in program for word in line[6:-1].split("|"))
        elif line.startswith("# [end]"):
            keep = True
        elif keep:
            kept.append(line)
    return "\n".join(kept) + "\n"


def load_program(board: Board, text: str, spec: dict) -> None:
    """The stand-in with the run's spec, and the program (its definitions in
    pieces, program_pieces.py, and main.py), into the firmware's file system."""
    standin = needed_lines((BOARD / "colc_trace.py").read_text(encoding="utf-8"), text)
    board.put("colc_trace.py", f"SPEC = {board_literal(spec, text)}\n{standin}")
    for part, needs in PARTS.items():
        if any(word in text for word in needs):
            board.put(part, needed_lines((BOARD / part).read_text(encoding="utf-8"), text))
    pieces, main = program_pieces.split(text)
    for number, piece in enumerate(pieces):
        board.put(program_pieces.piece_name(number), piece)
    board.put("main.py", main)


def run_records(board: Board, text: str, duration_ms: float) -> list:
    """Run the program; its records, in order, the `end` record last."""
    # MicroPython starts again and runs main.py from a fresh heap, as at power-on
    board.restart()
    records: list[tuple[Any, ...]] = []
    buffer = b""
    end_us = duration_ms * 1000.0
    deadline = time.monotonic() + 30.0 + duration_ms / 1000.0 * WALL_S_PER_SIM_S
    while True:
        if time.monotonic() > deadline:
            raise firmware_error(f"{WHAT} did not reach {duration_ms / 1000:g} s of "
                                 f"simulated time in QEMU within the wall-clock limit",
                                 notes=["a loop that never waits keeps the "
                                        "firmware's clock from reaching the end"],
                                 code="E0708")
        buffer += board.read_some(0.5)
        while b"\n" in buffer:
            line, buffer = buffer.split(b"\n", 1)
            at = line.find(RECORD)
            text = line.decode("utf-8", "replace").rstrip("\r")
            if at < 0:
                # the program's own output, at the time of the record before it
                records.append(("line", records[-1][1] if records else 0, text))
                continue
            record = parse_record(text[text.index("\x1e") + 1:])
            if record[1] >= end_us:
                records.append(("end", end_us, "time"))
                return records
            records.append(record)
        if b">>> " in buffer:
            # the REPL is back: the program ended, or failed (its traceback is
            # among its lines)
            lines = [r[2] for r in records if r[0] == "line"]
            failed = _traceback(lines) and not _traceback(lines)[-1].startswith("SystemExit")
            records.append(("end", records[-1][1] if records else 0,
                            "error" if failed else "exit"))
            return records


def run_qemu(output: Output, robot: SimRobot, inputs: Inputs, duration_ms: float
             ) -> tuple[list[Event], Speeds]:
    """(events, speeds) of one run on the firmware in QEMU."""
    events = input_events(robot, inputs, duration_ms)
    with Board() as board:
        load_program(board, output.text, board_spec(robot, inputs, duration_ms))
        records = run_records(board, output.text, duration_ms)
    return records_to_events(output, robot, records, events)


def parse_record(text: str) -> tuple:
    """A stand-in record (board/colc_trace.py), its fields as values."""
    fields = text.split("\x1f")[1:]
    kind, t_us = fields[0], int(fields[1])
    if kind in ("meta", "i2c"):
        last = ast.literal_eval(fields[-1])     # args (a tuple), data (bytes)
        return (kind, t_us, *(int(f) for f in fields[2:-1]), last) if kind == "i2c" else \
            (kind, t_us, fields[2], last)
    if kind == "fault":
        return (kind, t_us, int(fields[2]))
    return (kind, t_us, *fields[2:])


def _traceback(lines) -> list:
    """The last traceback the firmware printed among the program's lines."""
    starts = [i for i, line in enumerate(lines) if line.startswith("Traceback (most")]
    if not starts:
        return []
    lines = lines[starts[-1]:]
    # the firmware's banner follows it when the REPL comes back
    ends = [i for i, line in enumerate(lines) if line.startswith("MicroPython v")]
    return lines[:ends[0]] if ends else lines


def records_to_events(output: Output, robot: SimRobot, records: Sequence[RunnerRecord],
                      events: list[Event]) -> tuple[list[Event], Speeds]:
    """Trace events and wheel speeds from the stand-in's records (times in us)."""
    writes, fault = [], None
    for record in records[:-1]:
        kind, t_ms = record[0], record[1] / 1000.0
        if kind == "i2c":
            writes.append((t_ms, record[2], list(record[3])))
            continue
        if kind == "line":
            record = ["line", t_ms, record[2], "stdout"]
        elif kind == "meta":
            record = [kind, t_ms, record[2], list(record[3])]
        else:
            record = [kind, t_ms, *record[2:]]
        event = program_event(output, record)
        if event is None:
            continue
        if kind == "fault":
            if fault is not None:
                continue
            fault = event
        events.append(event)
    _, t_us, reason = records[-1]
    message, line = "", 0
    if reason == "error":
        # the firmware printed the traceback itself, as the lines before the end
        traceback = _traceback([r[2] for r in records if r[0] == "line"])
        found = _TRACEBACK_LINE.findall("\n".join(traceback))
        line = int(found[-1]) if found else 0
        message = traceback[-1] if traceback else "error"
        events = [e for e in events if e.source != "out" or e.t_ms < t_us / 1000.0 or
                  all(part not in traceback for part in [e.detail.strip('"')])]
    end = ("end", t_us / 1000.0, reason, message, output.path if line else "", line)
    try:
        return finished(output, WHAT, end, events, buggy_model.wheel_speeds(robot, writes),
                        fault)
    except ProgramFailed as failed:
        if message.startswith("MemoryError") and not any(e.source == "meta" for e in events):
            # before its first call: the tracing build with the stand-in beside it
            failed.diagnostics[0] = replace(failed.diagnostics[0], notes=(
                "the program and colc sim's stand-in for the buggy do not fit the "
                "micro:bit's heap together (about 9 KB free); the program alone may: "
                "colc build says whether it does",
                f"run it on CPython instead: {CHOICE}=python colc sim ..."))
        raise
