"""How a colc command ends: the one policy from what it raised to its exit status,
for the `colc` command line and for the studio, which runs the same commands.

0 = done, 1 = errors in the input (a CompileError's diagnostics, or a file the
system would not read or write), 2 = wrong usage, 130 = interrupted. It sits
below both (cli/ and studio/ are the top layers, and neither imports the other),
and it only decides: printing is the caller's, through its console.
"""

from __future__ import annotations

from dataclasses import dataclass

from commonlang.diagnostics import CompileError, Diagnostic

EXIT_OK, EXIT_INPUT, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class UsageError(Exception):
    """Wrong use of a command: an option missing, wrong or contradicting another
    (exit status 2)."""


class MissingExtra(Exception):
    """An optional dependency is not installed (exit status 1): the message is the
    one line naming the extra that brings it (platform/extras.py raises it), with
    the diagnostic code of what cannot be done without it, when it has one."""

    def __init__(self, message: str, module: str, code: str = "") -> None:
        super().__init__(message)
        self.module, self.code = module, code


@dataclass(frozen=True)
class Ending:
    """What a command that raised ends with: its exit status, a line to print as
    `colc: MESSAGE` (or ""), the diagnostics to print with their source lines, and
    whether to stop quietly (the reader of the output went away)."""

    status: int
    message: str = ""
    diagnostics: tuple[Diagnostic, ...] = ()
    quiet: bool = False


def ending(exc: BaseException) -> Ending | None:
    """How a command that raised `exc` ends; None when `exc` is no failure the
    policy knows (a bug of colc: the caller lets it go on up)."""
    if isinstance(exc, UsageError):
        return Ending(EXIT_USAGE, f"error: {exc}")
    if isinstance(exc, MissingExtra):
        return Ending(EXIT_INPUT, f"error[{exc.code}]: {exc}" if exc.code else f"error: {exc}")
    if isinstance(exc, CompileError):
        return Ending(EXIT_INPUT, diagnostics=tuple(exc.diagnostics))
    if isinstance(exc, BrokenPipeError):
        # `colc robots | head`: stop quietly, as other tools do
        return Ending(EXIT_INPUT, quiet=True)
    if isinstance(exc, OSError):
        # a file a command reads or writes beyond its checked inputs (a cache, a
        # temporary folder): the system's reason, never a traceback
        return Ending(EXIT_INPUT, f"error: {exc}")
    if isinstance(exc, KeyboardInterrupt):
        return Ending(EXIT_INTERRUPTED, "interrupted")
    return None
