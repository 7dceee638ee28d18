"""Diagnostics for platforms (SDK): a failure is a CompileError holding Diagnostics,
each with its severity, message, position and notes; the CLI prints them.
(commonlang/diagnostics.py holds them; errors.firmware_error makes the usual one.)"""

from commonlang.diagnostics import CompileError, Diagnostic, Severity

__all__ = ["CompileError", "Diagnostic", "Severity"]
