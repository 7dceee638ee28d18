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

And a count made only once it is a byte constant: `if (errands == 0) { ...;
errands++; }` (a script's run-once flag) holds at most that constant + 1, when
nothing called between the check and the count changes it.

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
        # counts made once equal (the docstring): name -> [(the constant it was
        # checked equal to, the user methods called between check and count)]
        self.guarded: dict[str, list[tuple[int, set[str]]]] = {}

    def guarded_count(self, node: object) -> int | None:
        """The index in node.then of a count that node (an If) makes only once its
        variable equals a byte constant (the docstring), recorded; else None."""
        if not (type(node) is ir.If and type(node.condition) is ir.Binary and
                node.condition.op == "==" and type(node.condition.left) is ir.Var):
            return None
        name = node.condition.left.name
        equal = _byte(node.condition.right)
        if equal is None:
            return None
        counts = [at for at, st in enumerate(node.then) if _counts(st, name)]
        if len(counts) != 1:
            return None
        before = node.then[:counts[0]]
        if name in _written(before):
            return None
        self.guarded.setdefault(name, []).append((equal, _user_calls(before)))
        return counts[0]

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
        count = self.guarded_count(node)
        if count is not None:
            assert type(node) is ir.If
            self.walk(node.condition)
            self.walk(node.then[:count] + node.then[count + 1:])
            self.walk(node.otherwise or [])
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


def _counts(st: object, name: str) -> bool:
    """Whether `st` is `name++` or `name = name + 1`."""
    return (type(st) is ir.Increment and st.name == name and st.delta == 1) or \
        (type(st) is ir.Assign and st.name == name and st.op == "=" and
         _plus_one(st.value, name))


def _below(node: object, found: list) -> None:
    """Every dataclass node below `node` (lists and fields) into `found`."""
    if isinstance(node, list):
        for item in node:
            _below(item, found)
    elif is_dataclass(node) and not isinstance(node, type):
        found.append(node)
        for f in fields(node):
            _below(getattr(node, f.name), found)


def _written(code: object) -> set[str]:
    """The names `code` assigns or counts (its own statements, not its calls')."""
    found: list = []
    _below(code, found)
    return {n.name for n in found if type(n) in (ir.Assign, ir.Increment)}


def _user_calls(code: object) -> set[str]:
    """The user methods `code` calls."""
    found: list = []
    _below(code, found)
    return {n.name for n in found if type(n) is ir.Call and not n.meta}


def _writes(functions: list[ir.Function]) -> dict[str, set[str]]:
    """{user method: the names it or any method it calls assigns or counts}."""
    direct = {f.name: _written(f.body) for f in functions}
    calls = {f.name: _user_calls(f.body) for f in functions}
    writes = {name: set(names) for name, names in direct.items()}
    changed = True
    while changed:
        changed = False
        for name in writes:
            for callee in calls[name]:
                more = writes.get(callee, set()) - writes[name]
                if more:
                    writes[name] |= more
                    changed = True
    return writes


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
    writes = _writes(functions)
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
        guarded = uses.guarded.get(name)
        if guarded is not None:
            if limits is not None or any(name in writes.get(called, {name})
                                         for _, between in guarded for called in between):
                continue        # (a method called between check and count changes it)
            # once equal to a constant, one more; set to constants otherwise
            if all(0 <= v <= 255 for v in values) and \
                    all(equal <= 254 for equal, _ in guarded):
                narrow[name] = "uint8_t"
        elif limits is not None:
            # a count reaches its limit, or one past a constant it is set to
            if all(0 <= v <= 254 for v in values) and max(limits) <= 255:
                narrow[name] = "uint8_t"
        elif all(0 <= v <= 255 for v in values):
            narrow[name] = "uint8_t"
        elif all(-128 <= v <= 127 for v in values):
            narrow[name] = "int8_t"
    return narrow
