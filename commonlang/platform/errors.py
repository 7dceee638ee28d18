"""The one way firmware modules report failure: a CompileError with one Diagnostic.

Toolchain and board problems have no CommonLang position, so the diagnostic names the
file it is about (a sketch, a .hex image) or none, and carries hints as notes.
"""

from __future__ import annotations

from commonlang.diagnostics import CompileError, Diagnostic, Severity


def firmware_error(message, notes=(), file="", line=0) -> CompileError:
    """A CompileError holding one error diagnostic; the caller raises it."""
    return CompileError([Diagnostic(Severity.ERROR, message, str(file or ""), line,
                                    notes=tuple(notes))])


class UsageError(Exception):
    """Wrong use of the command line or of an option (the CLI's exit status 2): a
    platform's command or deployer raises it with the message to print."""
