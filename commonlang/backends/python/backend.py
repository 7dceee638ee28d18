"""The Python back end: programs for ev3dev bricks and any other Python robot.

A Python program reads its build parameters from the environment when it starts
(COLC_<NAME>), so a required parameter may be left for the robot to supply; and a
`from m import a, b` keeps only the names the program's native code uses.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.backends.backend import Backend
from commonlang.backends.python import compiles
from commonlang.backends.python.writer import PythonWriter
from commonlang.robots.model import Helper, Import, NativeCode

if TYPE_CHECKING:
    from commonlang.backends.generate import GenerateOptions
    from commonlang.middle import ir
    from commonlang.targets import Target

# the service layer every Python robot shares (docs/runtime.md): one helper a file
_RUNTIME = Path(__file__).with_name("runtime")

# a module-level def or class, or an assignment at the start of a line
_TOP = re.compile(r"^(?:def|class)\s+([A-Za-z_]\w*)|^([A-Za-z_]\w*)\s*(?::[^=\n]*)?=(?!=)",
                  re.MULTILINE)


@functools.cache
def _runtime_helpers() -> list[Helper]:
    """The service layer's pieces (runtime/*.py), read once per process: they are
    package data, the same for every back end instance."""
    helpers = []
    for path in sorted(_RUNTIME.glob("*.py")):
        code = NativeCode(path.read_text(encoding="utf-8"), str(path), 1)
        helpers.append(Helper(path.stem, code, 1))
    return helpers


class PythonBackend(Backend):
    name = "python"
    keyword_meaning = "a Python keyword"
    keywords = frozenset([
        "False", "None", "True", "and", "as", "assert", "async", "await", "break",
        "class", "continue", "def", "del", "elif", "else", "except", "finally", "for",
        "from", "global", "if", "import", "in", "is", "lambda", "nonlocal", "not", "or",
        "pass", "raise", "return", "try", "while", "with", "yield", "match", "case"
    ])
    types = {"int": "int", "boolean": "bool", "string": "str", "void": "None"}
    not_code = (r'#[^\n]*|"""(?:.|\n)*?"""|\'\'\'(?:.|\n)*?\'\'\''
                r'|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'')
    parameters_at_run_time = True

    def defined_names(self, native_text: str) -> set[str]:
        # indentation is structure: what starts a line defines a top-level name
        return {m.group(1) or m.group(2) for m in _TOP.finditer(native_text or "")}

    def used_import(self, imp: Import, mentioned: set[str]) -> Import | None:
        if imp.names:
            names = tuple(n for n in imp.names if n in mentioned)
            return Import(imp.module, names) if names else None
        return imp if imp.bound_name in mentioned else None

    def runtime_helpers(self) -> list[Helper]:
        return _runtime_helpers()

    def writer(self, target: Target, program: ir.Program, options: GenerateOptions
               ) -> PythonWriter:
        return PythonWriter(target.types, options.trace)

    def native_problem(self, code: NativeCode, target: Target) -> tuple[int, int, str] | None:
        return compiles.native_problem(code.text, compiles.version(target.language_version))

    def program_problem(self, text: str, target: Target) -> tuple[int, str] | None:
        # the robot code in it was parsed for the target's Python already
        # (native_problem); colc's own code is written for the oldest (tests: vermin)
        found = compiles.program_problem(text)
        return (found[0], found[2]) if found else None
