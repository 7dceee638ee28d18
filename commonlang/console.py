"""The console a colc command writes to: diagnostics with their source lines and
a summary to stderr, information to stdout (or to the streams it is given: the
studio hands a command streams whose lines go to its page).

The `colc` command line and the studio both run commands with one, so it sits
below both; no stage below them writes to it (they raise or return diagnostics).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Protocol

from commonlang.diagnostics import Diagnostic, Severity, render, use_colour


class CommandConsole(Protocol):
    """What a command's steps write through: a Console, or the fleet's console for
    one robot (cli/fleet.py), which puts the robot's name before each line."""

    verbose: bool

    def info(self, text: object) -> None: ...

    def detail(self, text: object) -> None: ...

    def diagnostics(self, diagnostics: Sequence[Diagnostic],
                    failed_note: str | None = ...) -> None: ...


class Stream(Protocol):
    """Where a console's lines go: a text file (stdout, stderr) or the studio's
    stream that hands each line to its page."""

    def write(self, text: str, /) -> object: ...

    def flush(self) -> object: ...


class _Ended(Protocol):
    # exit_status.Ending, which sits beside this module in the layers (not below it)
    @property
    def message(self) -> str: ...
    @property
    def diagnostics(self) -> Sequence[Diagnostic]: ...
    @property
    def quiet(self) -> bool: ...


class Console:
    """Where the CLI writes: diagnostics to stderr with source lines, info to stdout."""

    def __init__(self, verbose: bool = False, out: Stream | None = None,
                 err: Stream | None = None) -> None:
        self.verbose = verbose
        self.out = out or sys.stdout
        self.err = err or sys.stderr
        self.colour = use_colour(self.err)
        self._lines_cache: dict[str, list[str] | None] = {}   # None: it cannot be read

    def _lines(self, path: str) -> list[str] | None:
        if path not in self._lines_cache:
            try:
                with open(path, encoding="utf-8", errors="replace") as handle:
                    self._lines_cache[path] = handle.read().split("\n")
            except OSError:
                self._lines_cache[path] = None
        return self._lines_cache[path]

    def source(self, path: str, text: str) -> None:
        """Show `text` as the lines of `path` under a diagnostic that points into it
        (a text given on the command line: `colc goal send`'s goal)."""
        self._lines_cache[path] = text.split("\n")

    def diagnostics(self, diagnostics: Sequence[Diagnostic],
                    failed_note: str | None = "nothing was written") -> None:
        for diag in diagnostics:
            lines = self._lines(diag.file) if diag.file and diag.line else None
            print(render(diag, lines, self.colour), file=self.err)
        errors = sum(1 for d in diagnostics if d.severity is Severity.ERROR)
        warnings = sum(1 for d in diagnostics if d.severity is Severity.WARNING)
        if errors:
            summary = f"{errors} error{'s' if errors != 1 else ''}"
            if warnings:
                summary += f" and {warnings} warning{'s' if warnings != 1 else ''}"
            print(f"colc: {summary}" + (f"; {failed_note}" if failed_note else ""),
                  file=self.err)

    def ended(self, end: _Ended, failed_note: str | None = None) -> None:
        """Print how a command ended (an exit_status.Ending): its diagnostics with
        their source lines, or its `colc: ...` line."""
        if end.diagnostics:
            self.diagnostics(end.diagnostics, failed_note)
        if end.message and not end.quiet:
            print(f"colc: {end.message}", file=self.err)

    def info(self, text: object) -> None:
        print(text, file=self.out)

    def detail(self, text: object) -> None:
        """Printed only with -v."""
        if self.verbose:
            print(text, file=self.err)
