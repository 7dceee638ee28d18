"""Compile-time evaluation of constant expressions with the semantics of
docs/language.md#constant-expressions.

Used by the checker (overflowing constants and division by a constant zero are
errors; `while (true)` never ends; global initialisers must be constant) and by
lowering (constant int arithmetic is folded so that no target evaluates it in a
narrower type — on AVR a bare literal is a 16-bit int).
"""

from __future__ import annotations

from commonlang.frontend import syntax as s
from commonlang.frontend.expressions import INT32_MAX, INT32_MIN


class NotConstant(Exception):
    pass


class ConstantError(Exception):
    """A constant expression whose value is an error (overflow, division by zero)."""

    def __init__(self, message, node, overflow=True) -> None:
        super().__init__(message)
        self.node = node
        self.overflow = overflow   # False: division or remainder by zero


def c_div(a: int, b: int) -> int:
    """Integer division truncating toward zero, as in C."""
    q = abs(a) // abs(b)
    return -q if (a < 0) != (b < 0) else q


def c_mod(a: int, b: int) -> int:
    """Remainder with the sign of the dividend, as in C."""
    r = abs(a) % abs(b)
    return -r if a < 0 else r


def _int_result(value, node):
    if not INT32_MIN <= value <= INT32_MAX:
        raise ConstantError(f"constant expression overflows a 32-bit int (value {value})", node)
    return value


# the value of a constant expression: an int, a boolean or a string
Constant = int | bool | str


def evaluate(expr: s.Expr) -> Constant:
    """The value of a constant expression, or raise NotConstant / ConstantError.

    Each node remembers its answer: the checker asks at every node of a chain like
    `1 + 1 + ... + 1` and lowering asks again, so without the memo a chain of n
    terms would cost n * n steps (a subtree's value depends on nothing outside it).
    """
    memo = expr.constant
    if memo is None:
        try:
            memo = (_evaluate(expr),)
        except (NotConstant, ConstantError) as exc:
            # kept without its traceback, which would keep alive every frame it went
            # through, with their locals, for as long as the tree lives
            memo = exc.with_traceback(None)
        expr.constant = memo
    if isinstance(memo, Exception):
        # a new exception each time: the raise hangs its traceback on what it raises,
        # and through it the frames of whoever asked (the checker's: 11 MB of peak memory
        # for a 10,000-line script) would stay reachable from the memo
        raise _again(memo)
    return memo[0]


def _again(exc):
    if isinstance(exc, ConstantError):
        return ConstantError(str(exc), exc.node, exc.overflow)
    return NotConstant(*exc.args)


def _evaluate(expr):
    if isinstance(expr, (s.IntLiteral, s.BoolLiteral, s.StringLiteral)):
        return expr.value
    if isinstance(expr, s.Unary):
        value = evaluate(expr.operand)
        if expr.op == "-":
            if not isinstance(value, int) or isinstance(value, bool):
                raise NotConstant()
            return _int_result(-value, expr)
        if not isinstance(value, bool):
            raise NotConstant()
        return not value
    if isinstance(expr, s.Binary):
        op = expr.op
        if op in ("&&", "||"):
            left = evaluate(expr.left)
            if not isinstance(left, bool):
                raise NotConstant()
            if op == "&&" and not left:
                return False
            if op == "||" and left:
                return True
            right = evaluate(expr.right)
            if not isinstance(right, bool):
                raise NotConstant()
            return right
        left, right = evaluate(expr.left), evaluate(expr.right)
        return _binary(op, left, right, expr)
    raise NotConstant()


def _binary(op, left, right, node):
    both_int = all(isinstance(v, int) and not isinstance(v, bool) for v in (left, right))
    if op == "==":
        return left == right
    if op == "!=":
        return left != right
    if op == "+" and (isinstance(left, str) or isinstance(right, str)):
        if isinstance(left, bool) or isinstance(right, bool):
            raise NotConstant()
        return f"{left}{right}"
    if not both_int:
        raise NotConstant()
    if op == "+":
        return _int_result(left + right, node)
    if op == "-":
        return _int_result(left - right, node)
    if op == "*":
        return _int_result(left * right, node)
    if op in ("/", "%"):
        if right == 0:
            raise ConstantError("division by zero in a constant expression"
                                if op == "/" else "remainder by zero in a constant expression",
                                node, overflow=False)
        return _int_result(c_div(left, right) if op == "/" else c_mod(left, right), node)
    if op == "<":
        return left < right
    if op == ">":
        return left > right
    if op == "<=":
        return left <= right
    if op == ">=":
        return left >= right
    raise NotConstant()


def try_evaluate(expr: s.Expr) -> Constant | None:
    """The constant value of expr, or None when it is not constant (or erroneous)."""
    try:
        return evaluate(expr)
    except (NotConstant, ConstantError):
        return None
