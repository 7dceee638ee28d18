"""Whether Python text compiles on the oldest Python a target runs (target.toml's
`language_version`, "3.5" on the EV3 brick).

`ast.parse` with `feature_version` refuses what that Python would not read
(f-strings before 3.6, `:=` before 3.8, ...), and every Python 3 refuses the
Python 2 forms an original robot file may still hold (`print 'x'`), with the
interpreter's own suggestion ("Did you mean print(...)?"). Parsing alone is enough:
what `compile()` adds beyond it is name binding, which these checks cannot judge
without the rest of the program.
"""

from __future__ import annotations

import ast
import textwrap

_BODY = "def _colc_body():\n"


def version(text: str) -> tuple[int, int] | None:
    """(3, 5) of "3.5"; None for "" (the running Python's own grammar)."""
    if not text:
        return None
    major, minor = text.split(".")[:2]
    return int(major), int(minor)


def problem(text: str, feature: tuple[int, int] | None) -> tuple[int, int, str] | None:
    """(line, column, message) of the first syntax error of a module, or None."""
    try:
        try:
            ast.parse(text, feature_version=feature)
        except ValueError:
            # a Python too new to imitate that old a version: its own grammar is
            # the nearest check there is
            ast.parse(text)
    except SyntaxError as exc:
        return exc.lineno or 1, exc.offset or 1, exc.msg
    return None


def program_problem(text: str) -> tuple[int, int, str] | None:
    """The first syntax error of a whole generated program, or None. compile() to
    code, not a tree of Python objects (ast.parse of a 10,000-line program doubled a
    build's peak memory), and a top-level statement at a time: each group of them
    between two of the generator's double blank lines is compiled on its own, so
    that the compiler's memory is a group's. Should a cut fall inside a string, the
    group fails; then the whole program decides."""
    line = 1
    for group in text.split("\n\n\n"):
        try:
            compile("\n" * (line - 1) + group, "<program>", "exec", dont_inherit=True)
        except SyntaxError:
            return problem(text, None)
        line += group.count("\n") + 3
    return None


def native_problem(text: str, feature: tuple[int, int] | None) -> tuple[int, int, str] | None:
    """The first syntax error of native code from a robot file, or None. A piece
    is either module code (globals, a helper's whole function) or a function's body
    (a metamethod's): it compiles if it compiles as either. Where neither, the
    body's reading is reported, whose line and column are the text's own."""
    if problem(text, feature) is None:
        return None
    found = problem(_BODY + textwrap.indent(text or "pass", "    "), feature)
    if found is None:
        return None
    line, column, message = found
    return max(line - 1, 1), max(column - 4, 1), message
