"""Strings that never need the heap: a metamethod whose native body only prints its
string parameter (`Serial.println(text)`) takes it as `const Printable &`, and a call
passes the pieces of the concatenation -- literals from flash, numbers, strings --
joined by reference, each printed in turn. `Log("bumps: " + bumps)` then builds no
Arduino `String`, which would pull malloc, realloc, free and the String class (over
1 KB of flash) into a sketch that never stores a string.
"""

from __future__ import annotations

import re

from commonlang.backends.native_names import code_only


def printable_parameters(metamethods, not_code) -> dict:
    """{metamethod name: frozenset of parameter indexes} of the string parameters
    whose every use in the body is the whole argument of a print() or println()."""
    found = {}
    for impl in metamethods:
        code = code_only(impl.body.text, not_code)
        indexes = set()
        for index, (kind, name) in enumerate(impl.params):
            if kind != "string":
                continue
            uses = len(re.findall(rf"\b{re.escape(name)}\b", code))
            prints = len(re.findall(rf"\.\s*print(?:ln)?\s*\(\s*{re.escape(name)}\s*\)", code))
            if uses and uses == prints:
                indexes.add(index)
        if indexes:
            found[impl.name] = frozenset(indexes)
    return found
