"""The Simulator protocol: how `colc sim` runs one real generated program.

A simulator is registered under the entry-point group `colc.simulators`; a target's
target.toml names it (`simulator = "simavr"`). The simulator's flow (simulator.py)
compiles with trace=True, reads the robot's <simulation> sections into a SimRobot
(sim_robot.py: only the elements this simulator says it reads), binds the
scenario's inputs, and calls `run`:

    elements                 the <simulation> element names of robot kind files it
                             reads (pin-input, servo-wheel, ...)
    run(output, robot, inputs, duration_ms) -> (events, speeds)
                             events: trace.Event by time, the last one `end`;
                             speeds: {side: [(t_ms, mm_per_s)]} for the drive model

A program that fails while it runs raises ProgramFailed with what it did until then.

A simulator that can run its program in a fleet (`colc sim --fleet`, sim/fleet.py)
also offers

    fleet_member(output, robot, inputs, duration_ms, lockstep) -> a member that
                             runs to each step boundary and trades MQTT traffic
                             with the fleet's virtual broker (see FleetMember)

and returns None from it otherwise (the default): the fleet then says that this
robot is not yet simulated in a fleet.

    refusal(kind) -> str | None
                             why this simulator cannot run programs of a robot kind
                             (robots.model.RobotKind) at all, or None (the default).
                             It is asked before anything is compiled, so a pair it
                             cannot run is named at its place in the `targets` list
                             instead of failing with a build-parameter error or deep
                             inside a run (simavr cannot run an ESP8266).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.platform.sim_robot import SimRobot, Timeline
from commonlang.platform.trace import (
    DEFAULTED,
    SKIPPED,
    Event,
    arguments_text,
    end_after,
    fault_event,
    output_event,
    value_text,
)

if TYPE_CHECKING:
    from commonlang.driver import Output

    # (re-exported: what refusal() is asked about, for a platform's annotations)
    from commonlang.robots.model import RobotKind as RobotKind

# each wheel's speed changes, by side: {side: [(t_ms, mm_per_s)]}
Speeds = dict[str, list[tuple[float, float]]]
# the timelines of a robot's inputs, by input name (sim_robot.bind_inputs)
Inputs = Mapping[str, Timeline]
# a record a Python runner wrote (a JSON array): [kind, t_ms, ...]
RunnerRecord = Sequence[Any]
# a fleet member's MQTT traffic in one step: [(t_ms, op, args)]
Traffic = list[tuple[float, str, tuple[Any, ...]]]


class Delivery(Protocol):
    """What the fleet's virtual broker hands a member at t_ms (sim.broker.Delivery):
    kind 'connack', 'message' (a topic and its payload) or 'disconnect'."""

    @property
    def t_ms(self) -> float: ...
    @property
    def kind(self) -> str: ...
    @property
    def topic(self) -> str: ...
    @property
    def payload(self) -> str: ...


class ProgramFailed(CompileError):
    """The program itself failed (an exception in a robot file's native code, a
    recursion too deep for Python): the diagnostics, and what it did until then."""

    def __init__(self, diagnostics: Iterable[Diagnostic], events: list[Event],
                 speeds: Speeds) -> None:
        super().__init__(diagnostics)
        self.events, self.speeds = events, speeds


class Simulator:
    """Defaults for a simulator; the shipped ones extend it."""

    name = ""
    elements: frozenset[str] = frozenset()

    def run(self, output: Output, robot: SimRobot, inputs: Inputs,
            duration_ms: float) -> tuple[list[Event], Speeds]:
        raise NotImplementedError

    def fleet_member(self, output: Output, robot: SimRobot, inputs: Inputs,
                     duration_ms: float, lockstep: Lockstep) -> FleetMember | None:
        return None

    def refusal(self, kind: RobotKind) -> str | None:
        return None


@dataclass(frozen=True)
class Lockstep:
    """How a fleet member runs: its name on the broker, the step (every member stops
    at each multiple of step_ms), the run's seed."""

    client: str
    step_ms: float
    seed: int


class FleetMember(Protocol):
    """One robot of a fleet, running in its own process:

    start()                  start the program
    run_step() -> (traffic, ended_at)
                             let it run to the next boundary; traffic is
                             [(t_ms, op, args)] with op connect, subscribe,
                             unsubscribe, publish, disconnect; ended_at is the time
                             its run ended, or None while it goes on
    go(deliveries)           what reaches it in the next step: broker.Delivery
    finish() -> (events, speeds)   as Simulator.run; ProgramFailed as there
    stop()                   end its process, if it still runs

    and, to take part in a scenario's arena (sim/world.py; a member without them
    stands still at its start and sees only its scenario):

    wheels() -> [(t_ms, side, mm_per_s)]
                             its wheel speed changes since the last call (after
                             run_step)
    sense(changes)           [(t_ms, SimInput, value)]: what its sensors read from
                             t_ms on, to go with the next go()
    """

    def start(self) -> None: ...

    def run_step(self) -> tuple[Traffic, float | None]: ...

    def go(self, deliveries: Sequence[Delivery]) -> None: ...

    def finish(self) -> tuple[list[Event], Speeds]: ...

    def stop(self) -> None: ...


def input_events(robot: SimRobot, inputs: Inputs, duration_ms: float) -> list[Event]:
    """The `input` events: when the scenario changes one of the robot's inputs."""
    events = []
    for sim_input in robot.inputs:
        previous: object = None
        for t_ms, value in inputs[sim_input.name]:
            if t_ms < duration_ms and value != previous and \
                    not (t_ms == 0 and value == sim_input.default):
                events.append(Event(t_ms, "input", sim_input.name,
                                    f"{value_text(value)} ({sim_input.binding()})"))
            previous = value
    return events


def program_event(output: Output, record: RunnerRecord) -> Event | None:
    """The trace event of a record every Python runner writes the same way (a line the
    program printed, a metamethod call, a call left out, a fault), or None for a
    record of the runner's own devices."""
    kind, t_ms = record[0], record[1]
    if kind == "line":
        return output_event(t_ms, record[2], record[3])
    if kind == "meta":
        return Event(t_ms, "meta", record[2], arguments_text(record[3]))
    if kind == "absent":
        return Event(t_ms, "absent", record[2],
                     DEFAULTED if record[3] == "default" else SKIPPED)
    if kind == "fault":
        return fault_event(t_ms, output.program.source_file, record[2])
    return None


def finished(output: Output, what: str, end: RunnerRecord, events: list[Event],
             speeds: Speeds, fault: Event | None) -> tuple[list[Event], Speeds]:
    """(events, speeds) of a program a runner child ran, completed by the runner's
    `end` record (kind, t_ms, reason, message, file, line): ProgramFailed when the
    program itself failed, the end after a fault when it faulted. `what` names the
    program in the message ('the EV3 program')."""
    _, end_ms, reason, message, file, line = end
    events.sort(key=lambda e: e.t_ms)
    if reason == "error":
        raise ProgramFailed([Diagnostic(
            Severity.ERROR, f"{what} stopped at {end_ms:.0f} ms of simulated time: {message}",
            output.path, line if file else 0,
            notes=("the line is in the generated program: colc build writes it",), code="E0708")],
            events + [Event(end_ms, "end", "error", message)], speeds)
    # after a fault the program stops the motors, reports it and exits (halts)
    events.append(end_after(events, "fault", fault.t_ms, fault.detail) if fault else
                  Event(end_ms, "end", reason, message))
    return events, speeds
