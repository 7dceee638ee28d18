"""Script ints kept in a byte: an int variable of the script that is only ever set
to constants that fit a byte and only ever compared (`state = 2; ... if (state ==
1)`) holds nothing but those constants, so a uint8_t or int8_t keeps it exactly.
On an AVR a 32-bit int costs four loads, four stores and a four-byte compare at
each use: the team program's hand-over states (teamprogram.py) cost Relay's
Shield-Bot 250 bytes of flash as int32_t.

Only a compared read is safe: in arithmetic a byte meets C++'s 16-bit int on an
AVR (`state * 1000` would overflow where the script's 32-bit int does not), and an
int8_t prints as a character.
"""

from __future__ import annotations

from dataclasses import fields, is_dataclass

from commonlang.middle import ir

_COMPARISONS = frozenset({"==", "!=", "<", ">", "<=", ">="})


class _Uses:
    """What the program does with each variable name."""

    def __init__(self) -> None:
        self.values: dict[str, set[int]] = {}   # the constants each is set to
        self.other: set[str] = set()            # names used any other way

    def set_to(self, name: str, value: object) -> None:
        if type(value) is ir.Const and isinstance(value.value, int) and \
                not isinstance(value.value, bool):
            self.values.setdefault(name, set()).add(value.value)
        else:
            self.other.add(name)

    def walk(self, node: object, compared: bool = False) -> None:
        if isinstance(node, list):
            for item in node:
                self.walk(item)
            return
        if not is_dataclass(node) or isinstance(node, type):
            return
        if isinstance(node, ir.Var):
            if not compared:
                self.other.add(node.name)
            return
        if isinstance(node, ir.Assign):
            if node.op == "=":
                self.set_to(node.name, node.value)
            else:
                self.other.add(node.name)
        elif isinstance(node, ir.Increment):
            self.other.add(node.name)
        elif isinstance(node, ir.Declare):
            self.other.add(node.name)           # a local: not the global's name
        if isinstance(node, ir.Binary) and node.op in _COMPARISONS:
            self.walk(node.left, compared=True)
            self.walk(node.right, compared=True)
            return
        for f in fields(node):
            value = getattr(node, f.name)
            if isinstance(value, list) or (is_dataclass(value) and not isinstance(value, type)):
                self.walk(value)


def byte_globals(program: ir.Program) -> dict[str, str]:
    """{name: 'uint8_t' or 'int8_t'} of the script's int globals kept in a byte."""
    functions = [program.setup, program.loop, *program.functions]
    if any(isinstance(f, ir.GoalRuntime) for f in functions):
        return {}               # (its C++ is the back end's own: it is not read here)
    uses = _Uses()
    for function in functions:
        uses.walk(function.body)
    narrow = {}
    for declare in program.globals:
        uses.walk(declare.init)
        name = declare.name
        if declare.type != "int" or name in uses.other:
            continue
        uses.set_to(name, declare.init)
        values = uses.values.get(name, set())
        if name in uses.other or not values:
            continue
        if all(0 <= v <= 255 for v in values):
            narrow[name] = "uint8_t"
        elif all(-128 <= v <= 127 for v in values):
            narrow[name] = "int8_t"
    return narrow
