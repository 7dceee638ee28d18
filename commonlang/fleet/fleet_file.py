"""Fleet files: the robots of a real fleet and their broker, read from TOML.

    [fleet]
    script = "Messages.commonlang"        # every robot's script unless it names its own
    config_path = ["robots"]              # more folders of robot files (optional)

    [broker]
    url = "mqtt://192.168.1.10:1883"
    username_env = "FLEET_MQTT_USER"      # the NAMES of environment variables:
    password_env = "FLEET_MQTT_PASSWORD"  # a secret never goes in this file

    [[robot]]
    name = "coordinator"
    target = "Coordinator/EV3_1"          # one target pair of the script
    host = "ev3-coordinator.local"        # SSH robots: host (user, remote_dir)

    [[robot]]
    name = "uno"
    target = "Follower/ShieldBot1"
    port = "/dev/ttyACM0"                 # serial robots: port (board, baud)

Paths are relative to the fleet file's folder. Every problem is reported at once,
each at its key or value (file:line:col). A scenario file given by mistake is
recognised and said to be one. docs/fleet-real.md documents the format.
"""

from __future__ import annotations

import os
import re
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.fleet.toml_places import NOWHERE, KeyPlaces, Place, Problem, read_toml

_TOP_LEVEL = ("fleet", "broker", "robot")
_FLEET_KEYS = ("script", "config_path", "defines")
_BROKER_KEYS = ("url", "username_env", "password_env", "ca_file", "cert_file", "key_file",
                "insecure", "robot_ca_file")
_ROBOT_KEYS = ("name", "script", "target", "port", "board", "baud", "host", "user",
               "remote_dir", "console", "defines")
_SERIAL_ONLY = ("board", "baud")
_SSH_ONLY = ("user", "remote_dir", "console")
_SCENARIO_KEYS = ("description", "duration", "inputs", "start", "network")
_ROBOT_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
_VARIABLE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_PARAMETER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


@dataclass(frozen=True)
class BrokerSettings:
    url: str
    host: str
    port: int
    username_env: str = ""
    password_env: str = ""
    places: dict[str, Place] = field(default_factory=dict, compare=False)     # by key
    # mqtts:// (docs/mqtt.md, "A broker in the cloud"): the files colc's own tools
    # use here (bridges, the monitor), and where a Python robot finds its authority
    tls: bool = False
    ca_file: str = ""
    cert_file: str = ""
    key_file: str = ""
    insecure: bool = False
    robot_ca_file: str = ""


@dataclass(frozen=True)
class Credentials:
    username: str = ""
    password: str = ""


@dataclass(frozen=True)
class FleetRobot:
    """One real robot: which program goes onto it, and how."""

    name: str
    script: Path
    target: str                 # a --target selector naming one target pair
    port: str = ""              # a serial robot (flashed with its firmware) ...
    host: str = ""              # ... or an SSH robot (its program copied)
    board: str = ""
    baud: int = 115200
    user: str = ""
    remote_dir: str = ""
    console: str = ""           # the command whose output is an SSH robot's console
    defines: dict[str, str] = field(default_factory=dict)
    place: Place = NOWHERE      # its [[robot]] header
    target_place: Place = NOWHERE

    @property
    def connection(self) -> str:
        return self.port or self.host

    @property
    def serial(self) -> bool:
        return bool(self.port)


@dataclass(frozen=True)
class Fleet:
    file: str
    robots: tuple[FleetRobot, ...]
    broker: BrokerSettings | None = None
    config_paths: tuple[str, ...] = ()

    def credentials(self, environ: Mapping[str, str] | None = None) -> Credentials:
        """The broker's user name and password, from the environment variables the
        file names; a CompileError at the file's key when one is not set."""
        environ = os.environ if environ is None else environ
        if self.broker is None:
            return Credentials()
        values, problems = {}, []
        for key in ("username_env", "password_env"):
            variable = getattr(self.broker, key)
            if not variable:
                continue
            if variable not in environ:
                place = self.broker.places.get(key, NOWHERE)
                problems.append(Diagnostic(
                    Severity.ERROR, f"the environment variable {variable} is not set: "
                    f"it holds the broker's {key[:-4]}", self.file, place.line, place.col,
                    place.length, (f"export {variable}=... before running colc fleet",),
                    code="E0903"))
            values[key[:-4]] = environ.get(variable, "")
        if problems:
            raise CompileError(problems)
        return Credentials(**values)


def load_fleet(path: str | Path) -> Fleet:
    """Read and check a fleet file; raises CompileError with every problem located."""
    path = Path(path)
    file = str(path)
    text, data = read_toml(path, "fleet file", "E0901")
    places = KeyPlaces(text)
    problems = []

    def problem(message: str, place: Place, notes: Sequence[str] = ()) -> None:
        problems.append(Diagnostic(Severity.ERROR, message, file, place.line, place.col,
                                   place.length, tuple(notes), code="E0902"))

    scenario_keys = [k for k in data if k in _SCENARIO_KEYS]
    if scenario_keys and "robot" not in data:
        problem("this is a scenario file (colc sim --scenario), not a fleet file: a fleet "
                "file lists its robots in [[robot]] tables", places.key(scenario_keys[0]),
                ("docs/fleet-real.md shows a fleet file; examples/fleet.toml is one",))
        raise CompileError(problems)
    for key in data:
        if key not in _TOP_LEVEL:
            problem(f"unknown fleet file key '{key}' (known: {', '.join(_TOP_LEVEL)})",
                    places.key(key))
    folder = path.parent
    settings = _table(data, "fleet", places, problem)
    _unknown(settings, ("fleet",), _FLEET_KEYS, "[fleet]", places, problem)
    default_script = _text(settings, ("fleet", "script"), places, problem)
    config_paths = _config_paths(settings, folder, places, problem)
    common_defines = _defines(settings.get("defines", {}), ("fleet", "defines"), places,
                              problem)
    broker = _broker(_table(data, "broker", places, problem), places, problem, folder) \
        if "broker" in data else None
    robots = _robots(data.get("robot"), folder, default_script, common_defines, places,
                     problem)
    if problems:
        raise CompileError(sorted(problems, key=lambda d: (d.line, d.col)))
    return Fleet(file, tuple(robots), broker, tuple(config_paths))


def _table(data: Mapping[str, Any], key: str, places: KeyPlaces, problem: Problem
           ) -> dict[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, dict):
        problem(f"'{key}' must be a table: [{key}]", places.key(key))
        return {}
    return value


def _unknown(table: Mapping[str, Any], where: tuple[str | int, ...], known: Collection[str],
             section: str, places: KeyPlaces, problem: Problem) -> None:
    for key in table:
        if key not in known:
            hint: tuple[str, ...] = ()
            if key in ("password", "username") and section == "[broker]":
                hint = (f"name an environment variable instead: {key}_env = "
                        f"\"FLEET_MQTT_{key.upper()}\"",)
                message = (f"a broker {key} is never written in the fleet file: it comes "
                           f"from the environment")
            else:
                message = f"unknown key '{key}' in {section} (known: {', '.join(known)})"
            problem(message, places.key(*where, key), hint)


def _text(table: Mapping[str, Any], where: tuple[str | int, ...], places: KeyPlaces,
          problem: Problem, pattern: re.Pattern[str] | None = None, what: str = "") -> str:
    key = where[-1]
    assert isinstance(key, str)         # the path ends in the key's name
    if key not in table:
        return ""
    value = table[key]
    if not isinstance(value, str) or not value.strip():
        problem(f"'{key}' must be a non-empty text", places.value(*where))
        return ""
    if pattern is not None and not pattern.match(value):
        problem(f"'{value}' is not {what}", places.value(*where))
        return ""
    return value


def _config_paths(settings: Mapping[str, Any], folder: Path, places: KeyPlaces,
                  problem: Problem) -> list[str]:
    value = settings.get("config_path", [])
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        problem("'config_path' must be a folder or a list of folders",
                places.value("fleet", "config_path"))
        return []
    return [str(folder / v) for v in value]


def _defines(value: object, where: tuple[str | int, ...], places: KeyPlaces, problem: Problem
             ) -> dict[str, str]:
    """Build parameters (-D NAME=VALUE) as texts."""
    if not isinstance(value, dict):
        problem("'defines' must be a table of NAME = value (build parameters, as -D)",
                places.value(*where))
        return {}
    out = {}
    for name, item in value.items():
        if not _PARAMETER.match(name):
            problem(f"'{name}' is not a parameter name", places.key(*where, name))
        elif isinstance(item, bool):
            out[name] = "true" if item else "false"
        elif isinstance(item, (int, float, str)):
            out[name] = str(item)
        else:
            problem(f"defines.{name} must be a text, a number or true/false",
                    places.value(*where, name))
        if "PASSWORD" in name.upper() and isinstance(item, str) and item:
            problem(f"defines.{name}: a secret is never written in the fleet file",
                    places.value(*where, name),
                    ("the broker's password comes from the environment variable "
                     "[broker] password_env names",))
    return out


def _broker(table: Mapping[str, Any], places: KeyPlaces, problem: Problem,
            folder: Path | None = None) -> BrokerSettings | None:
    from commonlang.messaging.bridge import BridgeError, parse_broker

    _unknown(table, ("broker",), _BROKER_KEYS, "[broker]", places, problem)
    url = _text(table, ("broker", "url"), places, problem)
    if "url" not in table:
        problem("[broker] needs url = \"mqtt://HOST[:PORT]\"", places.value("broker"))
    variables = {key: _text(table, ("broker", key), places, problem, _VARIABLE,
                            "an environment variable name")
                 for key in ("username_env", "password_env")}
    files = {}
    for key in ("ca_file", "cert_file", "key_file"):
        name = _text(table, ("broker", key), places, problem)
        files[key] = str(Path(folder or ".") / name) if name else ""
    robot_ca_file = _text(table, ("broker", "robot_ca_file"), places, problem)
    insecure = table.get("insecure", False)
    if not isinstance(insecure, bool):
        problem("'insecure' must be true or false", places.value("broker", "insecure"))
        insecure = False
    if not url:
        return None
    try:
        address = parse_broker(url, files["ca_file"], files["cert_file"], files["key_file"],
                               insecure)
    except BridgeError as exc:
        problem(str(exc), places.value("broker", "url"))
        return None
    if address.password:
        problem("a password is never written in the fleet file", places.value("broker",
                                                                              "url"),
                ("name the environment variable that holds it: password_env = \"...\"",))
        return None
    if address.username and variables["username_env"]:
        problem("the user name is given twice: in the url and by username_env",
                places.value("broker", "url"))
    places_of = {key: places.value("broker", key) for key in _BROKER_KEYS}
    return BrokerSettings(address.url, address.host, address.port, variables["username_env"],
                          variables["password_env"], places_of, address.tls,
                          address.ca_file, address.cert_file, address.key_file,
                          address.insecure, robot_ca_file)


def _robots(value: object, folder: Path, default_script: str, common_defines: Mapping[str, str],
            places: KeyPlaces, problem: Problem) -> list[FleetRobot]:
    if value is None:
        problem("a fleet file lists its robots: one [[robot]] table each (name, target, "
                "and port or host)", Place(1, 1))
        return []
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        problem("'robot' must be [[robot]] tables, one per robot", places.key("robot"))
        return []
    robots: list[FleetRobot] = []
    names: dict[str, int] = {}          # robot name -> the line that first names it
    for index, table in enumerate(value):
        where = ("robot", index)
        header = places.value(*where)
        _unknown(table, where, _ROBOT_KEYS, "[[robot]]", places, problem)
        name = _text(table, where + ("name",), places, problem, _ROBOT_NAME,
                     "a robot name (letters, digits, . _ -)")
        if "name" not in table:
            problem("this robot has no name = \"...\"", header)
        elif name in names:
            problem(f"two robots are named '{name}' (the first on line {names[name]})",
                    places.value(*where, "name"))
        elif name:
            names[name] = places.value(*where, "name").line
        target = _text(table, where + ("target",), places, problem)
        if "target" not in table:
            problem(f"robot '{name or index + 1}' has no target = \"Script/Configuration\"",
                    header)
        script_text = _text(table, where + ("script",), places, problem) or default_script
        script = folder / script_text if script_text else None
        if not script_text:
            problem(f"robot '{name or index + 1}' has no script: give script = \"...\" "
                    f"here or in [fleet]", header)
        elif script is None or not script.is_file():
            at = places.value(*where, "script") if "script" in table else \
                places.value("fleet", "script")
            problem(f"no script file '{script}'", at)
        port = _text(table, where + ("port",), places, problem)
        host = _text(table, where + ("host",), places, problem)
        if "port" not in table and "host" not in table:
            problem(f"robot '{name or index + 1}' needs port = \"...\" (a board on a "
                    f"serial port) or host = \"...\" (a robot reached over SSH)", header)
        elif "port" in table and "host" in table:
            problem(f"robot '{name or index + 1}' has both a port and a host: a robot is "
                    f"either on a serial port or reached over SSH",
                    places.key(*where, "host"))
        for key in _SERIAL_ONLY if host else _SSH_ONLY if port else ():
            if key in table:
                kind = "SSH robots (host)" if port else "serial robots (port)"
                problem(f"'{key}' is only for {kind}", places.key(*where, key))
        baud = table.get("baud", 115200)
        if isinstance(baud, bool) or not isinstance(baud, int) or baud <= 0:
            problem("'baud' must be a positive whole number", places.value(*where, "baud"))
            baud = 115200
        defines = dict(common_defines)
        defines.update(_defines(table.get("defines", {}), where + ("defines",), places,
                                problem))
        robots.append(FleetRobot(
            name, script or Path(), target, port, host,
            board=_text(table, where + ("board",), places, problem),
            baud=baud,
            user=_text(table, where + ("user",), places, problem),
            remote_dir=_text(table, where + ("remote_dir",), places, problem),
            console=_text(table, where + ("console",), places, problem),
            defines=defines, place=header, target_place=places.value(*where, "target")))
    if not value:
        problem("the fleet has no robots", places.key("robot"))
    return robots
