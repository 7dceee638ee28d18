"""A warning where targets may evaluate an expression's calls in different orders.

Python evaluates operands and arguments left to right; C++ leaves the order of the
operands of `+`, `==`, ... and of a call's arguments unspecified. When two of them
contain calls and one of those is a user method (which may change variables or
call metamethods), the same script could behave differently on two robots, so
colc says so. `&&` and `||` are left to right everywhere and never warn.
"""

from __future__ import annotations

from commonlang import syntax as s
from commonlang.expressions import LOGICAL


def _calls(expr):
    """Every call in an expression, left to right."""
    if isinstance(expr, s.Call):
        found = []
        for arg in expr.args:
            found += _calls(arg)
        return found + [expr]
    if isinstance(expr, s.Unary):
        return _calls(expr.operand)
    if isinstance(expr, s.Binary):
        return _calls(expr.left) + _calls(expr.right)
    return []


def _first_unordered(expr):
    """The first call whose order against another call is not fixed, or None."""
    if isinstance(expr, s.Binary) and expr.op not in LOGICAL:
        groups = [_calls(expr.left), _calls(expr.right)]
        children = [expr.left, expr.right]
    elif isinstance(expr, s.Call):
        groups = [_calls(a) for a in expr.args]
        children = list(expr.args)
    elif isinstance(expr, s.Unary):
        return _first_unordered(expr.operand)
    elif isinstance(expr, s.Binary):
        return _first_unordered(expr.left) or _first_unordered(expr.right)
    else:
        return None
    busy = [g for g in groups if g]
    if len(busy) >= 2 and any(isinstance(c.callee, s.Method) for g in busy for c in g):
        return busy[1][0]
    for child in children:
        found = _first_unordered(child)
        if found is not None:
            return found
    return None


def _expressions(statement):
    """The expressions a statement evaluates itself (not those of nested blocks)."""
    if isinstance(statement, (s.VarDecl, s.GlobalVar)):
        return [statement.init] if statement.init is not None else []
    if isinstance(statement, s.Assign):
        return [statement.value]
    if isinstance(statement, s.CallStmt):
        return [statement.call]
    if isinstance(statement, (s.If, s.While)):
        return [statement.condition]
    if isinstance(statement, s.For):
        return [statement.condition] if statement.condition is not None else []
    if isinstance(statement, s.Return):
        return [statement.value] if statement.value is not None else []
    return []


def _statements(block):
    for statement in block.statements:
        yield statement
        if isinstance(statement, s.Block):
            yield from _statements(statement)
        elif isinstance(statement, s.If):
            yield from _statements(statement.then)
            other = statement.otherwise
            while isinstance(other, s.If):
                yield other
                yield from _statements(other.then)
                other = other.otherwise
            if other is not None:
                yield from _statements(other)
        elif isinstance(statement, (s.While, s.For)):
            if isinstance(statement, s.For):
                for part in (statement.init, statement.step):
                    if part is not None:
                        yield part
            yield from _statements(statement.body)


def check_evaluation_order(program: s.Program, reporter):
    """Warn at each call whose evaluation order differs between targets."""
    for script in program.scripts:
        for method in script.methods:
            for statement in _statements(method.body):
                for expr in _expressions(statement):
                    call = _first_unordered(expr)
                    if call is not None:
                        reporter.warning(
                            f"the call to '{call.name}' may run before or after the other "
                            "calls in this expression, depending on the target",
                            program.file, call.line, call.col, len(call.name),
                            notes=["C++ does not fix the order of operands and arguments; "
                                   "store one result in a variable first"])
