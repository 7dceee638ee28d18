"""Does a program stay within its MicroPython's language? The target declares the
language level, the modules and the str methods (target_data.py); CPython's own
parser, held to that level (`feature_version`), finds syntax the firmware would
reject (an f-string needs 3.6), the imports are checked against the firmware's
modules, and a call of a method Python's str has and the firmware's lacks
(`s.partition(" ")`, `s.encode()`: both found the hard way) is an error.
A robot file's native code is checked in the program it ends up in."""

from __future__ import annotations

import ast
from typing import TYPE_CHECKING

from commonlang.platform.diagnostics import Diagnostic, Severity

if TYPE_CHECKING:
    from colc_microbit.target_data import MicroPython


def problems(text: str, path: str, micropython: MicroPython, trace: bool = False
             ) -> list[Diagnostic]:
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
                                  f"(the target's language_level)",), code="E0418")]
    found = []
    lacking = set(dir(str)) - micropython.str_methods - {n for n in dir(str) if n[:1] == "_"}
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and \
                node.func.attr in lacking:
            found.append(Diagnostic(
                Severity.ERROR, f"the str of {micropython.firmware} has no method "
                f"'{node.func.attr}'", path, node.func.end_lineno or 0,
                (node.func.end_col_offset or 0) - len(node.func.attr) + 1,
                len(node.func.attr),
                notes=("its str and bytes have: " + ", ".join(sorted(micropython.str_methods)),
                       "(a method of that name on another object is not told apart: "
                       "rename it)"), code="E0419"))
        if not isinstance(node, (ast.Import, ast.ImportFrom)):
            continue
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        else:
            names = [node.module] if node.module else []
        for name in names:
            if name.split(".")[0] not in modules:
                found.append(Diagnostic(
                    Severity.ERROR, f"the module '{name}' is not part of "
                    f"{micropython.firmware}", path, node.lineno, node.col_offset + 1,
                    notes=("the firmware has: " + ", ".join(sorted(micropython.modules)),),
                    code="E0419"))
    return found
