"""Does a program stay within its MicroPython's language? The target declares the
language level and the modules (target_data.py); CPython's own parser, held to
that level (`feature_version`), finds syntax the firmware would reject (an
f-string needs 3.6), and the imports are checked against the firmware's modules.
A robot file's native code is checked in the program it ends up in."""

from __future__ import annotations

import ast

from commonlang.platform.diagnostics import Diagnostic, Severity


def problems(text: str, path: str, micropython, trace: bool = False) -> list:
    """Error diagnostics for what `text` (a whole program) uses beyond the firmware
    (a tracing build may import the simulator's stand-in too)."""
    modules = micropython.modules | (micropython.trace_modules if trace else frozenset())
    try:
        tree = ast.parse(text, path, feature_version=micropython.language_level)
    except SyntaxError as exc:
        level = ".".join(str(n) for n in micropython.language_level)
        return [Diagnostic(Severity.ERROR, f"{micropython.firmware} cannot run this: "
                           f"{exc.msg}", path, exc.lineno or 0, exc.offset or 0,
                           notes=(f"the firmware parses the Python {level} language "
                                  f"(the target's language_level)",))]
    found = []
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            names = [node.module]
        for name in names:
            if name.split(".")[0] not in modules:
                found.append(Diagnostic(
                    Severity.ERROR, f"the module '{name}' is not part of "
                    f"{micropython.firmware}", path, node.lineno, node.col_offset + 1,
                    notes=("the firmware has: " + ", ".join(sorted(micropython.modules)),)))
    return found
