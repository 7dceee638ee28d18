"""The simulator's one flow: compile the script with trace=True, read the scenario
and each robot's <simulation> sections, check them all, then run every real
generated program on its target's runner and collect what it did.

    script --compile_file(trace=True)--> programs --+--> each target's Simulator
    scenario --load_scenario--> inputs --bind_inputs+    (simavr, python-ev3dev2, ...)
                                                     --> SimRun: events, calls, path

Which simulator runs a program is data: its target's target.toml names one
(commonlang/platform/simulator.py, registered under `colc.simulators`).

Every input problem (script, robot files, scenario) is reported before anything
runs, as CompileError diagnostics.
"""

from __future__ import annotations

import time
from collections.abc import Collection, Iterable
from dataclasses import dataclass, field
from pathlib import Path

from commonlang import plugins
from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.driver import CompileOptions, CompileResult, Output, compile_file
from commonlang.platform.drive_model import Pose, integrate_path
from commonlang.platform.sim_robot import SimRobot, Timeline, bind_inputs, load_robot
from commonlang.platform.simulator import ProgramFailed, Simulator, Speeds
from commonlang.platform.trace import Event, MetaCall, metamethod_calls
from commonlang.robots.lookup import RobotFileUse
from commonlang.sim.scenario import DEFAULT_DURATION_MS, Scenario, load_scenario


@dataclass
class SimRun:
    """One target pair, simulated."""

    output: Output
    robot: SimRobot
    events: list[Event]         # by time
    speeds: Speeds
    duration_ms: float
    wall_s: float
    start: tuple[float, float, float] = (0.0, 0.0, 90.0)
    qualified: bool = False     # the file has several scripts: name the script too
    failure: list[Diagnostic] = field(default_factory=list)   # the program failed
    poses: list[Pose] | None = None  # its path as a fleet's arena moved it (walls stop it)
    _calls: list[MetaCall] | None = field(default=None, repr=False)

    @property
    def label(self) -> str:
        """'ShieldBot1 (ArduinoShieldBot)', or 'Follower/ShieldBot1 (ArduinoShieldBot)'
        when the file holds several scripts."""
        prefix = f"{self.output.script}/" if self.qualified else ""
        return f"{prefix}{self.robot.config} ({self.robot.kind})"

    @property
    def calls(self) -> list[MetaCall]:
        if self._calls is None:
            self._calls = metamethod_calls(self.events)
        return self._calls

    @property
    def end(self) -> Event:
        return self.events[-1]

    @property
    def implemented(self) -> set[str]:
        """The metamethods this robot kind implements."""
        return set(self.output.program.kind.metamethods)

    def path(self) -> list[Pose]:
        """The robot's path [Pose] from the differential-drive model."""
        if self.poses is not None:
            return self.poses
        return integrate_path(self.speeds.get("left", []), self.speeds.get("right", []),
                              self.robot.track_width_mm, self.end.t_ms, self.start)

    def realtime_factor(self) -> float:
        return (self.end.t_ms / 1000.0) / self.wall_s if self.wall_s > 0 else float("inf")


@dataclass
class Plan:
    """Everything checked and ready to run."""

    scenario: Scenario
    duration_ms: float
    targets: list[tuple[Output, SimRobot, dict[str, Timeline], Simulator]]
    warnings: list[Diagnostic]
    robot_files: list[RobotFileUse] = field(default_factory=list)


def simulator_of(output: Output) -> tuple[Simulator, None] | tuple[None, str]:
    """(the Simulator of an output's target, None) or (None, why there is none)."""
    target = output.target
    if not target.simulator:
        return None, f"target '{target.name}' names no simulator"
    try:
        return output.target.simulator_plugin(), None
    except plugins.PluginError as exc:
        return None, str(exc)


@dataclass(frozen=True)
class CompiledScript:
    """A script compiled for simulation once, to be planned against many scenarios
    (colc sweep): the traced compile of the pairs `only` selected and every name a
    scenario section may give a robot of the file."""

    script: str
    only: str | None
    result: CompileResult
    names: frozenset[str]


def compile_script(script: str | Path, only: str | None = None,
                   config_paths: Iterable[str | Path] = (),
                   leave_out: Collection[str] = frozenset(),
                   plan_timeout_s: float | None = None) -> CompiledScript:
    """The traced compile every simulation of `script` starts from; CompileError
    (also for a pair whose simulator refuses its robot kind) before anything runs.
    `leave_out`: Script/Configuration names of pairs not to compile (nor run);
    `plan_timeout_s`: how long each goal may take to plan (None: the default)."""
    refused, names = refusals(script, only, config_paths, leave_out, plan_timeout_s)
    if refused:
        raise CompileError(refused)
    result = compile_file(script, CompileOptions(config_paths=tuple(config_paths), only=only,
                                                 leave_out=frozenset(leave_out), trace=True,
                                                 plan_timeout_s=plan_timeout_s))
    names |= {name for o in result.outputs
              for name in (o.kind, o.config, o.script, f"{o.script}/{o.config}")}
    return CompiledScript(str(script), only, result, frozenset(names))


def compiled(script: str | Path, scenario_path: str | Path | None, only: str | None,
             duration_ms: float | None, config_paths: Iterable[str | Path],
             ready: CompiledScript | None = None, scenario: Scenario | None = None
             ) -> tuple[CompileResult, Scenario, float, set[str]]:
    """What every simulation starts from: (the traced compile of the pairs `only`
    selects, the scenario, the duration, every name a scenario section may give a
    robot of the file -- also those --target leaves out). `ready` is that compile
    done before (compile_script), `scenario` the scenario read before."""
    if ready is None:
        ready = compile_script(script, only, config_paths)
    if scenario is None:
        scenario = load_scenario(scenario_path) if scenario_path else Scenario("")
    if duration_ms is None:
        duration_ms = scenario.duration_ms or DEFAULT_DURATION_MS
    return ready.result, scenario, duration_ms, set(ready.names)


def refusals(script: str | Path, only: str | None, config_paths: Iterable[str | Path],
             leave_out: Collection[str] = frozenset(), plan_timeout_s: float | None = None
             ) -> tuple[list[Diagnostic], set[str]]:
    """(a diagnostic at each target pair, of those `only` selects, whose simulator
    refuses its robot kind (Simulator.refusal), every name a scenario section may
    give a robot of the file), from the front end alone: a program colc sim cannot
    run is not compiled (its build parameters, say) first."""
    from commonlang import targets
    from commonlang.driver import _target_names, check_source
    from commonlang.frontend.source import read_source

    try:
        front = check_source(read_source(str(script), "CommonLang file"), config_paths,
                             plan_timeout_s=plan_timeout_s)
    except CompileError:
        return [], set()            # the compile reports it, with everything else
    problems, names = [], set()
    for script_node in front.program.scripts:
        for pair in script_node.targets:
            names |= {pair.kind, pair.config, script_node.name,
                      f"{script_node.name}/{pair.config}"}
            robot = front.robots.get((pair.kind, pair.config))
            if robot is None or (only is not None and
                                 only not in _target_names(script_node, pair)) or \
                    f"{script_node.name}/{pair.config}" in leave_out:
                continue
            try:
                simulator = targets.load(robot.kind.target).simulator_plugin()
            except (targets.TargetError, plugins.PluginError):
                continue            # said by the compile or by simulator_of
            why = simulator.refusal(robot.kind) if simulator is not None else None
            if why:
                length = max(1, pair.config_col + len(pair.config) - pair.kind_col) \
                    if pair.config_col and pair.kind_col else len(pair.kind)
                problems.append(Diagnostic(
                    Severity.ERROR, f"colc sim cannot simulate ({pair.kind}, {pair.config}) "
                    f"of script '{script_node.name}': {why}", str(script), pair.line,
                    pair.kind_col or pair.col, length,
                    ("colc sim --target NAME runs only the robots NAME selects (a script, "
                     "a configuration, a kind or Script/Configuration)",), code="E0706"))
    return problems, names


def plan(script: str | Path, scenario_path: str | Path | None = None, only: str | None = None,
         duration_ms: float | None = None, config_paths: Iterable[str | Path] = (),
         ready: CompiledScript | None = None, scenario: Scenario | None = None) -> Plan:
    """Compile, read and check everything a simulation needs; run nothing. `ready`
    (compile_script) and `scenario` (load_scenario) skip the compile and the read."""
    result, scenario, duration_ms, robot_names = compiled(script, scenario_path, only,
                                                          duration_ms, config_paths,
                                                          ready, scenario)
    targets, problems = [], []
    for output in result.outputs:
        simulator, why = simulator_of(output)
        if simulator is None:
            problems.append(Diagnostic(
                Severity.ERROR, f"colc sim cannot simulate ({output.kind}, {output.config}): "
                f"{why}", output.program.kind.file, code="E0706"))
            continue
        try:
            robot = load_robot(output.program, simulator)
            inputs = bind_inputs(scenario, robot, robot_names, script=output.script)
        except CompileError as exc:
            problems.extend(d for d in exc.diagnostics if d not in problems)
            continue
        targets.append((output, robot, inputs, simulator))
    if problems:
        raise CompileError(problems)
    warnings = list(result.diagnostics)
    if scenario.arena is not None:
        warnings.append(Diagnostic(
            Severity.WARNING, "the scenario's [arena] is simulated only with colc sim "
            "--fleet (a single run takes its inputs from the scenario alone)",
            scenario.file, scenario.arena_line, code="W0701"))
    return Plan(scenario, duration_ms, targets, warnings, result.robot_files)


def run(plan_: Plan) -> list[SimRun]:
    """Run every planned target; [SimRun] in the script's target order."""
    runs = []
    qualified = len({output.script for output, _, _, _ in plan_.targets}) > 1
    for output, robot, inputs, simulator in plan_.targets:
        started = time.perf_counter()
        failure = []
        try:
            events, speeds = simulator.run(output, robot, inputs, plan_.duration_ms)
        except ProgramFailed as exc:          # keep what it did until it failed
            events, speeds, failure = exc.events, exc.speeds, exc.diagnostics
        wall = time.perf_counter() - started
        end = events[-1]
        # the drive model's last speed changes may come after the run ended
        wheels = [e for e in wheel_events(speeds) if e.t_ms <= end.t_ms]
        events = sorted(events[:-1] + wheels, key=lambda e: e.t_ms) + [end]
        runs.append(SimRun(output, robot, events, speeds, plan_.duration_ms, wall,
                           plan_.scenario.start, qualified, failure=failure))
    return runs


def simulate(script: str | Path, scenario_path: str | Path | None = None,
             only: str | None = None, duration_ms: float | None = None,
             config_paths: Iterable[str | Path] = ()) -> list[SimRun]:
    """plan() then run(): [SimRun] for every target pair (or those named `only`)."""
    return run(plan(script, scenario_path, only, duration_ms, config_paths))


def trace_text(ready: Plan, runs: Iterable[SimRun]) -> str:
    """What `colc sim --trace FILE` writes for single runs: each run's header line
    (`# LABEL: PROGRAM, SCENARIO, DURATION ms`), then its events."""
    from commonlang.platform.trace import format_trace

    scenario = ready.scenario.file or "no scenario"
    return "".join(f"# {sim_run.label}: {sim_run.output.path}, {scenario}, "
                   f"{ready.duration_ms:g} ms\n" + format_trace(sim_run.events)
                   for sim_run in runs)


def wheel_events(speeds: Speeds) -> list[Event]:
    return [Event(t, "wheel", side, f"{speed:.1f}mm/s")
            for side, changes in speeds.items() for t, speed in changes]
