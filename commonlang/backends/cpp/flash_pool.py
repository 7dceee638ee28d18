"""Literal texts passed more than once, kept once in flash.

A literal the script passes as C text or as printable pieces (texts.py,
printable.py) is spelled `F("...")`, and every `F` is a flash string of its own:
the compiler merges no two of them, not even under LTO. A team program passes the
same topics and message prefixes at every hand-over (Relay's Shield-Bot part
passed "colc/relay/ev3_1" six times: 85 bytes of copies), so a literal met at two
places or more is declared once, as a named PROGMEM array before the sketch's
functions, and each place names it (a macro: on a core other than the AVR's, a
host's stand-in among them, the name is the place's own F() as before). A literal
that a forms table holds (texts.form_tables: a team's message prefixes are in the
table of the texts it receives) is named in that table instead, at one place too:
Relay's Shield-Bot part kept its four prefixes twice, 66 bytes.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable

from commonlang.backends.cpp.texts import made_pieces, program_calls
from commonlang.middle import ir


def _literals(arg: ir.Expression, printed: bool) -> list[str]:
    """The literal texts the writer spells `F(...)` for one argument: a literal, the
    literal pieces of a text made on the stack, or of printed pieces."""
    if isinstance(arg, ir.Default):
        return []
    if isinstance(arg, ir.Const) and arg.type == "string":
        return [str(arg.value)]
    if printed:
        found: list[str] = []

        def collect(node):
            if isinstance(node, ir.Binary) and node.op == "+" and node.type == "string":
                collect(node.left)
                collect(node.right)
            elif isinstance(node, ir.Const) and node.type == "string" and \
                    not isinstance(node, ir.Default) and node.value:
                found.append(str(node.value))

        collect(arg)
        return found
    pieces = made_pieces(arg)
    return [p for p in pieces or () if isinstance(p, str) and p]


def shared_literals(program: ir.Program, texts: dict[str, frozenset[int]],
                    printable: dict[str, frozenset[int]],
                    as_forms: set[tuple[str, int]], tables: Iterable[str] = ()) -> list[str]:
    """The literals passed as C text or printed pieces at two places or more, or at
    one when one of the forms' `tables` holds it (texts.form_tables: it is named
    there), in the order the program first passes them (the same sketch on every
    run); the parameters `as_forms` take no text (texts.form_parameters)."""
    counted: Counter[str] = Counter()
    for call in program_calls(program):
        if not call.meta:
            continue
        for index, arg in enumerate(call.args):
            if (call.name, index) in as_forms:
                continue
            if index in printable.get(call.name, ()):
                counted.update(_literals(arg, printed=True))
            elif index in texts.get(call.name, ()):
                counted.update(_literals(arg, printed=False))
    tables = list(tables)
    return [text for text, count in counted.items()
            if text and (count > 1 or any(text + "\0" in table for table in tables))]


def place_in_tables(text: str, tables: Iterable[tuple[str, str, str]]) -> str | None:
    """Where a forms table (texts.form_tables: array, macro, characters) holds
    `text` and its '\0', as a C expression (`colcForms_M_p + 14`), or None."""
    for array, _, table in tables:
        at = table.encode("utf-8").find((text + "\0").encode("utf-8"))    # (in bytes)
        if at >= 0:
            return f"{array} + {at}" if at else array
    return None
