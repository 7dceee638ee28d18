"""The Python runner: what every simulator of a Python robot program shares (SDK).

A simulator plug-in whose robots run Python (the EV3 on python-ev3dev2, a Pi on
gpiozero, ...) runs the generated program in a child process of its own
(`python -m <its runner module> < spec.json`) on a virtual clock of its own making.
This module gives that runner everything that is not about the robot's devices:

    Output          the result records, JSON arrays one a line, on the real stdout
    run_program     runs the program as __main__ with the trace hooks, its console
                    captured as `line` records, until it ends or time is up
    TimeUp          raised into the program when the simulated duration is over
    join_fleet      in a fleet, the lockstep link to the coordinator (FleetLink),
                    with the paho stand-in (paho_standin.py) as the program's paho

The records every Python runner writes the same way:
    ["meta", t_ms, name, [args]]            a metamethod call
    ["absent", t_ms, name, "default"|"skipped"]  a call to a metamethod it lacks
    ["fault", t_ms, line]                   a fault (division by zero) at a script line
    ["line", t_ms, text, stream]            a line the program printed (stdout|stderr)
    ["end", t_ms, reason, message, file, line]   reason: time | exit | error
and the simulator side reads them with commonlang.platform.simulator.program_event
and finished. A runner adds the records of its own devices.

A clock is any object with `now` (simulated ms) and `advance(ms)`, which raises
TimeUp at the end of the run; in a fleet it stops at every step boundary through
`FleetLink.reach`.

The lockstep protocol of a fleet (`colc sim --fleet`, commonlang/sim/fleet.py): the
spec holds "fleet": {"step_ms", "seed", "client"}; the virtual clock stops at every
multiple of step_ms, the runner writes
    ["sync", t_ms]                          everything before t_ms is written
and waits on stdin for the coordinator's line
    ["go", [[t_ms, "connack"], [t_ms, "message", topic, payload], [t_ms, "disconnect"]],
     [[t_ms, ...input change]]]
with what reaches this robot in the next step and, in an arena, what its sensors
see from t_ms on (in the runner's own form). The program's paho-mqtt is the
stand-in, whose traffic goes out as
    ["mqtt", t_ms, "connect" | "subscribe" | "unsubscribe" | "publish" | "disconnect", args...]

This module runs inside the runner's process: it imports nothing of the compiler.
"""

from __future__ import annotations

import json
import os
import runpy
import sys
import traceback
from collections.abc import Callable
from typing import IO, Any, Protocol

# what one printed line costs on the virtual clock, unless the runner says otherwise
LINE_COST_MS = 0.1


class Clock(Protocol):
    """A runner's virtual clock: simulated milliseconds since the start."""

    @property
    def now(self) -> float: ...

    def advance(self, ms: float) -> None: ...


class TimeUp(BaseException):
    """Raised into the program when the simulated duration is over; a BaseException
    so that the program's `except Exception` does not swallow it."""


class FleetLink:
    """The runner's side of a fleet's lockstep, and the network under the paho
    stand-in: the clock stops at each step boundary to exchange traffic with the
    coordinator (see the module's doc)."""

    def __init__(self, step_ms: float, end_ms: float, output: Output,
                 commands: IO[str]) -> None:
        self.step = float(step_ms)
        self.end = end_ms
        self.output, self.commands = output, commands
        self.steps = 1                # the next boundary is steps * step
        self.pending: list[list[Any]] = []    # deliveries [t_ms, kind, ...], by time
        self.clock: Clock | None = None       # the runner's, once it has made it
        # takes the arena's input changes of a `go`
        self.on_inputs: Callable[[list[Any]], None] | None = None

    def _clock(self) -> Clock:
        assert self.clock is not None, "the runner sets the clock before the program runs"
        return self.clock

    def reach(self, target: float, move_to: Callable[[float], None]) -> None:
        """Move the clock towards target, stopping at every boundary before the end."""
        while True:
            boundary = self.steps * self.step
            if boundary > target or boundary >= self.end:
                return
            move_to(boundary)
            self.sync(boundary)
            self.steps += 1

    def sync(self, boundary: float) -> None:
        self.output.record("sync", boundary)
        self.output.stream.flush()
        line = self.commands.readline()
        if not line:                  # the coordinator is gone: nothing more to simulate
            raise TimeUp()
        command = json.loads(line)
        if len(command) > 2 and command[2] and self.on_inputs is not None:
            self.on_inputs(command[2])
        self.pending.extend(command[1])
        self.pending.sort(key=lambda delivery: delivery[0])

    # the paho stand-in's network
    def now(self) -> float:
        return self._clock().now

    def send(self, op: str, *args: object) -> None:
        self.output.record("mqtt", self._clock().now, op, *args)

    def due(self) -> list[list[Any]]:
        count = 0
        while count < len(self.pending) and self.pending[count][0] <= self._clock().now:
            count += 1
        due, self.pending = self.pending[:count], self.pending[count:]
        return [delivery[1:] for delivery in due]


def install_network(link: FleetLink) -> None:
    """Make the stand-in the program's paho.mqtt.client."""
    import types

    from commonlang.platform import paho_standin

    paho_standin.attach(link)
    paho, paho_mqtt = types.ModuleType("paho"), types.ModuleType("paho.mqtt")
    paho.__path__, paho_mqtt.__path__ = [], []
    vars(paho)["mqtt"], vars(paho_mqtt)["client"] = paho_mqtt, paho_standin
    sys.modules.update({"paho": paho, "paho.mqtt": paho_mqtt,
                        "paho.mqtt.client": paho_standin})


class Output:
    """Writes the result records to the runner's own stdout."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream

    def record(self, *fields: object) -> None:
        self.stream.write(json.dumps(fields) + "\n")


class ProgramOutput:
    """The program's sys.stdout or sys.stderr (both are the brick's console): each
    complete line becomes a record at its time."""

    def __init__(self, clock: Clock, output: Output, stream: str = "stdout",
                 line_cost_ms: float = LINE_COST_MS) -> None:
        self.clock, self.output, self.buffer = clock, output, ""
        self.stream = stream
        self.line_cost_ms = line_cost_ms

    def write(self, text: str) -> int:
        self.buffer += text
        while "\n" in self.buffer:
            line, self.buffer = self.buffer.split("\n", 1)
            self.output.record("line", self.clock.now, line, self.stream)
            self.clock.advance(self.line_cost_ms)
        return len(text)

    def flush(self) -> None:
        pass

    def close_line(self) -> None:
        """A last line without its newline still counts."""
        if self.buffer:
            self.output.record("line", self.clock.now, self.buffer, self.stream)
            self.buffer = ""

    def isatty(self) -> bool:
        return False


def trace_hooks(clock: Clock, output: Output) -> dict[str, Callable[..., Any]]:
    """The functions a traced program calls to report what it does."""

    def trace(name: str, *args: object) -> None:
        output.record("meta", clock.now, name, list(args))

    def default(name: str, value: object) -> object:
        output.record("absent", clock.now, name, "default")
        return value

    def skipped(name: str) -> None:
        output.record("absent", clock.now, name, "skipped")

    def fault(line: int) -> None:
        output.record("fault", clock.now, line)

    return {"_colc_trace": trace, "_colc_default": default, "_colc_skipped": skipped,
            "_colc_fault": fault}


def _error_location(exc: BaseException, program: str) -> tuple[str, int]:
    """The innermost frame of the exception that is in the program itself."""
    frames = [f for f in traceback.extract_tb(exc.__traceback__)
              if os.path.abspath(f.filename) == program]
    if frames:
        return frames[-1].filename, frames[-1].lineno or 0
    return program, 0


def run_program(program: str, clock: Clock, output: Output,
                line_cost_ms: float = LINE_COST_MS) -> tuple[str, str, str, int]:
    """Run the generated program as __main__ with the trace hooks, its console on the
    trace as `line` records, until it ends or the virtual clock reaches the end;
    (reason, message, file, line) for the `end` record: 'time', 'exit' or 'error'
    (the program's own failure, located in it). Each printed line costs
    `line_cost_ms` of simulated time (a console write is not free on a robot)."""
    reason, message, file, line = "time", "", "", 0
    sys.argv = [program]
    sys.path.insert(0, os.path.dirname(program))
    program_output = sys.stdout = ProgramOutput(clock, output, "stdout", line_cost_ms)
    program_errors = sys.stderr = ProgramOutput(clock, output, "stderr", line_cost_ms)
    try:
        runpy.run_path(program, init_globals=trace_hooks(clock, output), run_name="__main__")
        reason = "exit"
    except TimeUp:
        pass
    except SystemExit as exc:
        reason, message = "exit", "" if exc.code in (None, 0) else str(exc.code)
    except BaseException as exc:            # the program's own failure, reported
        reason = "error"
        message = "".join(traceback.format_exception_only(type(exc), exc)).strip()
        file, line = _error_location(exc, program)
    finally:
        sys.stdout, sys.stderr = sys.__stdout__, sys.__stderr__
        program_output.close_line()
        program_errors.close_line()
    return reason, message, file, line


def join_fleet(spec: dict[str, Any], output: Output) -> FleetLink | None:
    """In a fleet (the spec says so): the lockstep link to the coordinator, with the
    network in place of paho's; None for a run on its own."""
    if "fleet" not in spec:
        return None
    import random

    link = FleetLink(spec["fleet"]["step_ms"], float(spec["duration_ms"]), output, sys.stdin)
    install_network(link)
    # the robot code's own randomness (MqttLink's backoff) follows the run's seed
    random.seed("{}/{}".format(spec["fleet"]["seed"], spec["fleet"]["client"]))
    return link
