"""32-bit wrapping for targets whose ints never overflow (Python): IR -> IR.

docs/language.md#integers-wrap: an int is 32-bit two's complement on every target and arithmetic
that leaves the range wraps. `+`, `-`, `*` and unary `-` are ring operations:
wrapping once at the end of a chain of them gives the same value as wrapping
after each step, so only the root of such a chain gets an `ir.Wrap`, and only
when interval arithmetic says its value can leave the range (variables, calls and
parameters hold any int; constants only themselves). `/` and `%` wrap inside
their runtime helpers (only INT32_MIN / -1 leaves the range).

Compound assignments become `x = wrap(x op e)`; `x++`, `x--`, `x += 5` and
`x -= 5` are marked `wraps` instead, for a one-sided check after the update (a
comparison costs far less than a call on a Python robot), except the step of a
counting loop whose condition bounds the counter (`for (...; i < n; i++)` with `i`
not assigned in the body): the condition keeps `i + 1` in range.
"""

from __future__ import annotations

from collections.abc import Iterable

from commonlang.frontend.expressions import INT32_MAX, INT32_MIN
from commonlang.middle import ir

_FULL = (INT32_MIN, INT32_MAX)
_RING = ("+", "-", "*")


def _is_ring(e) -> bool:
    return (isinstance(e, ir.Binary) and e.op in _RING and e.type == "int") or \
        (isinstance(e, ir.Unary) and e.op == "-" and e.type == "int")


def _interval(e):
    """The (low, high) an int expression can take before any wrapping."""
    if isinstance(e, ir.Const) and isinstance(e.value, int) and not isinstance(e.value, bool):
        return e.value, e.value
    if isinstance(e, ir.Unary) and _is_ring(e):
        low, high = _interval(e.operand)
        return -high, -low
    if isinstance(e, ir.Binary) and _is_ring(e):
        (a, b), (c, d) = _interval(e.left), _interval(e.right)
        if e.op == "+":
            return a + c, b + d
        if e.op == "-":
            return a - d, b - c
        products = (a * c, a * d, b * c, b * d)
        return min(products), max(products)
    return _FULL


class Wrapping:
    """Inserts ir.Wrap where an int can leave 32 bits; `used` says whether any was."""

    def __init__(self, global_names) -> None:
        self.global_names = set(global_names)
        self.used = False           # an ir.Wrap was needed (the _wrap helper)
        self.used_check = False     # only in-place checks after += / ++

    # ----- expressions ------------------------------------------------------------

    def expr(self, e: ir.Expression, in_chain: bool = False) -> ir.Expression:
        if isinstance(e, ir.Binary):
            inner = _is_ring(e)
            e = ir.Binary(e.op, self.expr(e.left, inner), self.expr(e.right, inner), e.type,
                          e.line)
        elif isinstance(e, ir.Unary):
            e = ir.Unary(e.op, self.expr(e.operand, _is_ring(e)), e.type)
        elif isinstance(e, ir.Call):
            return ir.Call(e.name, [self.expr(a) for a in e.args], e.type, e.meta)
        elif isinstance(e, ir.ToString):
            return ir.ToString(self.expr(e.operand))
        else:
            return e
        if _is_ring(e) and not in_chain:
            low, high = _interval(e)
            if low < INT32_MIN or high > INT32_MAX:
                self.used = True
                return ir.Wrap(e)
        return e

    # ----- statements ------------------------------------------------------------

    def body(self, statements: Iterable[ir.Statement]) -> list[ir.Statement]:
        return [self.statement(st) for st in statements]

    def statement(self, st: ir.Statement, bounded: bool = False) -> ir.Statement:
        """`bounded`: st is the step of a loop whose condition keeps it in range."""
        if isinstance(st, ir.Declare):
            return ir.Declare(st.name, st.type, self.expr(st.init), st.line)
        if isinstance(st, ir.Assign):
            if st.type == "int" and st.op in ("+=", "-=") and _constant(st.value):
                # one comparison after the update is far cheaper than a call
                self.used_check = True
                return ir.Assign(st.name, st.op, st.value, "int", st.line, wraps=True)
            if st.type == "int" and st.op in ("+=", "-=", "*="):
                value = ir.Binary(st.op[0], ir.Var(st.name, "int"), st.value, "int")
                return ir.Assign(st.name, "=", self.expr(value), "int", st.line)
            return ir.Assign(st.name, st.op, self.expr(st.value), st.type, st.line)
        if isinstance(st, ir.Increment):
            return ir.Increment(st.name, st.delta, st.line, wraps=not bounded)
        if isinstance(st, ir.Evaluate):
            call = self.expr(st.call)
            assert isinstance(call, ir.Call)     # a call's wrapping is inside its arguments
            return ir.Evaluate(call, st.line)
        if isinstance(st, ir.Return):
            return ir.Return(self.expr(st.value) if st.value is not None else None, st.line)
        if isinstance(st, ir.If):
            otherwise = self.body(st.otherwise) if st.otherwise is not None else None
            return ir.If(self.expr(st.condition), self.body(st.then), otherwise, st.line)
        if isinstance(st, ir.While):
            return ir.While(self.expr(st.condition), self.body(st.body), st.line)
        if isinstance(st, ir.For):
            init = self.statement(st.init) if st.init is not None else None
            condition = self.expr(st.condition) if st.condition is not None else None
            step = None
            if st.step is not None:
                step = self.statement(st.step, bounded=self._bounded_step(st))
            return ir.For(init, condition, step, self.body(st.body), st.line)
        if isinstance(st, ir.Block):
            return ir.Block(self.body(st.body), st.line)
        return st          # Omitted, Break

    def _bounded_step(self, loop) -> bool:
        """True when `loop`'s step is i++ under `i < e` (or i-- under `i > e`) and
        nothing in the body can change i between the test and the step."""
        step, cond = loop.step, loop.condition
        if not isinstance(step, ir.Increment) or not isinstance(cond, ir.Binary):
            return False
        name = step.name
        below = ("<", ">") if step.delta > 0 else (">", "<")
        counter_left = isinstance(cond.left, ir.Var) and cond.left.name == name
        counter_right = isinstance(cond.right, ir.Var) and cond.right.name == name
        if not ((cond.op == below[0] and counter_left) or
                (cond.op == below[1] and counter_right)):
            return False
        if name in self.global_names and _has_call(loop.body):
            return False       # a user method may change a global counter
        return not _assigns(loop.body, name)


def _constant(e) -> bool:
    return isinstance(e, ir.Const) and type(e.value) is int


def _has_call(node) -> bool:
    if isinstance(node, ir.Call):
        return True
    if isinstance(node, list):
        return any(_has_call(item) for item in node)
    if hasattr(node, "__dataclass_fields__"):
        return any(_has_call(getattr(node, f)) for f in node.__dataclass_fields__)
    return False


def _assigns(node, name) -> bool:
    """Whether a statement list assigns `name` anywhere (nested blocks included)."""
    if isinstance(node, list):
        return any(_assigns(item, name) for item in node)
    if isinstance(node, (ir.Assign, ir.Increment, ir.Declare)):
        return node.name == name
    if isinstance(node, (ir.If, ir.While, ir.For, ir.Block)):
        parts = [getattr(node, f) for f in node.__dataclass_fields__]
        return any(_assigns(p, name) for p in parts
                   if isinstance(p, list) or hasattr(p, "__dataclass_fields__"))
    return False


def wrap_function(function: ir.Function, global_names: Iterable[str]) -> tuple[ir.Function, bool]:
    """(the function with its int results wrapped, whether any wrap was needed)."""
    wrapping = Wrapping(global_names)
    body = wrapping.body(function.body)
    wrapped = ir.Function(function.name, function.return_type, function.params, body,
                          function.line, function.globals_written)
    return wrapped, wrapping.used
