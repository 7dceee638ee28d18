"""Scenario files: what the world does to a simulated robot, read from TOML.

    description = "a whisker hit at 450 ms"
    duration = "5s"

    [inputs]                        # for every simulated robot
    bumper = [[0, false], [450, true], [750, false]]

    [inputs.LegoMindstormsEV3]      # only robots of this kind (or configuration)
    distance_cm = [[0, 100], ["2s", 15]]

    [start]
    x_mm = 0
    y_mm = 0
    heading_deg = 90

    [network]                       # a fleet's links to its broker (colc sim --fleet)
    latency = "5ms"                 # one way, each robot's link
    jitter = "0ms"                  # a message may take up to this much longer
    loss = 0.0                      # the chance a message is lost, per hop

    [network.Follower]              # one robot's link: a script, "Script/Config",
    latency = "40ms"                # a configuration or a kind

    [arena]                         # a fleet's shared floor (colc sim --fleet)
    width_mm = 2000                 # walls round (0, 0)-(width, height), if given
    height_mm = 1500
    walls = [[1000, 0, 1000, 600]]  # more walls: [x1, y1, x2, y2] each
    obstacles = [[400, 900, 600, 1100]]   # boxes: [x_min, y_min, x_max, y_max]

    [start.Follower]                # one robot's start (names as for [network.NAME])
    x_mm = 500
    radius_mm = 110                 # its body, a disc (default: 0.7 track widths)

An input is a constant (`touch = true`) or a timeline of `[time, value]` pairs,
times in milliseconds or as "450ms" / "1.5s". This module checks the file's own
shape and reports problems as `file:line` diagnostics; whether a robot has the
inputs named is checked against the robot's <simulation> section (robot_model).
The format is documented in docs/simulator.md.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, TypeGuard, cast

if sys.version_info >= (3, 11):
    import tomllib
else:                               # Python 3.10: the same parser as a package
    import tomli as tomllib

from collections.abc import Iterable

from commonlang.diagnostics import CompileError, Diagnostic, Severity

if TYPE_CHECKING:       # (loaded only for a scenario with an [arena])
    from commonlang.sim.world import Arena

DEFAULT_DURATION_MS = 10_000.0
MAX_DURATION_MS = 3_600_000.0
_TOP_LEVEL = ("description", "duration", "inputs", "start", "network", "arena")
_NETWORK_KEYS = ("latency", "jitter", "loss")
_START_KEYS = ("x_mm", "y_mm", "heading_deg", "radius_mm")
_ARENA_KEYS = ("width_mm", "height_mm", "walls", "obstacles")
_TIME = re.compile(r"^\s*(\d+(?:\.\d*)?|\.\d+)\s*(ms|s|min)?\s*$")
_UNIT_MS = {None: 1.0, "ms": 1.0, "s": 1000.0, "min": 60_000.0}


@dataclass(frozen=True)
class Timeline:
    """One input's values over time: [(t_ms, value)], sorted by time."""

    name: str
    points: tuple[tuple[float, object], ...]    # (t_ms, the value as the file gives it)
    line: int                # where the scenario sets it


@dataclass
class Scenario:
    file: str
    description: str = ""
    duration_ms: float | None = None
    # scope -> {input name: Timeline}; scope "" is [inputs], else a kind or
    # configuration name ([inputs.NAME])
    inputs: dict[str, dict[str, Timeline]] = field(default_factory=dict)
    scope_lines: dict[str, int] = field(default_factory=dict)   # scope -> its header's line
    start: tuple[float, float, float] = (0.0, 0.0, 90.0)      # x_mm, y_mm, heading_deg
    # scope -> {"latency_ms" | "jitter_ms" | "loss": value}; scope "" is [network]
    network: dict[str, dict[str, float]] = field(default_factory=dict)
    network_lines: dict[str, int] = field(default_factory=dict)  # scope -> its header's line
    # scope -> {"x_mm" | "y_mm" | "heading_deg" | "radius_mm": value}; "" is [start]
    starts: dict[str, dict[str, float]] = field(default_factory=dict)
    start_lines: dict[str, int] = field(default_factory=dict)    # scope -> its header's line
    arena: Arena | None = None    # when the file has an [arena]
    arena_line: int = 0

    def start_of(self, scopes: Iterable[str]) -> tuple[float, float, float, float | None]:
        """(x_mm, y_mm, heading_deg, radius_mm or None) of a robot: per key, the
        most specific of `scopes` (from the most general, "" first) that sets it."""
        values = dict(zip(_START_KEYS, self.start + (None,)))
        for scope in scopes:
            values.update(self.starts.get(scope, {}))
        # x, y and heading always have a value (self.start's); the radius may not
        return cast("tuple[float, float, float, float | None]",
                    tuple(values[key] for key in _START_KEYS))


def parse_time(value: object) -> float:
    """Milliseconds from 450, 450.5, "450ms", "1.5s" or "2min"; ValueError otherwise."""
    if isinstance(value, bool):
        raise ValueError("a time is a number of milliseconds or a text like \"1.5s\"")
    if isinstance(value, (int, float)):
        if value < 0:
            raise ValueError(f"a time cannot be negative ({value})")
        return float(value)
    if isinstance(value, str):
        match = _TIME.match(value)
        if match:
            return float(match.group(1)) * _UNIT_MS[match.group(2)]
        raise ValueError(f"'{value}' is not a time (write e.g. 450, \"450ms\" or \"1.5s\")")
    raise ValueError("a time is a number of milliseconds or a text like \"1.5s\"")


def parse_duration(value: object) -> float:
    """A run length in milliseconds (see parse_time); must be > 0 and at most an hour."""
    ms = parse_time(value)
    if ms <= 0:
        raise ValueError("a duration must be longer than 0 ms")
    if ms > MAX_DURATION_MS:
        raise ValueError("a duration is at most 60min")
    return ms


class _KeyLines:
    """Line numbers of `key = value` lines per table: tomllib keeps no positions,
    so errors about a key find its line here (good enough for the plain layout
    scenario files use)."""

    _HEADER = re.compile(r"^\s*\[\[?\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
    _KEY = re.compile(r'^\s*("[^"]*"|[A-Za-z0-9_.-]+)\s*=')

    def __init__(self, text: str) -> None:
        self.keys: dict[tuple[str, ...], int] = {}      # key path -> its line
        self.tables: dict[tuple[str, ...], int] = {}    # table path -> its header's line
        table: tuple[str, ...] = ()
        for number, line in enumerate(text.splitlines(), start=1):
            header = self._HEADER.match(line)
            if header:
                table = tuple(p.strip().strip('"') for p in header.group(1).split("."))
                self.tables.setdefault(table, number)
                continue
            key = self._KEY.match(line)
            if key:
                path = table + tuple(p.strip('"') for p in key.group(1).split("."))
                self.keys.setdefault(path, number)

    def of(self, *path) -> int:
        """The line of a key or table, or of its nearest enclosing one; 0 if unknown."""
        while path:
            if path in self.keys:
                return self.keys[path]
            if path in self.tables:
                return self.tables[path]
            path = path[:-1]
        return 0


def load_scenario(path: str | Path, text: str | None = None) -> Scenario:
    """Read and check a scenario file; raises CompileError with file:line messages.
    `text`, when given, is the file's content, read elsewhere (a sweep's worker
    on another machine gets a run's scenario that way)."""
    path = Path(path)
    try:
        if text is None:
            text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise CompileError([Diagnostic(Severity.ERROR,
                                       f"cannot read scenario: {exc.strerror}", str(path),
                                       code="E0003")])
    except UnicodeDecodeError:
        raise CompileError([Diagnostic(Severity.ERROR, "scenario is not UTF-8 text",
                                       str(path), code="E0005")])
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CompileError([_syntax_error(str(exc), str(path), text)])
    lines = _KeyLines(text)
    scenario = Scenario(str(path))
    problems = []

    def problem(message, *key) -> None:
        problems.append(Diagnostic(Severity.ERROR, message, str(path), lines.of(*key),
                                   code="E0702"))

    for key in data:
        if key not in _TOP_LEVEL:
            problem(f"unknown scenario key '{key}' (known: {', '.join(_TOP_LEVEL)})", key)
    description = data.get("description", "")
    if not isinstance(description, str):
        problem("'description' must be a text", "description")
    else:
        scenario.description = description
    if "duration" in data:
        try:
            scenario.duration_ms = parse_duration(data["duration"])
        except ValueError as exc:
            problem(f"duration: {exc}", "duration")
    _read_start(data.get("start", {}), scenario, lines, problem)
    _read_inputs(data.get("inputs", {}), scenario, lines, problem)
    _read_network(data.get("network", {}), scenario, lines, problem)
    if "arena" in data:
        _read_arena(data["arena"], scenario, lines, problem)
    if problems:
        raise CompileError(problems)
    return scenario


def _syntax_error(message: str, file: str, text: str) -> Diagnostic:
    # tomllib says e.g. "Expected '=' after a key in a key/value pair (at line 3,
    # column 7)", or "(at end of document)"
    match = re.search(r"\(at line (\d+), column (\d+)\)", message)
    if match:
        what = message[:match.start()].rstrip()
        return Diagnostic(Severity.ERROR, f"malformed scenario (TOML): {what}", file,
                          int(match.group(1)), int(match.group(2)), code="E0701")
    if message.endswith("(at end of document)"):
        what = message[:-len("(at end of document)")].rstrip()
        lines = text.rstrip("\n").split("\n")
        return Diagnostic(Severity.ERROR, f"malformed scenario (TOML): {what} at the end of "
                          f"the file", file, len(lines), len(lines[-1]) + 1, code="E0701")
    return Diagnostic(Severity.ERROR, f"malformed scenario (TOML): {message}", file,
                      code="E0701")


def _read_start(start, scenario, lines, problem) -> None:
    if not isinstance(start, dict):
        problem("[start] must be a table with x_mm, y_mm, heading_deg", "start")
        return
    tables = {"": {k: v for k, v in start.items() if not isinstance(v, dict)}}
    tables.update({k: v for k, v in start.items() if isinstance(v, dict)})
    for scope, table in tables.items():
        section = f"[start.{scope}]" if scope else "[start]"
        key = ("start", scope) if scope else ("start",)
        settings = {}
        for name, value in table.items():
            where = key + (name,)
            if isinstance(value, dict):
                problem(f"{section}.{name}: sections nest one level only ([start.ROBOT])",
                        *where)
            elif name not in _START_KEYS:
                problem(f"unknown key '{name}' in {section} (known: "
                        f"{', '.join(_START_KEYS)})", *where)
            elif isinstance(value, bool) or not isinstance(value, (int, float)):
                problem(f"{'start' if not scope else section}.{name} must be a number",
                        *where)
            elif name == "radius_mm" and value <= 0:
                problem(f"{section} radius_mm must be more than 0", *where)
            else:
                settings[name] = float(value)
        scenario.starts[scope] = settings
        scenario.start_lines[scope] = lines.of(*key)
    top = scenario.starts.get("", {})
    scenario.start = tuple(top.get(k, d) for k, d in zip(_START_KEYS, scenario.start))


def _read_inputs(inputs, scenario, lines, problem) -> None:
    if not isinstance(inputs, dict):
        problem("'inputs' must be a table: [inputs] with one `name = ...` per input", "inputs")
        return
    scenario.inputs[""] = {}
    scenario.scope_lines[""] = lines.of("inputs")
    for name, value in inputs.items():
        if isinstance(value, dict):
            # [inputs.Kind] / [inputs.Config]: inputs for the robots of that name only
            scenario.inputs[name] = {}
            scenario.scope_lines[name] = lines.of("inputs", name)
            for inner, inner_value in value.items():
                if isinstance(inner_value, dict):
                    problem(f"[inputs.{name}.{inner}]: sections nest one level only "
                            f"([inputs.KIND] or [inputs.CONFIGURATION])", "inputs", name, inner)
                    continue
                timeline = _timeline(inner, inner_value, problem, ("inputs", name, inner),
                                     lines)
                if timeline:
                    scenario.inputs[name][inner] = timeline
        else:
            timeline = _timeline(name, value, problem, ("inputs", name), lines)
            if timeline:
                scenario.inputs[""][name] = timeline


def _read_network(network, scenario, lines, problem) -> None:
    if not isinstance(network, dict):
        problem("[network] must be a table: latency, jitter, loss", "network")
        return
    tables = {"": {k: v for k, v in network.items() if not isinstance(v, dict)}}
    tables.update({k: v for k, v in network.items() if isinstance(v, dict)})
    for scope, table in tables.items():
        key = ("network", scope) if scope else ("network",)
        section = f"[network.{scope}]" if scope else "[network]"
        settings = {}
        for name, value in table.items():
            where = key + (name,)
            if isinstance(value, dict):
                problem(f"{section}.{name}: sections nest one level only "
                        f"([network.ROBOT])", *where)
            elif name not in _NETWORK_KEYS:
                problem(f"unknown key '{name}' in {section} (known: "
                        f"{', '.join(_NETWORK_KEYS)})", *where)
            elif name == "loss":
                if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                        not 0.0 <= value <= 1.0:
                    problem(f"{section} loss must be a number from 0 to 1 (the chance "
                            f"that a message is lost on one hop)", *where)
                else:
                    settings["loss"] = float(value)
            else:
                try:
                    settings[f"{name}_ms"] = parse_time(value)
                except ValueError as exc:
                    problem(f"{section} {name}: {exc}", *where)
        scenario.network[scope] = settings
        scenario.network_lines[scope] = lines.of(*key)


def _read_arena(arena, scenario, lines, problem) -> None:
    from commonlang.sim.world import Arena

    scenario.arena_line = lines.of("arena")
    if not isinstance(arena, dict):
        problem("[arena] must be a table: width_mm, height_mm, walls, obstacles", "arena")
        return
    ok = True
    for name in arena:
        if name not in _ARENA_KEYS:
            problem(f"unknown key '{name}' in [arena] (known: {', '.join(_ARENA_KEYS)})",
                    "arena", name)
            ok = False
    size = [arena.get(k) for k in ("width_mm", "height_mm")]
    walls: list[tuple[float, float, float, float]] = []
    wall_names: list[str] = []
    if any(v is not None for v in size):
        width, height = size
        if not (_number(width) and width > 0 and _number(height) and height > 0):
            problem("[arena] width_mm and height_mm go together, both numbers above 0 "
                    "(the walls round the floor from (0, 0))", "arena",
                    "width_mm" if "width_mm" in arena else "height_mm")
            ok = False
        else:
            w, h = float(width), float(height)
            walls += [(0.0, 0.0, w, 0.0), (w, 0.0, w, h), (w, h, 0.0, h), (0.0, h, 0.0, 0.0)]
            wall_names += ["edge south", "edge east", "edge north", "edge west"]
    boxes: list[tuple[float, float, float, float]] = []
    for key, out, what in (("walls", walls, "[x1, y1, x2, y2] (a wall from one end to "
                                             "the other)"),
                           ("obstacles", boxes, "[x_min, y_min, x_max, y_max] (a box)")):
        items = arena.get(key, [])
        if not isinstance(items, list):
            problem(f"[arena] {key} must be a list of {what}", "arena", key)
            ok = False
            continue
        for index, item in enumerate(items):
            if not (isinstance(item, list) and len(item) == 4 and all(map(_number, item))):
                problem(f"[arena] {key}: entry {index + 1} must be {what}, in mm",
                        "arena", key)
                ok = False
            elif key == "obstacles" and not (item[0] < item[2] and item[1] < item[3]):
                problem(f"[arena] obstacles: entry {index + 1} must have x_min < x_max "
                        f"and y_min < y_max", "arena", key)
                ok = False
            else:
                out.append((float(item[0]), float(item[1]), float(item[2]), float(item[3])))
    if ok:
        scenario.arena = Arena(tuple(walls), tuple(boxes),
                               tuple(wall_names) + tuple(f"wall {i + 1}" for i in
                                                         range(len(walls) - len(wall_names))),
                               tuple(f"obstacle {i + 1}" for i in range(len(boxes))))


def _number(value: object) -> TypeGuard[int | float]:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


_INPUT_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


def _timeline(name, value, problem, key, lines):
    if not _INPUT_NAME.match(name):
        problem(f"'{name}' is not an input name (lower case letters, digits, _)", *key)
        return None
    if not isinstance(value, list):
        _check_value(name, value, problem, key)
        return Timeline(name, ((0.0, value),), lines.of(*key))
    points, last = [], -1.0
    for index, point in enumerate(value):
        if not (isinstance(point, list) and len(point) == 2):
            problem(f"input '{name}': entry {index + 1} must be a [time, value] pair, "
                    f"e.g. [450, true]", *key)
            return None
        try:
            t_ms = parse_time(point[0])
        except ValueError as exc:
            problem(f"input '{name}': entry {index + 1}: {exc}", *key)
            return None
        if t_ms < last:
            problem(f"input '{name}': times must not go backwards "
                    f"({_ms(t_ms)} after {_ms(last)})", *key)
            return None
        if not _check_value(name, point[1], problem, key):
            return None
        last = t_ms
        points.append((t_ms, point[1]))
    if not points:
        problem(f"input '{name}' has no [time, value] pairs", *key)
        return None
    return Timeline(name, tuple(points), lines.of(*key))


def _check_value(name, value, problem, key) -> bool:
    if isinstance(value, (bool, int, float, str)):
        return True
    problem(f"input '{name}': a value is true/false, a number or a text, not "
            f"{type(value).__name__}", *key)
    return False


def _ms(value) -> str:
    return f"{value:g} ms"
