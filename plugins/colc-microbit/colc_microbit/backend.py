"""The `micropython` back end: colc's Python back end (SDK), held to what the
target's firmware has (target.toml's [micropython]: dialect.py, memory.py).

Against Python 3 it differs only where MicroPython on a micro:bit does: a program
has no environment to read build parameters from, so they are fixed when built;
an idle loop sleeps with utime; and before anything is written the program is
checked against the firmware's language level, its modules and its RAM.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from colc_microbit import dialect, memory
from colc_microbit.target_data import micropython
from commonlang.platform.backend import PythonBackend, PythonWriter
from commonlang.platform.diagnostics import CompileError

if TYPE_CHECKING:
    from commonlang.platform.backend import GenerateOptions, Target, Writer, ir
    from commonlang.platform.diagnostics import Diagnostic


class MicroPythonWriter(PythonWriter):
    """Python spelt for MicroPython 1.9 (the Python writer emits no f-strings)."""

    def idle(self) -> list[str]:
        # a sleep, not `pass`: loop() is called again at once (docs/language.md#loop-and-setup)
        return ["# the script has no loop(): after its setup the robot idles "
                "(docs/language.md#loop-and-setup)",
                "import utime", "utime.sleep_ms(100)"]

    def parameter(self, parameter, value) -> str:
        """A build parameter: its build value (a micro:bit has no environment)."""
        if parameter.type == "int":
            return f"{parameter.name} = {int(value or 0)}"
        if parameter.type == "boolean":
            return f"{parameter.name} = {bool(value)}"
        return f"{parameter.name} = {self.string_literal(value or '')}"


class MicroPythonBackend(PythonBackend):
    name = "micropython"
    parameters_at_run_time = False

    def writer(self, target: Target, program: ir.Program, options: GenerateOptions
               ) -> MicroPythonWriter:
        return MicroPythonWriter(target.types, options.trace)

    def template_names(self, program: ir.Program, writer: Writer, options: GenerateOptions
                       ) -> dict[str, Any]:
        """`hardware`: (bound name, module.name) of what the program imports that
        the target's stand_ins name: a tracing build passes each through the
        simulator's stand-in; `used_constants`: see used_constants."""
        stand_ins = micropython(program.kind.target).stand_ins
        hardware: list[tuple[str, str]] = []       # (name, module.name)
        for imp in program.imports:
            if imp.names:
                hardware.extend((name, f"{imp.module}.{name}") for name in imp.names
                                if f"{imp.module}.{name}" in stand_ins)
            elif imp.module in stand_ins:
                hardware.append((imp.bound_name, imp.module))
        return {"hardware": hardware, "used_constants": self.used_constants(program)}

    def used_constants(self, program: ir.Program) -> list[ir.Constant]:
        """The configuration's constants the program's robot code names: every
        global costs the micro:bit's heap, the unused ones stay out."""
        kind = program.kind
        native = [kind.globals, kind.setup, kind.main, program.fault,
                  *(h.code for h in program.helpers), *(m.body for m in program.metamethods)]
        mentioned = set()
        for code in native:
            if code is not None:
                mentioned |= self.identifiers(code.text)
        return [c for c in program.constants if c.name in mentioned]

    def finish(self, text: str, path: str, program: ir.Program, options: GenerateOptions
               ) -> str:
        firmware = micropython(program.kind.target)
        found = [located(d, text, program)
                 for d in dialect.problems(text, path, firmware, options.trace)]
        if not found and not options.trace:
            found = memory.problems(text, path, firmware)
        if found:
            raise CompileError(found)
        return text


def located(diagnostic: Diagnostic, text: str, program: ir.Program) -> Diagnostic:
    """The diagnostic at the robot file's line when the program's line comes from
    exactly one piece of robot code (native bodies are copied verbatim, re-indented),
    else as it is (at the generated program's line)."""
    lines = text.splitlines()
    if not 0 < diagnostic.line <= len(lines):
        return diagnostic
    wanted = lines[diagnostic.line - 1]
    found = []
    for code in program.natives():
        for offset, line in enumerate(code.text.splitlines()):
            if line.strip() and line.strip() == wanted.strip():
                indent = len(line) - len(line.lstrip()) - (len(wanted) - len(wanted.lstrip()))
                found.append((code, offset, indent))
    if len(found) != 1:
        return diagnostic
    code, offset, indent = found[0]
    col = diagnostic.col + indent if diagnostic.col else 0
    try:        # the column in the robot file's own line (a body may follow <body>)
        xml_line = Path(code.file).read_text(encoding="utf-8").splitlines()[
            code.line + offset - 1]
        if wanted.strip() in xml_line and diagnostic.col:
            col = xml_line.index(wanted.strip()) + diagnostic.col - \
                (len(wanted) - len(wanted.lstrip()))
    except (OSError, IndexError):
        pass
    return replace(diagnostic, file=code.file, line=code.line + offset, col=col,
                   notes=diagnostic.notes + (f"in the program colc writes, "
                                             f"{diagnostic.file}:{diagnostic.line}",))
