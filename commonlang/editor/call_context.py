"""Where the cursor is in the text being typed, read from the text itself (it
rarely parses while someone types): which call's argument list it is in and at
which argument, and what kind of thing may be typed there (a statement, an
expression of some type, a member of a script, a top-level block).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from commonlang.frontend import lexicon

_WORD_END = re.compile(lexicon.WORD + r"\Z")
_NAME_END = re.compile(f"({lexicon.WORD}){lexicon.BLANK}*\\Z")
_TYPES = ("int", "boolean", "string", "void")
_CONTROL = ("if", "while", "for")
_LOOKBACK = 4000          # characters before the cursor worth reading


def text_before(lines: Sequence[str], line: int, col: int) -> str:
    """The text before (line, col) — at most a few thousand characters of it —
    with comments and strings blanked."""
    if not 0 < line <= len(lines):
        return ""
    parts = [lines[line - 1][:col - 1]]
    size, row = len(parts[0]), line - 2
    while row >= 0 and size < _LOOKBACK:
        parts.append(lines[row])
        size += len(lines[row]) + 1
        row -= 1
    return lexicon.without_noise("\n".join(reversed(parts)))


def brace_depth(lines: Sequence[str], line: int, col: int) -> int:
    """How many braces are open at (line, col): 0 between top-level blocks, 1 in a
    script's (or the collection's) body, 2 or more in a method."""
    if not 0 < line <= len(lines):
        return 0
    text = "\n".join([*lines[:line - 1], lines[line - 1][:col - 1]])
    text = lexicon.without_noise(text)
    return max(text.count("{") - text.count("}"), 0)


@dataclass(frozen=True)
class OpenCall:
    name: str
    argument: int           # 0-based index of the argument the cursor is in


def open_call(before: str) -> OpenCall | None:
    """The innermost call whose '(' is open before the cursor, or None."""
    depth, commas = 0, 0
    for i in range(len(before) - 1, -1, -1):
        ch = before[i]
        if ch == ")":
            depth += 1
        elif ch == "(":
            if depth == 0:
                found = _NAME_END.search(before[:i])
                if found is None or found.group(1) in _CONTROL:
                    return None
                return OpenCall(found.group(1), commas)
            depth -= 1
        elif ch == "," and depth == 0:
            commas += 1
        elif ch in ";{}":
            return None
    return None


@dataclass(frozen=True)
class Place:
    """What may be typed at the cursor."""

    kind: str               # 'statement', 'expression', 'name' (a new name: nothing to offer)
    expected: str | None = None     # the type an expression must have, when known
    call: OpenCall | None = None    # the call whose argument it is


def place_in_body(before: str, variable_type: Callable[[str], str | None] | None = None,
                  callee_params: Callable[[str], Sequence[str] | None] | None = None,
                  return_type: str | None = None) -> Place:
    """The kind of place in a method body. `variable_type(name)`, `callee_params(name)`
    and `return_type` (of the enclosing method) tell the types the text implies."""
    word = _WORD_END.search(before)
    head = before[:word.start()] if word else before
    stripped = head.rstrip()
    if not stripped or stripped[-1] in ";{}":
        return Place("statement")
    if re.search(r"\b(?:{})\s*\Z".format("|".join(_TYPES)), stripped):
        return Place("name")                        # `int |`: a new variable's name
    if re.search(r"\belse\s*\Z", stripped):
        return Place("statement")
    call = open_call(head)
    if call is not None:
        params = callee_params(call.name) if callee_params else None
        expected = params[call.argument] if params and call.argument < len(params) else None
        return Place("expression", expected, call)
    if re.search(r"\b(?:if|while)\s*\(\s*\Z", stripped) or \
            (re.search(r"\b(?:if|while)\s*\([^;{}]*\Z", stripped) and stripped[-1] in "(&|!"):
        return Place("expression", "boolean")
    if re.search(r"\breturn\s*\Z", stripped):
        return Place("expression", return_type if return_type != "void" else None)
    declared = re.search(r"\b(int|boolean|string)\s+[A-Za-z_]\w*\s*=\s*\Z", stripped)
    if declared:
        return Place("expression", declared.group(1))
    assigned = re.search(r"([A-Za-z_]\w*)\s*([-+*/]?)=\s*\Z", stripped)
    if assigned and not stripped.endswith("=="):
        kind = variable_type(assigned.group(1)) if variable_type else None
        if assigned.group(2) and assigned.group(2) != "+":
            kind = "int"
        return Place("expression", kind)
    if stripped[-1] in "(,=+-*/%<>!&|":
        expected = "boolean" if stripped[-1] in "&|!" else None
        if stripped[-1] in "<>" or stripped.endswith(("<=", ">=")):
            expected = "int"
        return Place("expression", expected)
    return Place("statement")
