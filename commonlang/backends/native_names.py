"""Names in native code: which identifiers a piece of C++ or Python uses, and which
top-level names a helper defines.

colc never parses native code; these are deliberately simple scans that err on
the safe side: `identifiers` over-estimates what code uses (so renaming avoids
every possible collision and no needed helper is left out), `defined_names`
finds a helper's top-level functions and variables (so a metamethod that uses
`bridgeUp` pulls in the helper that declares it).
"""

from __future__ import annotations

import re

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
# comments and string literals of C++ and Python: their words define no names
_NOT_CODE = re.compile(r'//[^\n]*|/\*.*?\*/|#[^\n]*|"""(?:.|\n)*?"""|\'\'\'(?:.|\n)*?\'\'\''
                       r'|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
_PYTHON_TOP = re.compile(r"^(?:def|class)\s+([A-Za-z_]\w*)|^([A-Za-z_]\w*)\s*(?::[^=\n]*)?=(?!=)",
                         re.M)
_CPP_TOKEN = re.compile(r"[A-Za-z_]\w*|\S")


def identifiers(text: str) -> set:
    """Every identifier of a piece of native code outside comments and strings.

    A safe over-estimate of the names it defines or uses (`#include` and
    `#define` lines count as comments here; their names come from the robot
    file's <import> and <assign> elements instead).
    """
    return set(_IDENTIFIER.findall(_NOT_CODE.sub(" ", text or "")))


def defined_names(text: str, language: str) -> set:
    """Top-level names a helper defines: functions, classes and variables."""
    code = _NOT_CODE.sub(" ", text or "") if language == "cpp" else text or ""
    if language == "python":
        return {m.group(1) or m.group(2) for m in _PYTHON_TOP.finditer(code)}
    names, depth, previous, initialiser = set(), 0, None, False
    for token in _CPP_TOKEN.findall(code):
        is_name = previous is not None and (previous[0].isalpha() or previous[0] == "_")
        if token in "{(":
            if depth == 0 and token == "(" and is_name and not initialiser:
                names.add(previous)          # a function
            depth += 1
        elif token in "})":
            depth = max(0, depth - 1)
        elif depth == 0:
            if token in "[=;," and is_name and not initialiser:
                names.add(previous)          # a variable (or array)
            if token == "=":
                initialiser = True           # what follows is a value, not a name
            elif token in ";,":
                initialiser = False
        previous = token
    return names
