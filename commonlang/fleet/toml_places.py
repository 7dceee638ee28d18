"""Where each key of a TOML file is, for errors that point at it.

tomllib returns plain values without positions, so this reads the text once more,
line by line, for the plain layout a hand-written configuration file uses: table
headers (`[broker]`), arrays of tables (`[[robot]]`, counted, so the second robot's
`port` is ("robot", 1, "port")) and `key = value` lines. A key it cannot place
falls back to its table's header, then to the top of the file.

read_toml reads such a file (a fleet file, a sweep file) with its errors located.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

from commonlang.diagnostics import CompileError, Diagnostic, Severity

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib
from dataclasses import dataclass

_PART = r'(?:"[^"]*"|[A-Za-z0-9_-]+)'
_HEADER = re.compile(r"^(\s*)(\[\[?)\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(rf'^(\s*)({_PART}(?:\s*\.\s*{_PART})*)\s*=\s*(.*?)\s*(#.*)?$')


def _parts(dotted: str) -> tuple:
    """The parts of a dotted key or table name; a quoted part keeps its dots
    (`"network.loss"` is one key, `start."A/B".x_mm` three)."""
    return tuple(p.strip('"') for p in re.findall(_PART, dotted))


@dataclass(frozen=True)
class Place:
    """A line (1-based), a column (1-based) and how many characters to underline."""

    line: int
    col: int = 0
    length: int = 1


NOWHERE = Place(0)      # a value that stands in no file (line 0: no source line shown)


class Problem(Protocol):
    """How the readers of a TOML file (fleet_file.py, sweep/sweep_file.py) report a
    problem at its place in the file."""

    def __call__(self, message: str, place: Place, notes: Sequence[str] = ...) -> None: ...


class KeyPlaces:
    def __init__(self, text: str) -> None:
        # key path -> where it is; an array of tables' entries are numbered in it
        self._places: dict[tuple[str | int, ...], Place] = {}
        counts: dict[tuple[str, ...], int] = {}
        table: tuple[str | int, ...] = ()
        for number, line in enumerate(text.splitlines(), start=1):
            header = _HEADER.match(line)
            if header:
                name = _parts(header.group(3))
                if header.group(2) == "[[":
                    index = counts.get(name, 0)
                    counts[name] = index + 1
                    table = name + (index,)
                else:
                    table = name
                col = len(header.group(1)) + 1
                self._places.setdefault(table, Place(number, col, len(line.strip())))
                continue
            key = _KEY.match(line)
            if key:
                path = table + _parts(key.group(2))
                value = key.group(3)
                # errors about a value point at the value, the rest at the key
                value_col = line.index(value, len(key.group(1)) + len(key.group(2))) + 1 \
                    if value else len(line) + 1
                self._places.setdefault(path, Place(number, value_col, max(1, len(value))))
                self._places.setdefault(path + ("=",),
                                        Place(number, len(key.group(1)) + 1,
                                              len(key.group(2))))

    def value(self, *path: str | int) -> Place:
        """The value of a key (or its nearest enclosing table's header)."""
        while path:
            if path in self._places:
                return self._places[path]
            path = path[:-1]
        return NOWHERE

    def key(self, *path: str | int) -> Place:
        """The key itself (for a key that should not be there)."""
        return self._places.get(tuple(path) + ("=",)) or self.value(*path)


def read_toml(path: Path, what: str, syntax_code: str) -> tuple[str, dict]:
    """(text, data) of the TOML file `what` ('fleet file', 'sweep file') at `path`; a
    CompileError when it cannot be read, is not UTF-8 or is not TOML (`syntax_code`)."""
    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise CompileError([Diagnostic(Severity.ERROR, f"cannot read {what}: {exc.strerror}",
                                       file, code="E0003")])
    except UnicodeDecodeError:
        raise CompileError([Diagnostic(Severity.ERROR, f"{what} is not UTF-8 text", file,
                                       code="E0005")])
    try:
        return text, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CompileError([_syntax_error(str(exc), file, text, what, syntax_code)])


def _syntax_error(message: str, file: str, text: str, what: str, code: str) -> Diagnostic:
    # tomllib: "Expected '=' after a key in a key/value pair (at line 3, column 7)"
    match = re.search(r"\(at line (\d+), column (\d+)\)", message)
    if match:
        return Diagnostic(Severity.ERROR, f"malformed {what} (TOML): "
                          f"{message[:match.start()].rstrip()}", file, int(match.group(1)),
                          int(match.group(2)), code=code)
    lines = text.rstrip("\n").split("\n")
    described = message.replace("(at end of document)", "at the end of the file").strip()
    return Diagnostic(Severity.ERROR, f"malformed {what} (TOML): {described}", file,
                      len(lines), len(lines[-1]) + 1, code=code)
