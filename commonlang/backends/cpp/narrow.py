"""Script ints kept in a byte: an int variable of the script that is only ever set
to constants that fit a byte and only ever compared (`state = 2; ... if (state ==
1)`) holds nothing but those constants, so a uint8_t or int8_t keeps it exactly.
On an AVR a 32-bit int costs four loads, four stores and a four-byte compare at
each use: the team program's hand-over states (teamprogram.py) cost Relay's
Shield-Bot 250 bytes of flash as int32_t.

A counter kept below a byte constant is one too: `tick = tick + 1;` followed at
once by `boolean again = tick >= K; if (again) { tick = 0; }` (the team service's
repeat count, teamprogram.py) never holds more than K, or one more than a constant
it is set to; each such count costs 38 bytes of flash as int32_t.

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
        # counters (the docstring): name -> the limits K each count is reset at
        self.limits: dict[str, set[int]] = {}

    def counted(self, block: list, at: int) -> bool:
        """Whether block[at] counts a variable that block[at + 1:at + 3] resets at a
        byte constant (the docstring's counter); its limit recorded."""
        count = block[at]
        if not (type(count) is ir.Assign and count.op == "=" and _plus_one(count.value,
                                                                            count.name)):
            return False
        name = count.name
        if at + 2 >= len(block):
            return False
        check, reset = block[at + 1], block[at + 2]
        if not (type(check) is ir.Declare and type(check.init) is ir.Binary and
                check.init.op == ">=" and _is_var(check.init.left, name)):
            return False
        limit = _byte(check.init.right)
        if limit is None:
            return False
        if not (type(reset) is ir.If and _is_var(reset.condition, check.name) and
                not reset.otherwise and len(reset.then) == 1 and
                type(reset.then[0]) is ir.Assign and reset.then[0].name == name and
                reset.then[0].op == "=" and _byte(reset.then[0].value) is not None):
            return False
        self.limits.setdefault(name, set()).add(limit)
        return True

    def set_to(self, name: str, value: object) -> None:
        if type(value) is ir.Const and isinstance(value.value, int) and \
                not isinstance(value.value, bool):
            self.values.setdefault(name, set()).add(value.value)
        else:
            self.other.add(name)

    def walk(self, node: object, compared: bool = False) -> None:
        if isinstance(node, list):
            for at, item in enumerate(node):
                if self.counted(node, at):
                    continue            # (its read is the counting, its write + 1)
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


def _is_var(node: object, name: str) -> bool:
    return type(node) is ir.Var and node.name == name


def _byte(node: object) -> int | None:
    """The value of `node` when it is an int constant 0..255, else None."""
    if type(node) is ir.Const and type(node.value) is int and 0 <= node.value <= 255:
        return node.value
    return None


def _plus_one(node: object, name: str) -> bool:
    """Whether `node` is `name + 1`."""
    return type(node) is ir.Binary and node.op == "+" and _is_var(node.left, name) and \
        type(node.right) is ir.Const and node.right.value == 1 and node.right.type == "int"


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
        limits = uses.limits.get(name)
        if limits is not None:
            # a count reaches its limit, or one past a constant it is set to
            if all(0 <= v <= 254 for v in values) and max(limits) <= 255:
                narrow[name] = "uint8_t"
        elif all(0 <= v <= 255 for v in values):
            narrow[name] = "uint8_t"
        elif all(-128 <= v <= 127 for v in values):
            narrow[name] = "int8_t"
    return narrow
