"""Diagnostics: the one error family every stage reports through.

A `Diagnostic` carries its position as fields (file, line, col) so that the CLI,
the language server and the tests can all use it; only the CLI turns it into text.
Each has a stable `code` (`E0201`, explained by `colc explain E0201`; the registry
is diagnostic_codes.py) and, where a hint or a quick fix needs them, the facts
behind its message as `fields` (the unknown name, its suggestions...): those key on
the code and the fields, never on the English text, which may be reworded.
Stages collect diagnostics in a `Reporter` so a run can report every error of a
file at once; `CompileError` is raised when a stage cannot go on.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from enum import Enum


class Severity(str, Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True)
class Diagnostic:
    """One message about one place in one file (line/col are 1-based; 0 = unknown).

    `code` is the stable code of the kind of problem ("" for a compiler's own
    message passed through, such as gcc's); `fields` are (name, value) pairs of
    the facts a hint or fix uses (a tuple, so that a diagnostic stays hashable)."""

    severity: Severity
    message: str
    file: str = ""
    line: int = 0
    col: int = 0
    length: int = 1
    notes: tuple[str, ...] = field(default=())
    code: str = ""
    fields: tuple[tuple[str, object], ...] = field(default=())

    def get(self, name: str, default: object = None) -> object:
        """The value of the field `name`, or `default`."""
        for key, value in self.fields:
            if key == name:
                return value
        return default

    @property
    def location(self) -> str:
        parts = [self.file or "colc"]
        if self.line:
            parts.append(str(self.line))
            if self.col:
                parts.append(str(self.col))
        return ":".join(parts)

    def sort_key(self) -> tuple[str, int, int]:
        return (self.file, self.line, self.col)


def as_fields(fields: Mapping[str, object] | None) -> tuple[tuple[str, object], ...]:
    """A dict of fields as Diagnostic.fields: (name, value) pairs, lists made tuples."""
    return tuple((name, tuple(value) if isinstance(value, list) else value)
                 for name, value in (fields or {}).items())


class CompileError(Exception):
    """Raised by a stage that cannot continue; carries every diagnostic so far."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics = list(diagnostics)
        first = self.diagnostics[0] if self.diagnostics else None
        super().__init__(f"{first.location}: {first.message}" if first else "error")


class Reporter:
    """Collects diagnostics of one run, in the order they were found."""

    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []

    def error(self, message: str, file: str = "", line: int = 0, col: int = 0,
              length: int = 1, notes: Iterable[str] = (), code: str = "",
              fields: Mapping[str, object] | None = None) -> None:
        self.diagnostics.append(Diagnostic(Severity.ERROR, message, file, line, col, length,
                                           tuple(notes), code, as_fields(fields)))

    def warning(self, message: str, file: str = "", line: int = 0, col: int = 0,
                length: int = 1, notes: Iterable[str] = (), code: str = "",
                fields: Mapping[str, object] | None = None) -> None:
        self.diagnostics.append(Diagnostic(Severity.WARNING, message, file, line, col,
                                           length, tuple(notes), code, as_fields(fields)))

    def extend(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics.extend(diagnostics)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity is Severity.ERROR]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity is Severity.WARNING]

    def raise_if_errors(self) -> None:
        if self.errors:
            raise CompileError(self.diagnostics)


_COLOURS = {Severity.ERROR: "\033[1;31m", Severity.WARNING: "\033[1;35m",
            Severity.NOTE: "\033[1;36m"}
_BOLD, _GREEN, _RESET = "\033[1m", "\033[1;32m", "\033[0m"


def render(diag: Diagnostic, source_lines: list[str] | None = None,
           colour: bool = False) -> str:
    """Format like gcc, with the code as rustc shows it: `file:line:col:
    error[E0201]: msg`, the source line, a caret.

    `source_lines` is the list of lines of `diag.file`, when it could be read.
    """
    sev = diag.severity.value + (f"[{diag.code}]" if diag.code else "")
    if colour:
        head = f"{_BOLD}{diag.location}:{_RESET} {_COLOURS[diag.severity]}{sev}:{_RESET} " \
               f"{_BOLD}{diag.message}{_RESET}"
    else:
        head = f"{diag.location}: {sev}: {diag.message}"
    out = [head]
    if source_lines is not None and 0 < diag.line <= len(source_lines):
        text = source_lines[diag.line - 1].rstrip("\r\n").expandtabs(1)
        col = min(diag.col, len(text) + 1)
        text, col, end = _window(text, col)
        gutter = f"{diag.line:5d} | "
        out.append(gutter + text)
        if diag.col:
            length = max(1, min(diag.length, end - col + 1))
            marker = "^" + "~" * (length - 1)
            if colour:
                marker = f"{_GREEN}{marker}{_RESET}"
            out.append(" " * (len(gutter) - 2) + "| " + " " * (col - 1) + marker)
    for note in diag.notes:
        out.append(f"      = note: {note}")
    return "\n".join(out)


_SHOWN = 120     # the most characters of a source line a diagnostic shows


def _window(text: str, col: int) -> tuple[str, int, int]:
    """(the part of a long line around column `col`, the column within it, the last
    column of source in it): a line of a hundred thousand digits is shown as a
    screenful, with '...' for the rest."""
    if len(text) <= _SHOWN:
        return text, col, len(text)
    start = max(0, min(col - 1 - _SHOWN // 3, len(text) - _SHOWN))
    before = "..." if start else ""
    after = "..." if start + _SHOWN < len(text) else ""
    shown = before + text[start:start + _SHOWN]
    return shown + after, col - start + len(before), len(shown)


def use_colour(stream: object) -> bool:
    """Colour only on a terminal, and never when NO_COLOR is set (no-color.org)."""
    if os.environ.get("NO_COLOR"):
        return False
    isatty = getattr(stream, "isatty", None)
    return bool(isatty is not None and isatty())
