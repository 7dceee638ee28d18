"""A run's scenario written back as TOML: the file `colc sim --scenario` replays.

tomllib reads and does not write; a scenario holds only texts, numbers, booleans,
arrays and tables nested two deep, so a small writer that emits tables in a fixed
order suffices. Keys keep the base scenario's order, then the parameters' order,
so the same sweep writes the same bytes.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from typing import Any

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def scenario_text(scenario: dict, comment: str = "") -> str:
    """The TOML text of a scenario dict (as tomllib returns it)."""
    lines = [f"# {line}".rstrip() for line in comment.splitlines()]
    _table(lines, (), scenario)
    return "\n".join(lines).lstrip("\n") + "\n"


def _table(lines: list[str], path: tuple[str, ...], table: Mapping[str, Any]) -> None:
    plain = {k: v for k, v in table.items() if not isinstance(v, dict)}
    if path and (plain or not any(isinstance(v, dict) for v in table.values())):
        lines.append("")
        lines.append("[" + ".".join(_key(p) for p in path) + "]")
    for key, value in plain.items():
        lines.append(f"{_key(key)} = {_value(value)}")
    for key, value in table.items():
        if isinstance(value, dict):
            _table(lines, path + (key,), value)


def _key(key: str) -> str:
    return key if _BARE.match(key) else json.dumps(key, ensure_ascii=False)


def _value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"a scenario holds no {value}")
        return repr(value)
    if isinstance(value, str):
        # JSON's escapes are TOML's basic-string escapes
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    raise ValueError(f"a scenario holds no {type(value).__name__}")
