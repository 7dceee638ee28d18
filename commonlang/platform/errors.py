"""The one way firmware modules report failure: a CompileError with one Diagnostic.

Toolchain and board problems have no CommonLang position, so the diagnostic names the
file it is about (a sketch, a .hex image) or none, and carries hints as notes.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

from commonlang.diagnostics import CompileError, Diagnostic, Severity

# Wrong use of the command line or of an option (the CLI's exit status 2): a
# platform's command or deployer raises it with the message to print. It is the
# exit-status policy's own, which sits below the SDK.
from commonlang.exit_status import UsageError

__all__ = ["UsageError", "firmware_error"]


def firmware_error(message: str, notes: Iterable[str] = (), file: str | os.PathLike[str] = "",
                   line: int = 0, code: str = "E0801") -> CompileError:
    """A CompileError holding one error diagnostic; the caller raises it. `code` is
    the diagnostic code; E0801 (a tool or the board failed) unless a more precise
    one is known, so that a platform plug-in needs to know none."""
    return CompileError([Diagnostic(Severity.ERROR, message, str(file or ""), line,
                                    notes=tuple(notes), code=code)])
