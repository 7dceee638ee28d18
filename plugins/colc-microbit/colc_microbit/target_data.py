"""What the micro:bit target declares about its MicroPython (the [micropython]
table of its target.toml): read once, used by the back end and the simulators."""

from __future__ import annotations

import sys

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path

TARGETS = Path(__file__).resolve().parent / "targets"


@dataclass(frozen=True)
class MicroPython:
    """The firmware a target's programs run on, as its target.toml says."""

    firmware: str
    language_level: tuple[int, int]     # (3, 4): the Python syntax the firmware parses
    modules: frozenset[str]             # modules the firmware has
    stand_ins: frozenset[str]           # what a tracing build hands to the stand-in
    trace_modules: frozenset[str]       # what a tracing build imports besides (the stand-in)
    str_methods: frozenset[str]         # the methods the firmware's str and bytes have
    ram_bytes: int
    heap_bytes: int
    runtime_bytes: int


@cache
def micropython(target_name: str) -> MicroPython:
    """The [micropython] table of the target `target_name` of this package."""
    with open(TARGETS / target_name / "target.toml", "rb") as handle:
        table = tomllib.load(handle)["micropython"]
    major, minor = (int(part) for part in table["language_level"].split("."))
    return MicroPython(table["firmware"], (major, minor), frozenset(table["modules"]),
                       frozenset(table["stand_ins"]), frozenset(table["trace_modules"]),
                       frozenset(table["str_methods"]),
                       int(table["ram_bytes"]),
                       int(table["heap_bytes"]), int(table["runtime_bytes"]))
