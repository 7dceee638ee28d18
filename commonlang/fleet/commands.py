"""Each robot of a fleet as the `colc build` / `colc flash` command line that handles
it alone, so a fleet is built and put onto its robots by exactly the code that does
it for one robot (cli/build.py, cli/flash.py and the deployers behind them).

The broker of the fleet file becomes the build parameters the robots' kinds
declare: MQTT_HOST and MQTT_PORT, MQTT_USERNAME and MQTT_PASSWORD from the
environment, and MQTT_CLIENT_ID = the robot's name (a broker drops a client when
another connects with its id, so every robot gets its own). A robot's own
`defines` win. Only parameters some robot kind of the script declares are given:
`colc build` refuses a -D that names none.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable
from dataclasses import dataclass
from pathlib import Path

from commonlang.diagnostics import Diagnostic
from commonlang.fleet.fleet_file import Credentials, Fleet, FleetRobot
from commonlang.frontend.syntax import Program
from commonlang.robots.model import Parameter

SECRET_PARAMETERS = ("MQTT_PASSWORD",)


@dataclass(frozen=True)
class RobotCommand:
    """One robot's command: `words` for colc's own parser, and what to show."""

    robot: FleetRobot
    words: tuple[str, ...]

    def shown(self) -> str:
        """The command line as the user could type it, secrets masked."""
        out = []
        for word in self.words:
            name, sep, _ = word.partition("=")
            out.append(f"{name}=***" if sep and name in SECRET_PARAMETERS else word)
        return "colc " + " ".join(_quoted(w) for w in out)


def _quoted(word: str) -> str:
    import shlex

    return shlex.quote(word)


def check_targets(fleet: Fleet, robots: Iterable[FleetRobot]) -> None:
    """Before any robot is handled: each robot's `target` names exactly one target
    pair of its script (a CompileError at the fleet file's `target` otherwise). A
    script that does not parse is left for its robot's own build to report, so the
    other robots still go on."""
    from commonlang.diagnostics import CompileError, Severity
    from commonlang.driver import target_choices
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import read_source

    problems: list[Diagnostic] = []
    programs: dict[Path, Program | None] = {}      # None: it does not parse
    for robot in robots:
        if robot.script not in programs:
            try:
                programs[robot.script] = parse(read_source(str(robot.script),
                                                           "CommonLang file"))
            except CompileError:
                programs[robot.script] = None
        program = programs[robot.script]
        if program is None:
            continue
        pairs = [(script.name, pair.config) for script in program.scripts
                 for pair in script.targets
                 if robot.target in (pair.kind, pair.config, script.name,
                                     f"{script.name}/{pair.config}")]
        if len(pairs) == 1:
            continue
        choices = ", ".join(target_choices(program))
        what = "no target pair" if not pairs else f"{len(pairs)} target pairs"
        place = robot.target_place
        problems.append(Diagnostic(
            Severity.ERROR, f"robot '{robot.name}': target '{robot.target}' names {what} "
            f"of {robot.script.name}; a robot runs one (choose one of: {choices})",
            fleet.file, place.line, place.col, place.length, code="E0904"))
    if problems:
        raise CompileError(problems)


def declared_parameters(script: str | Path, config_paths: Iterable[str | Path] = (),
                        target: str | None = None) -> dict[str, Parameter]:
    """{name: Parameter} of the build parameters of every robot kind the script's
    targets use, or only those `target` selects (as --target does)."""
    from commonlang.driver import check_source
    from commonlang.frontend.source import read_source

    front = check_source(read_source(str(script), "CommonLang file"), tuple(config_paths))
    declared: dict[str, Parameter] = {}
    for checked in front.checked.scripts:
        for pair in checked.script.targets:
            names = (pair.kind, pair.config, checked.script.name,
                     f"{checked.script.name}/{pair.config}")
            if target is not None and target not in names:
                continue
            robot = front.robots.get((pair.kind, pair.config))
            for parameter in robot.kind.parameters if robot is not None else ():
                declared.setdefault(parameter.name, parameter)
    return declared


def broker_defines(fleet: Fleet, robot: FleetRobot, credentials: Credentials,
                   declared: Collection[str]) -> dict[str, str]:
    """{parameter: value} for one robot: from the broker, then its own defines.
    `declared` holds the names of its kinds' parameters (a {name: Parameter} tells
    too which of them embed a file)."""
    values = {"MQTT_CLIENT_ID": robot.name}
    if fleet.broker is not None:
        values.update(MQTT_HOST=fleet.broker.host, MQTT_PORT=str(fleet.broker.port))
        if fleet.broker.tls:
            # the robot's own path to its authority: the fleet file's is the host's;
            # a board without a file system (embed) gets the host's file built in
            ca_parameter = declared.get("MQTT_CA_FILE") if isinstance(declared, dict) else None
            embedded = bool(getattr(ca_parameter, "embed", ""))
            values.update(MQTT_TLS="true",
                          MQTT_CA_FILE=fleet.broker.ca_file if embedded
                          else fleet.broker.robot_ca_file,
                          MQTT_TLS_INSECURE="true" if fleet.broker.insecure else "false")
        if credentials.username:
            values["MQTT_USERNAME"] = credentials.username
        if credentials.password:
            values["MQTT_PASSWORD"] = credentials.password
    chosen = {name: value for name, value in values.items() if name in declared}
    chosen.update(robot.defines)
    return chosen


def robot_command(action: str, fleet: Fleet, robot: FleetRobot, output: Path,
                  defines: dict) -> RobotCommand:
    """`colc build --compile ...` (action build) or `colc flash ...` for one robot;
    its programs go to output/NAME."""
    words = ["build", str(robot.script), "--compile"] if action == "build" else \
        ["flash", str(robot.script)]
    words += ["--target", robot.target, "-o", str(Path(output) / robot.name)]
    for folder in fleet.config_paths:
        words += ["--config-path", folder]
    for name, value in defines.items():
        words += ["-D", f"{name}={value}"]
    if robot.board:
        words += ["--board", robot.board]
    if action != "build":
        if robot.port:
            words += ["--port", robot.port]
        else:
            words += ["--host", robot.host]
            if robot.user:
                words += ["--user", robot.user]
            if robot.remote_dir:
                words += ["--remote-dir", robot.remote_dir]
    return RobotCommand(robot, tuple(words))
