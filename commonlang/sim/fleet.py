"""`colc sim --fleet`: every target pair of every script in a file, run together in
one virtual time and talking through one virtual MQTT broker (broker.py).

    plan_fleet   compile (trace=True), read the scenario, bind each robot's inputs and
                 its link settings ([network] tables), check that every robot's
                 simulator can run in a fleet; run nothing
    run_fleet    start every robot's program (one process each), then lockstep:
                 every robot runs to the next step boundary and reports what it sent;
                 the broker routes it; each robot gets what reaches it in the next step

The step is the shortest time from anything a robot sends to anything it can cause
at a robot (twice the shortest link latency), so nothing a robot does within a step
can reach another robot within the same step, and every message arrives exactly
when its links say. Below 1 ms of latency the step stays 1 ms and a message
arrives at the next boundary if that is later (FleetRun.step_ms says which).

A robot is named `Script/Configuration` ('Follower/EV3_1') in the broker, the
scenario's [network.NAME] and [inputs.NAME] sections, and the merged trace, whose
lines are `t_ms ROBOT source name detail`; messages appear as `send TOPIC "payload"`
at the sender, `receive TOPIC "payload" from ROBOT` at each receiver and
`lost TOPIC ...` where the network dropped one; `net` events are the connection
(connect, connack, subscribe, a drop by the broker).

A scenario with an [arena] puts the robots on one floor (world.py; the calls per
step are in fleet_world.py): after each step the coordinator hands the world every
robot's wheel speed changes, moves it to the boundary and gives each robot what its
sensors see there with its next step; contacts are `world` events of the trace.
FleetRun keeps every delivered message and every lost one for the sequence chart
(sequence.py).
"""

from __future__ import annotations

import time
from collections.abc import Container, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.driver import Output
from commonlang.messaging.line import escape
from commonlang.platform.sim_robot import SimRobot, Timeline, bind_inputs, load_robot
from commonlang.platform.simulator import FleetMember, Lockstep, ProgramFailed, Simulator, Speeds
from commonlang.platform.trace import Event, string_literal
from commonlang.robots.lookup import RobotFileUse
from commonlang.sim.broker import Delivery, LinkSettings, Lost, VirtualBroker
from commonlang.sim.fleet_world import (
    arena_world,
    initial_inputs,
    overlaps,
    world_senses,
    world_takes,
)
from commonlang.sim.handover_trace import HandOverTrace
from commonlang.sim.scenario import Scenario
from commonlang.sim.simulator import SimRun, compiled, simulator_of, wheel_events

if TYPE_CHECKING:
    from commonlang.sim.broker import BrokerFactory
    from commonlang.sim.simulator import CompiledScript

MIN_STEP_MS = 1.0


@dataclass
class FleetRobot:
    name: str                   # 'Follower/EV3_1'
    output: Output
    robot: SimRobot
    inputs: dict[str, Timeline]
    simulator: Simulator
    link: LinkSettings
    start: tuple[float, float, float] = (0.0, 0.0, 90.0)  # x_mm, y_mm, heading ([start.NAME])
    radius_mm: float | None = None      # its body in an arena (None: from its track)


@dataclass
class FleetPlan:
    scenario: Scenario
    duration_ms: float
    robots: list[FleetRobot]    # in the file's order
    seed: int
    warnings: list[Diagnostic]
    robot_files: list[RobotFileUse] = field(default_factory=list)


@dataclass
class FleetRun:
    runs: list[SimRun]          # per robot, its events with its messages
    names: list[str]            # the robots' names, in the same order
    seed: int
    step_ms: float
    wall_s: float
    deliveries: list[Delivery] = field(default_factory=list)   # of each message
    lost: list[Lost] = field(default_factory=list)

    def merged(self) -> list:
        """(robot name, Event) of every robot, by time; at one time in the fleet's
        order of robots, and each robot's events in its own order."""
        tagged = [(event.t_ms, index, order, self.names[index], event)
                  for index, run in enumerate(self.runs)
                  for order, event in enumerate(run.events)]
        return [(name, event) for *_, name, event in sorted(tagged,
                                                             key=lambda x: x[:3])]

    def lines(self, sources: Container[str] | None = None, unit: bool = False) -> list[str]:
        """The merged trace's lines (only the events of `sources`, when given; with
        `unit`, each time followed by "ms", as `colc sim` prints them)."""
        return [fleet_line(name, event, unit) for name, event in self.merged()
                if sources is None or event.source in sources]


def trace_text(plan: FleetPlan, fleet: FleetRun) -> str:
    """What `colc sim --fleet --trace FILE` writes: a header line naming the robots,
    the scenario, the duration and the seed, then the merged trace."""
    scenario = plan.scenario.file or "no scenario"
    header = (f"# fleet: {', '.join(fleet.names)}; {scenario}; "
              f"{plan.duration_ms:g} ms; seed {fleet.seed}\n")
    return header + "".join(line + "\n" for line in fleet.lines())


def fleet_line(name: str, event: Event, unit: bool = False) -> str:
    return f"{event.t_ms:.3f}{' ms' if unit else ''} {name} {event.source} {event.name} " \
           f"{event.detail}".rstrip()


def robot_name(output: Output) -> str:
    return f"{output.script}/{output.config}"


def plan_fleet(script: str | Path, scenario_path: str | Path | None = None,
               only: str | None = None, duration_ms: float | None = None,
               config_paths: Iterable[str | Path] = (), seed: int = 0,
               ready: CompiledScript | None = None, scenario: Scenario | None = None
               ) -> FleetPlan:
    """Compile, read and check everything a fleet run needs; run nothing. `ready`
    (simulator.compile_script) and `scenario` (load_scenario) skip the compile and
    the read."""
    result, scenario, duration_ms, names = compiled(script, scenario_path, only,
                                                    duration_ms, config_paths, ready,
                                                    scenario)
    robots, problems = [], []
    for output in result.outputs:
        simulator, why = simulator_of(output)
        if simulator is None:
            problems.append(_pair_diagnostic(
                script, output, f"colc sim cannot simulate ({output.kind}, "
                f"{output.config}) of script '{output.script}': {why}", code="E0706"))
            continue
        if type(simulator).fleet_member is Simulator.fleet_member:
            problems.append(_pair_diagnostic(
                script, output, f"({output.kind}, {output.config}) of script "
                f"'{output.script}' is not yet simulated in a fleet: colc sim --fleet "
                f"runs only robots whose simulator has a lockstep, and its simulator "
                f"'{simulator.name}' has none yet",
                notes=("colc sim --fleet --target NAME runs only the robots NAME selects "
                       "(a script, a configuration, a kind or Script/Configuration)",)))
            continue
        try:
            robot = load_robot(output.program, simulator)
            inputs = bind_inputs(scenario, robot, names, script=output.script)
        except CompileError as exc:
            problems.extend(d for d in exc.diagnostics if d not in problems)
            continue
        x_mm, y_mm, heading_deg, radius = scenario.start_of(_scopes(output))
        robots.append(FleetRobot(robot_name(output), output, robot, inputs, simulator,
                                 _link(scenario, output), (x_mm, y_mm, heading_deg), radius))
    for section, lines in (("network", scenario.network_lines),
                           ("start", scenario.start_lines)):
        for scope, line in lines.items():
            if scope and scope not in names:
                problems.append(Diagnostic(
                    Severity.ERROR, f"[{section}.{scope}] names no robot of the fleet (its "
                    f"names: {', '.join(sorted(names))})", scenario.file, line, code="E0703"))
    if problems:
        raise CompileError(problems)
    if not robots:
        raise CompileError([Diagnostic(Severity.ERROR, "colc sim --fleet: no robot to "
                                       "simulate", str(script), code="E0712")])
    fleet_plan = FleetPlan(scenario, duration_ms, robots, seed, list(result.diagnostics),
                           result.robot_files)
    for name, what in overlaps(fleet_plan):
        fleet_plan.warnings.append(Diagnostic(
            Severity.WARNING, f"{name} starts inside {what} of the arena: it can only "
            f"drive out of it", scenario.file,
            next((scenario.start_lines[s]
                  for s in reversed(_scopes(_output_of(fleet_plan, name)))
                  if s in scenario.start_lines), scenario.arena_line), code="W0702"))
    return fleet_plan


def _output_of(ready, name):
    return next(r.output for r in ready.robots if r.name == name)


def plan_setups(script: str | Path, scenario_path: str | Path | None = None,
                duration_ms: float | None = None, config_paths: Iterable[str | Path] = (),
                seed: int = 0, ready: CompiledScript | None = None) -> list[FleetPlan]:
    """The fleet plans of a file's set-ups, for --compare: set-up N gives every
    script its N-th target pair (a script with fewer keeps its last), so
    Messages.commonlang's Follower is the Shield-Bot in set-up 1 and the EV3 in
    set-up 2 while the Coordinator is the same EV3 in both. `ready` as for plan_fleet."""
    whole = plan_fleet(script, scenario_path, None, duration_ms, config_paths, seed, ready)
    by_script: dict[str, list[FleetRobot]] = {}
    for fleet_robot in whole.robots:
        by_script.setdefault(fleet_robot.output.script, []).append(fleet_robot)
    count = max(len(robots) for robots in by_script.values())
    if count < 2:
        raise CompileError([Diagnostic(
            Severity.ERROR, "colc sim --fleet --compare needs a script with at least two "
            "target pairs: each set-up gives every script one of them", str(script),
            code="E0712")])
    from dataclasses import replace

    return [replace(whole, robots=[robots[min(n, len(robots) - 1)]
                                   for robots in by_script.values()])
            for n in range(count)]


def _scopes(output) -> tuple:
    """The names a scenario section may give a robot, the most general first."""
    return ("", output.kind, output.config, output.script, robot_name(output))


def _link(scenario, output) -> LinkSettings:
    """The most specific setting of each key: "Script/Config", Script, Config, Kind,
    then [network]."""
    settings = {}
    for scope in _scopes(output):
        settings.update(scenario.network.get(scope, {}))
    return LinkSettings(**settings)


def _pair_diagnostic(script, output, message, notes=(), code="E0706"):
    """A diagnostic at the target pair in the script's `targets` list."""
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import read_source

    line = col = 0
    length = 1
    try:
        program = parse(read_source(str(script), "CommonLang file"))
        for candidate in program.scripts:
            if candidate.name != output.script:
                continue
            for pair in candidate.targets:
                if (pair.kind, pair.config) == (output.kind, output.config):
                    line, col = pair.line, pair.kind_col or pair.col
                    length = max(1, pair.config_col + len(pair.config) - col) \
                        if pair.config_col else len(pair.kind)
    except CompileError:          # it compiled a moment ago; the location is a bonus
        pass
    return Diagnostic(Severity.ERROR, message, str(script), line, col, length, tuple(notes),
                      code=code)


def _member(robot: FleetRobot, inputs: dict[str, Timeline], duration_ms: float,
            lockstep: Lockstep) -> FleetMember:
    member = robot.simulator.fleet_member(robot.output, robot.robot, inputs, duration_ms,
                                          lockstep)
    assert member is not None, "plan_fleet keeps only robots whose simulator has a lockstep"
    return member


def run_fleet(plan: FleetPlan, network: BrokerFactory | None = None) -> FleetRun:
    """Run every robot of the plan together; a FleetRun with one SimRun each.
    `network(links, seed)` makes the broker: the virtual one by default, a real one
    for --broker (real_broker.RealNetwork)."""
    names = [r.name for r in plan.robots]
    broker = (network or VirtualBroker)({r.name: r.link for r in plan.robots}, plan.seed)
    step = max(broker.min_delay_ms(), MIN_STEP_MS)
    world = arena_world(plan)                    # None without an [arena]
    inputs = initial_inputs(world, plan)
    members = {r.name: _member(r, inputs[r.name], plan.duration_ms,
                               Lockstep(r.name, step, plan.seed))
               for r in plan.robots}
    # send, receive, net, lost events
    traffic_events: dict[str, list[Event]] = {name: [] for name in names}
    handovers = HandOverTrace()                  # what team hand-over messages mean
    deliveries: list[Delivery] = []
    ended: dict[str, float] = {}        # robot name -> when its run ended
    started = time.perf_counter()
    try:
        for member in members.values():
            member.start()
        steps = 1
        while len(ended) < len(names):
            live = [n for n in names if n not in ended]
            for name in live:
                traffic, ended_at = members[name].run_step()
                for t_ms, op, args in traffic:
                    _send(broker, traffic_events[name], name, t_ms, op, args)
                    if op == "publish":
                        handovers.sent(name, t_ms, args[0], args[1])
                if ended_at is not None:
                    ended[name] = ended_at
                    broker.disconnect(name, ended_at)
                if world is not None:
                    world_takes(world, name, members[name], ended_at)
            boundary = steps * step
            if world is not None:
                world_senses(world, members, ended, boundary)
            due: dict[str, list[Delivery]] = {name: [] for name in names}
            for delivery in broker.advance(boundary + step):
                due[delivery.client].append(delivery)
            for name in names:
                if name in ended:
                    continue
                handed = [_at_least(d, boundary) for d in due[name]]
                traffic_events[name].extend(_received(d) for d in handed)
                for d in handed:
                    if d.kind == "message":
                        handovers.received(name, d.t_ms, d.sender, d.payload)
                deliveries.extend(d for d in handed if d.kind == "message")
                members[name].go(handed)
            steps += 1
        for lost in broker.lost:
            if not lost.to:
                traffic_events[lost.sender].append(Event(
                    lost.t_ms, "lost", escape(lost.topic, topic=True),
                    f"{string_literal(lost.payload)} on the way to the broker"))
            else:
                traffic_events[lost.to].append(Event(
                    lost.t_ms, "lost", escape(lost.topic, topic=True),
                    f"{string_literal(lost.payload)} from {lost.sender} on the way "
                    f"from the broker"))
        for name, events in handovers.events.items():
            traffic_events[name].extend(events)
        results: dict[str, tuple[list[Event], Speeds, list[Diagnostic]]] = {}
        for name in names:
            try:
                events, speeds = members[name].finish()
                results[name] = (events, speeds, [])
            except ProgramFailed as exc:
                results[name] = (exc.events, exc.speeds, exc.diagnostics)
    finally:
        for member in members.values():
            member.stop()
    wall = time.perf_counter() - started
    runs: list[SimRun] = []
    for fleet_robot in plan.robots:
        name = fleet_robot.name
        events, speeds, failure = results[name]
        end = events[-1]
        extra = [e for e in traffic_events[name] if e.t_ms < end.t_ms]
        wheels = [e for e in wheel_events(speeds) if e.t_ms <= end.t_ms]
        if world is not None:
            extra += [e for e in world.bodies[name].events if e.t_ms < end.t_ms]
        events = sorted(events[:-1] + wheels + extra, key=lambda e: e.t_ms) + [end]
        runs.append(SimRun(fleet_robot.output, fleet_robot.robot, events, speeds,
                           plan.duration_ms, wall, fleet_robot.start, True,
                           failure=failure,
                           poses=world.bodies[name].poses if world is not None else None))
    return FleetRun(runs, names, plan.seed, step, wall, deliveries, list(broker.lost))


def simulate_fleet(script: str | Path, scenario_path: str | Path | None = None,
                   only: str | None = None, duration_ms: float | None = None,
                   config_paths: Iterable[str | Path] = (), seed: int = 0) -> FleetRun:
    return run_fleet(plan_fleet(script, scenario_path, only, duration_ms, config_paths,
                                seed))


def _send(broker, events, name, t_ms, op, args):
    """What a robot sent: to the broker, and as its events."""
    if op == "connect":
        broker.connect(name, t_ms)
        events.append(Event(t_ms, "net", "connect"))
    elif op == "disconnect":
        broker.disconnect(name, t_ms)
        events.append(Event(t_ms, "net", "disconnect"))
    elif op in ("subscribe", "unsubscribe"):
        getattr(broker, op)(name, args[0], t_ms)
        events.append(Event(t_ms, "net", op, escape(args[0], topic=True)))
    elif op == "publish":
        broker.publish(name, args[0], args[1], t_ms)
        events.append(Event(t_ms, "send", escape(args[0], topic=True),
                            string_literal(args[1])))


def _at_least(delivery, boundary):
    """A delivery that is due before the step it is handed over in (links under
    MIN_STEP_MS / 2) arrives at the step's start."""
    if delivery.t_ms >= boundary:
        return delivery
    from dataclasses import replace

    return replace(delivery, t_ms=boundary)


def _received(delivery) -> Event:
    if delivery.kind == "message":
        return Event(delivery.t_ms, "receive", escape(delivery.topic, topic=True),
                     f"{string_literal(delivery.payload)} from {delivery.sender}")
    if delivery.kind == "connack":
        return Event(delivery.t_ms, "net", "connack")
    return Event(delivery.t_ms, "net", "dropped", string_literal(delivery.reason))
