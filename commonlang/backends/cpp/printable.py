"""Strings that never need the heap: a metamethod whose native body only prints its
string parameter (`Serial.println(text)`) is a template over that parameter's type,
and a call passes the pieces of the concatenation -- literals from flash, numbers,
strings -- joined by reference. Its body's `Serial.println(text)` becomes
`colcPrintln(Serial, text)`, which prints the pieces in turn, each with Serial's own
print() (sketch.ino.jinja). `Log("bumps: " + bumps)` then builds no Arduino `String`,
which would pull malloc, realloc, free and the String class (over 1 KB of flash) into
a sketch that never stores a string; and no virtual printTo() (a `Printable`) stands
between the pieces and Serial, which cost the BumpCounter example ~270 bytes of flash
and 12 of RAM over the same program written by hand.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from typing import TYPE_CHECKING

from commonlang.backends.native_names import code_only

if TYPE_CHECKING:
    from commonlang.robots.model import MetamethodImpl


def _print_call(name: str) -> re.Pattern:
    """`OBJECT.print(name)` or `OBJECT.println(name)`, OBJECT a plain name (not a
    member of something else: the rewrite passes it to colcPrint as it is)."""
    return re.compile(rf"(?<![\w.:>])([A-Za-z_]\w*)\s*\.\s*print(ln)?\s*\(\s*"
                      rf"({re.escape(name)})\s*\)")


def printable_parameters(metamethods: Iterable[MetamethodImpl], not_code: str
                         ) -> dict[str, frozenset[int]]:
    """{metamethod name: frozenset of parameter indexes} of the string parameters
    whose every use in the body is the whole argument of a print() or println() of
    a named object."""
    found = {}
    for impl in metamethods:
        code = code_only(impl.body.text, not_code)
        indexes = set()
        for index, (kind, name) in enumerate(impl.params):
            if kind != "string":
                continue
            uses = len(re.findall(rf"\b{re.escape(name)}\b", code))
            prints = len(_print_call(name).findall(code))
            if uses and uses == prints:
                indexes.add(index)
        if indexes:
            found[impl.name] = frozenset(indexes)
    return found


def printing_body(text: str, names: Iterable[str], not_code: str) -> str:
    """The body with each `OBJECT.print(name)` / `OBJECT.println(name)` of the
    parameters `names` written `colcPrint(OBJECT, name)` / `colcPrintln(OBJECT,
    name)`; comments and string literals are left as they are."""
    skipped = re.compile(not_code, re.DOTALL)
    out, at = [], 0

    def rewrite(code):
        for name in names:
            code = _print_call(name).sub(
                lambda m: f"colcPrint{'ln' if m.group(2) else ''}({m.group(1)}, {m.group(3)})",
                code)
        return code

    for match in skipped.finditer(text):
        out.append(rewrite(text[at:match.start()]))
        out.append(match.group(0))
        at = match.end()
    out.append(rewrite(text[at:]))
    return "".join(out)
