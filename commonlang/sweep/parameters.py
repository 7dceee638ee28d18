"""What a sweep parameter sets in a run's scenario, and how its value is drawn.

A parameter names a scenario key by its dotted path ("network.loss",
"start.Relay_EV3_1/EV3_1.x_mm", "inputs.bumper", "arena.obstacles.1.x_mm",
"duration") and gives its values one of these ways:

    grid = [0.0, 0.1, 0.2]      every value, crossed with the other grids
    choice = [80, 90, 100]      one value per run, drawn
    uniform = [-200, 200]       a number per run, drawn (rounded to `digits`, 1)
    integers = [1, 6]           a whole number per run, both ends included
    press = ["0.5s", "3s"]      a boolean input pressed once, at a drawn time,
                                for `hold` (default 300 ms): bump times
    noise = 3                   the base scenario's timeline of a number input,
                                each value moved by up to +-3 (sensor noise)

Draws come from one random.Random per run, seeded by text (the sweep's seed and
the run's number), so a run's values never depend on the order runs are made in,
on PYTHONHASHSEED, or on which machine makes them.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import random
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from commonlang.sim.scenario import parse_time

KINDS = ("grid", "choice", "uniform", "integers", "press", "noise")
# the keys of a scenario a parameter can set (the last part of its path)
NETWORK_KEYS = ("latency", "jitter", "loss")
START_KEYS = ("x_mm", "y_mm", "heading_deg", "radius_mm")
OBSTACLE_KEYS = ("x_mm", "y_mm")


class ParameterError(ValueError):
    """A parameter that cannot be applied to the base scenario; says why."""

    def __init__(self, parameter: Parameter, message: str) -> None:
        super().__init__(message)
        self.parameter = parameter


@dataclass(frozen=True)
class Parameter:
    key: str                 # the dotted scenario key, as the sweep file writes it
    path: tuple[str, ...]    # its parts: ("start", "Relay_EV3_1/EV3_1", "x_mm")
    kind: str                # one of KINDS
    # grid/choice: the values (as the TOML file gives them); else (low, high) or (amplitude,)
    values: tuple[Any, ...]
    hold_ms: float = 300.0   # press: how long the input stays pressed
    digits: int = 1          # uniform: decimals kept
    line: int = 0            # where the sweep file declares it
    at: tuple[int, int, int] = (0, 0, 1)    # (line, col, length) of its value there

    @property
    def drawn(self) -> bool:
        return self.kind != "grid"


def check_path(path: tuple[str, ...]) -> str | None:
    """Why a dotted path names no scenario key a parameter can set, or None."""
    head = path[0] if path else ""
    if path == ("duration",):
        return None
    if head == "network" and len(path) in (2, 3) and path[-1] in NETWORK_KEYS:
        return None
    if head == "start" and len(path) in (2, 3) and path[-1] in START_KEYS:
        return None
    if head == "inputs" and len(path) in (2, 3):
        return None
    if head == "arena" and len(path) == 4 and path[1] == "obstacles" and \
            path[2].isdigit() and int(path[2]) >= 1 and path[3] in OBSTACLE_KEYS:
        return None
    return ("a parameter sets one of: duration, network[.ROBOT].(latency|jitter|loss), "
            "start[.ROBOT].(x_mm|y_mm|heading_deg|radius_mm), inputs[.ROBOT].INPUT, "
            "arena.obstacles.N.(x_mm|y_mm)")


def check_value(path: tuple[str, ...], value: Any) -> str | None:   # a TOML value
    """Why `value` cannot stand at scenario key `path`, or None (the scenario's own
    rules, checked here so that the sweep file's line is the one blamed)."""
    last = path[-1]
    if path[0] == "inputs":
        return None if isinstance(value, (bool, int, float, str)) else \
            "an input's value is true/false, a number or a text"
    if path == ("duration",) or last in ("latency", "jitter"):
        try:
            ms = parse_time(value)
        except ValueError as exc:
            return str(exc)
        return "a duration must be longer than 0 ms" if path == ("duration",) and ms <= 0 \
            else None
    if not _number(value):
        return f"{last} must be a number"
    if last == "loss" and not 0.0 <= value <= 1.0:
        return "loss must be a number from 0 to 1 (the chance a message is lost on one hop)"
    if last == "radius_mm" and value <= 0:
        return "radius_mm must be more than 0"
    return None


def _number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def grid_points(parameters: Iterable[Parameter]) -> list[tuple[tuple[str, Any], ...]]:
    """Every combination of the grid parameters' values, the first parameter's
    values changing slowest: [((key, value), ...)]; [()] without grids."""
    grids = [p for p in parameters if not p.drawn]
    return [tuple(zip((p.key for p in grids), values))
            for values in itertools.product(*(p.values for p in grids))]


def run_seed(sweep_seed: int, number: int) -> int:
    """The seed of run `number` (its network's loss and jitter, its draws)."""
    digest = hashlib.sha256(f"colc-sweep/{sweep_seed}/{number}".encode()).hexdigest()
    return int(digest[:8], 16) % 2**31


def draw(parameters: Iterable[Parameter], point: Iterable[tuple[str, Any]], seed: int,
         base: dict[str, Any]) -> tuple[tuple[str, Any], ...]:
    """The values of one run: its grid point's, then one draw per other parameter
    in the file's order, from random.Random(seed). ((key, value), ...), the
    values as they go into the scenario (a press is its timeline)."""
    rng = random.Random(f"colc-sweep-run/{seed}")
    fixed = dict(point)
    values = []
    for parameter in parameters:
        if not parameter.drawn:
            values.append((parameter.key, fixed[parameter.key]))
        elif parameter.kind == "choice":
            values.append((parameter.key, rng.choice(parameter.values)))
        elif parameter.kind == "uniform":
            low, high = parameter.values
            values.append((parameter.key, round(rng.uniform(low, high), parameter.digits)))
        elif parameter.kind == "integers":
            low, high = parameter.values
            values.append((parameter.key, rng.randint(low, high)))
        elif parameter.kind == "press":
            low, high = (parse_time(v) for v in parameter.values)
            values.append((parameter.key, round(rng.uniform(low, high))))
        elif parameter.kind == "noise":
            values.append((parameter.key, _noisy(parameter, base, rng)))
    return tuple(values)


def _noisy(parameter: Parameter, base: dict[str, Any], rng: random.Random) -> list[list[Any]]:
    """The base scenario's timeline of the input, each number moved by up to
    +-amplitude (whole numbers stay whole)."""
    (amplitude,) = parameter.values
    timeline = _get(base, parameter.path)
    if timeline is None:
        raise ParameterError(parameter, f"noise on '{parameter.key}' needs the base scenario to "
                             f"set that input (a number or a timeline of numbers)")
    points = timeline if isinstance(timeline, list) else [[0, timeline]]
    noisy = []
    for t, value in points:
        if not _number(value):
            raise ParameterError(parameter, f"noise on '{parameter.key}': the base scenario's "
                                 f"value {value!r} is not a number")
        moved = value + rng.uniform(-amplitude, amplitude)
        noisy.append([t, round(moved) if isinstance(value, int) else round(moved, 3)])
    return noisy


def shown_value(parameter: Parameter, value: Any) -> Any:   # TOML values
    """A run's value as its table shows it: a press by its time in ms, a noisy
    timeline by its first value."""
    if parameter.kind == "noise":
        return value[0][1]
    return value


def apply(base: dict[str, Any], parameters: Iterable[Parameter],
          values: Iterable[tuple[str, Any]]) -> dict[str, Any]:
    """A copy of the base scenario (tomllib's dict) with each parameter's value set."""
    scenario = copy.deepcopy(base)
    by_key = dict(values)
    for parameter in parameters:
        value = by_key[parameter.key]
        if parameter.kind == "press":
            value = [[0, False], [value, True], [value + parameter.hold_ms, False]]
        path = parameter.path
        if path[0] == "arena":
            _move_obstacle(scenario, parameter, value)
            continue
        table = scenario
        for part in path[:-1]:
            table = table.setdefault(part, {})
            if not isinstance(table, dict):
                raise ParameterError(parameter, f"'{parameter.key}': the base scenario's "
                                     f"'{part}' is not a table")
        table[path[-1]] = value
    return scenario


def _move_obstacle(scenario: dict[str, Any], parameter: Parameter, value: Any) -> None:
    """arena.obstacles.N.x_mm|y_mm: box N keeps its size, its low corner moves."""
    _, _, number, key = parameter.path
    boxes = scenario.get("arena", {}).get("obstacles", [])
    index = int(number) - 1
    if not isinstance(boxes, list) or index >= len(boxes):
        raise ParameterError(parameter, f"'{parameter.key}': the base scenario's [arena] has "
                             f"{len(boxes) if isinstance(boxes, list) else 0} obstacles")
    x1, y1, x2, y2 = boxes[index]
    if key == "x_mm":
        boxes[index] = [value, y1, value + (x2 - x1), y2]
    else:
        boxes[index] = [x1, value, x2, value + (y2 - y1)]


def _get(table: Any, path: Iterable[str]) -> Any:    # TOML tables and values
    for part in path:
        if not isinstance(table, dict) or part not in table:
            return None
        table = table[part]
    return table
