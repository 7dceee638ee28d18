"""Sweep files: a family of scenarios and what to check on each run, from TOML.

    description = "the relay against message loss"
    scenario = "../scenarios/relay.toml"  # the base scenario (optional), from here
    fleet = true                          # each run is `colc sim --fleet` (default false)
    target = "EV3_1"                      # optional: `colc sim --target`
    duration = "5s"                       # optional: over the base scenario's
    runs = 200                            # how many runs (each script)
    seed = 1                              # the draws and each run's network seed

    [parameters]                          # parameters.py: the kinds of values
    "network.loss" = { grid = [0.0, 0.1, 0.2, 0.3, 0.4] }
    "start.Relay_EV3_1/EV3_1.heading_deg" = { uniform = [80, 100] }

    [[property]]                          # properties.py: the kinds of checks
    name = "cup in the office"
    called = "PutDown 3 2"
    robot = "EV3_1"

Runs go round the grid's points in order (run N takes point N mod the grid's
size), so 200 runs over five loss values are 40 at each. Every problem is
reported at once at its key or value (file:line:col), as scenario and fleet
files report theirs. docs/sweeps.md documents the format.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:                               # Python 3.10: the same parser as a package
    import tomli as tomllib

from collections.abc import Mapping, Sequence
from typing import TypeVar

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.fleet.toml_places import KeyPlaces, Place, Problem, read_toml
from commonlang.sim.scenario import load_scenario, parse_duration, parse_time
from commonlang.sweep import parameters as params
from commonlang.sweep import properties as props

_TOP_LEVEL = ("description", "scenario", "fleet", "target", "duration", "runs", "seed",
              "config_path", "parameters", "property")
_PROPERTY_KEYS = ("name",) + props.KINDS + ("robot", "within")
_VALUE_KEYS = params.KINDS + ("hold", "digits")
MAX_RUNS = 100_000


@dataclass(frozen=True)
class Sweep:
    file: str
    description: str
    base: dict[str, Any]        # the base scenario, as tomllib reads it
    base_file: str              # "" without one
    fleet: bool
    target: str | None
    runs: int
    seed: int
    parameters: tuple[params.Parameter, ...]    # in the file's order
    properties: tuple[props.Property, ...]      # in the file's order
    config_paths: tuple[str, ...] = ()


def load_sweep(path: str | Path) -> Sweep:
    """Read and check a sweep file and its base scenario; CompileError with every
    problem located."""
    path = Path(path)
    file = str(path)
    text, data = read_toml(path, "sweep file", "E1101")
    places = KeyPlaces(text)
    problems = []

    def problem(message: str, place: Place, notes: Sequence[str] = (), code: str = "E1102"
                ) -> None:
        problems.append(Diagnostic(Severity.ERROR, message, file, place.line, place.col,
                                   place.length, tuple(notes), code=code))

    for key in data:
        if key not in _TOP_LEVEL:
            problem(f"unknown sweep file key '{key}' (known: {', '.join(_TOP_LEVEL)})",
                    places.key(key))
    description = _typed(data, "description", str, "a text", "", places, problem)
    fleet = _typed(data, "fleet", bool, "true or false", False, places, problem)
    target = _typed(data, "target", str, "a target name", None, places, problem)
    runs = _typed(data, "runs", int, "a whole number of runs", 1, places, problem)
    if isinstance(runs, int) and not 1 <= runs <= MAX_RUNS:
        problem(f"runs must be from 1 to {MAX_RUNS}", places.value("runs"))
    seed = _typed(data, "seed", int, "a whole number", 0, places, problem)
    folder = path.parent
    config_paths = _config_paths(data, folder, places, problem)
    base, base_file = _base(data, folder, places, problem)
    if "duration" in data:
        try:
            parse_duration(data["duration"])
            base["duration"] = data["duration"]
        except ValueError as exc:
            problem(f"duration: {exc}", places.value("duration"))
    parameters = _parameters(data.get("parameters", {}), places,
                             lambda message, place, notes=():
                             problem(message, place, notes, "E1103"))
    properties = _properties(data.get("property", []), places,
                             lambda message, place, notes=():
                             problem(message, place, notes, "E1104"))
    if not properties and "property" not in data:
        problem("a sweep checks at least one [[property]] on each run",
                Place(1), ("docs/sweeps.md lists the kinds: called, never_called, goal, "
                           "sent, received, acknowledged, no_contact",), "E1104")
    if problems:
        raise CompileError(sorted(problems, key=lambda d: (d.line, d.col)))
    return Sweep(file, description, base, base_file, fleet, target, runs, seed,
                 tuple(parameters), tuple(properties), tuple(config_paths))


# what a key's value must be, and what stands for it when the key is left out
_Value = TypeVar("_Value")
_Default = TypeVar("_Default")


def _typed(data: Mapping[str, Any], key: str, kind: type[_Value], what: str, default: _Default,
           places: KeyPlaces, problem: Problem) -> _Value | _Default:
    if key not in data:
        return default
    value = data[key]
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        problem(f"'{key}' must be {what}", places.value(key))
        return default
    return value


def _config_paths(data: Mapping[str, Any], folder: Path, places: KeyPlaces, problem: Problem
                  ) -> list[str]:
    value = data.get("config_path", [])
    if isinstance(value, str):
        value = [value]
    if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
        problem("'config_path' must be a folder or a list of folders",
                places.value("config_path"))
        return []
    return [str(folder / v) for v in value]


def _base(data: Mapping[str, Any], folder: Path, places: KeyPlaces, problem: Problem
          ) -> tuple[dict[str, Any], str]:
    """The base scenario's dict (checked by colc sim's own reader) and its path."""
    if "scenario" not in data:
        return {}, ""
    name = data["scenario"]
    if not isinstance(name, str) or not name:
        problem("'scenario' must be the path of a scenario file", places.value("scenario"))
        return {}, ""
    scenario = folder / name
    try:
        load_scenario(scenario)
    except CompileError as exc:
        first = exc.diagnostics[0]
        problem(f"the base scenario {scenario} has errors: {first.message}" +
                (f" (line {first.line})" if first.line else ""), places.value("scenario"),
                (f"colc sim --scenario {scenario} shows them all",))
        return {}, ""
    with open(scenario, "rb") as handle:
        return tomllib.load(handle), str(scenario)


def _parameters(table: object, places: KeyPlaces, problem: Problem) -> list[params.Parameter]:
    if not isinstance(table, dict):
        problem("'parameters' must be a table: [parameters]", places.key("parameters"))
        return []
    out = []
    for key, spec in table.items():
        where = ("parameters", key)
        path = tuple(key.split("."))
        why = params.check_path(path)
        if why:
            problem(f"'{key}' is not a scenario key a parameter can set: {why}",
                    places.key(*where), ("injected action failures and noise on the "
                                         "arena's own sensor readings have no scenario "
                                         "key yet",))
            continue
        if not isinstance(spec, dict):
            problem(f"parameter '{key}' must be a table such as {{ grid = [...] }} or "
                    f"{{ uniform = [LOW, HIGH] }}", places.value(*where))
            continue
        parameter = _parameter(key, path, spec, places.value(*where), problem)
        if parameter is not None:
            out.append(parameter)
    return out


def _parameter(key: str, path: tuple[str, ...], spec: Mapping[str, Any], place: Place,
               problem: Problem) -> params.Parameter | None:
    kinds = [k for k in spec if k in params.KINDS]
    unknown = [k for k in spec if k not in _VALUE_KEYS]
    if unknown:
        problem(f"parameter '{key}': unknown key '{unknown[0]}' (known: "
                f"{', '.join(_VALUE_KEYS)})", place)
        return None
    if len(kinds) != 1:
        problem(f"parameter '{key}' takes its values one way: {' | '.join(params.KINDS)}",
                place)
        return None
    kind = kinds[0]
    value = spec[kind]
    if kind in ("grid", "choice"):
        if not isinstance(value, list) or not value:
            problem(f"parameter '{key}': {kind} must be a non-empty list of values", place)
            return None
        for item in value:
            why = params.check_value(path, item)
            if why:
                problem(f"parameter '{key}': {item!r}: {why}", place)
                return None
        return params.Parameter(key, path, kind, tuple(value), line=place.line,
                                at=(place.line, place.col, place.length))
    if kind == "noise":
        if path[0] != "inputs" or not params._number(value) or value < 0:
            problem(f"parameter '{key}': noise is an amplitude (a number >= 0) on an "
                    f"input's timeline", place)
            return None
        return params.Parameter(key, path, kind, (value,), line=place.line,
                                at=(place.line, place.col, place.length))
    if not (isinstance(value, list) and len(value) == 2):
        problem(f"parameter '{key}': {kind} must be [LOW, HIGH]", place)
        return None
    if kind == "press":
        if path[0] != "inputs":
            problem(f"parameter '{key}': press sets a boolean input (inputs.NAME)", place)
            return None
        try:
            low, high = (parse_time(v) for v in value)
            hold = parse_time(spec.get("hold", 300))
        except ValueError as exc:
            problem(f"parameter '{key}': {exc}", place)
            return None
        if low > high or hold <= 0:
            problem(f"parameter '{key}': press needs LOW <= HIGH and a hold above 0", place)
            return None
        return params.Parameter(key, path, kind, tuple(value), hold_ms=hold,
                                line=place.line,
                                at=(place.line, place.col, place.length))
    whole = kind == "integers"
    if not all(params._number(v) and (not whole or isinstance(v, int)) for v in value) \
            or value[0] > value[1]:
        problem(f"parameter '{key}': {kind} must be [LOW, HIGH], "
                f"{'whole numbers' if whole else 'numbers'}, LOW <= HIGH", place)
        return None
    for item in value:
        why = params.check_value(path, item)
        if why:
            problem(f"parameter '{key}': {item!r}: {why}", place)
            return None
    digits = spec.get("digits", 1)
    if not isinstance(digits, int) or isinstance(digits, bool) or not 0 <= digits <= 9:
        problem(f"parameter '{key}': digits must be a whole number from 0 to 9", place)
        return None
    return params.Parameter(key, path, kind, tuple(value), digits=digits, line=place.line,
                                at=(place.line, place.col, place.length))


def _properties(items: object, places: KeyPlaces, problem: Problem) -> list[props.Property]:
    if not (isinstance(items, list) and all(isinstance(i, dict) for i in items)):
        problem("'property' must be [[property]] tables, one per property",
                places.key("property"))
        return []
    out, names = [], set()
    for index, item in enumerate(items):
        where = ("property", index)
        header = places.value(*where)
        for key in item:
            if key not in _PROPERTY_KEYS:
                problem(f"unknown key '{key}' in [[property]] (known: "
                        f"{', '.join(_PROPERTY_KEYS)})", places.key(*where, key))
        kinds = [k for k in item if k in props.KINDS]
        if len(kinds) != 1:
            problem(f"a [[property]] says what it checks one way: "
                    f"{' | '.join(props.KINDS)}", header)
            continue
        kind = kinds[0]
        what = item[kind]
        if not isinstance(what, str) or (kind != "sent" and not what.strip()):
            problem(f"'{kind}' must be a text", places.value(*where, kind))
            continue
        if kind == "no_contact" and what not in props.CONTACTS:
            problem(f"no_contact is one of: {', '.join(props.CONTACTS)}",
                    places.value(*where, kind))
            continue
        robot = item.get("robot")
        if robot is not None and (not isinstance(robot, str) or not robot):
            problem("'robot' must be a robot's name", places.value(*where, "robot"))
            continue
        within = None
        if "within" in item:
            try:
                within = parse_time(item["within"])
            except ValueError as exc:
                problem(f"within: {exc}", places.value(*where, "within"))
                continue
        prop = props.Property("", kind, what, robot, within, header.line)
        name = item.get("name", prop.describe())
        if not isinstance(name, str) or not name:
            problem("'name' must be a text", places.value(*where, "name"))
            continue
        if name in names:
            problem(f"two properties are named '{name}'", places.value(*where, "name"))
            continue
        names.add(name)
        at = places.value(*where, "robot")
        out.append(props.Property(name, kind, what, robot, within, header.line,
                                  (at.line, at.col, at.length)))
    return out
