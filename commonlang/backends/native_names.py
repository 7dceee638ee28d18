"""Names in native code: which identifiers a piece of native code uses, and which
top-level names a helper defines, for any language; a back end passes its
language's comment-and-string pattern (backend.py) and may scan definitions its own
way (cpp/names.py, python/names.py).

colc never parses native code; these are deliberately simple scans that err on
the safe side: `identifiers_in` over-estimates what code uses (so renaming avoids
every possible collision and no needed helper is left out), `defined_names_in`
finds a helper's top-level names (so a metamethod that uses `bridgeUp` pulls in
the helper that declares it).
"""

from __future__ import annotations

import re
from functools import cache

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_TOKEN = re.compile(r"[A-Za-z_]\w*|\S")
# words followed by a parenthesis that name nothing: `__attribute__((noinline)) void
# servoPulses(...)` defines servoPulses, not `__attribute__` (which made any code that
# mentions `__attribute__` pull in that helper)
_NOT_DEFINED = frozenset({"__attribute__", "__declspec", "alignas", "decltype", "asm",
                          "__asm__"})


@cache
def _pattern(not_code: str):
    return re.compile(not_code, re.DOTALL)


def code_only(text: str, not_code: str) -> str:
    """Native code with its comments and string literals blanked out."""
    return _pattern(not_code).sub(" ", text or "")


def identifiers_in(text: str, not_code: str) -> set:
    """Every identifier of a piece of native code outside comments and strings."""
    return set(_IDENTIFIER.findall(code_only(text, not_code)))


def defined_names_in(text: str, not_code: str) -> set:
    """Top-level names of brace-structured code: the name before a `(` or `{` at
    depth 0 (a function), before `[ = ; ,` (a variable or array)."""
    names: set[str] = set()
    depth, previous, initialiser = 0, "", False
    for token in _TOKEN.findall(code_only(text, not_code)):
        is_name = previous[:1].isalpha() or previous[:1] == "_"
        if token in "{(":
            if depth == 0 and token == "(" and is_name and not initialiser and \
                    previous not in _NOT_DEFINED:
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
