"""A build never says done for a program its target's toolchain would refuse: the
native code a program takes from robot files is checked by its back end
(Backend.native_problem, before anything is generated) and reported where it stands
in the robot file; the generated text is checked again (Backend.program_problem),
where a problem is colc's own bug and is said to be one.

For C++ both checks are left to avr-gcc (`colc build --compile`), whose errors the
#line directives map back to the robot file; Python is parsed here for the
target's oldest Python, since nothing else would look before the robot runs it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from commonlang.robots.model import NativeCode

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.middle import ir
    from commonlang.targets import Target


def check_natives(program: ir.Program, target: Target, reporter: Reporter,
                  seen: set[tuple[str, int]]) -> bool:
    """Report each piece of native code the target cannot compile, once per place
    (`seen`: (file, line) already reported, shared across the programs of a build);
    whether all of it compiles."""
    backend = target.backend_plugin()
    compiles = True
    for code in program.natives():
        found = backend.native_problem(code, target)
        if found is None:
            continue
        compiles = False
        line, column, message = found
        at = (code.file, code.line + line - 1)
        if at in seen:
            continue
        seen.add(at)
        version = f" {target.language_version}" if target.language_version else ""
        reporter.error(f"this native code does not compile for target '{target.name}': "
                       f"{message}", code.file, at[1],
                       _file_column(code, line, column),
                       notes=[f"the robot runs it with its own {_language(target)}{version}; "
                              "edit it in the robot file",
                              "an original robot file may still hold Python 2 "
                              "(`print 'x'`): Python 3 writes print('x')"]
                       if _language(target) == "Python" else
                       [f"edit it in the robot file ({_language(target)}{version})"],
                       code="E0418", fields={"target": target.name})
    return compiles


def check_program(text: str, rel: str, program: ir.Program, target: Target,
                  reporter: Reporter) -> None:
    """Report a generated program the target would refuse: a colc bug, said so."""
    found = target.backend_plugin().program_problem(text, target)
    if found is None:
        return
    line, message = found
    reporter.error(f"colc generated {rel}, which does not compile for target "
                   f"'{target.name}' (line {line}: {message}); this is a bug in colc",
                   program.source_file, notes=["nothing was written; please report it with "
                                               "the script and robot files"],
                   code="E0510", fields={"target": target.name, "line": line})


def _language(target) -> str:
    return {"python": "Python", "cpp": "C++"}.get(target.backend, target.backend)


def _file_column(code: NativeCode, line: int, column: int) -> int:
    """The column in the robot file: the text was dedented when it was read."""
    try:
        with open(code.file, encoding="utf-8") as handle:
            file_line = handle.read().split("\n")[code.line + line - 2]
    except (OSError, IndexError):
        return column
    text_line = code.text.split("\n")[line - 1] if line <= code.text.count("\n") + 1 else ""
    indent = len(text_line) - len(text_line.lstrip())
    start = file_line.find(text_line.lstrip()) if text_line.strip() else -1
    if start < 0:
        # (XML escapes such as &gt; make the file's text differ): by indentation
        start = len(file_line) - len(file_line.lstrip())
    return start + 1 + max(column - 1 - indent, 0)
