"""Left-to-right evaluation for targets whose compiler may pick any order (C++):
IR -> IR.

docs/language.md#left-to-right: operands, call arguments and compound assignments are evaluated
left to right on every target. C++ leaves the order of a call's arguments and of
the operands of `+`, `==`, ... unspecified (avr-gcc evaluates arguments right to
left). Two operands can only tell the order apart when one contains a call (a
metamethod acts on the world, a user method may also change a global) and the
other contains a call too or reads a global: locals cannot change inside an
expression. Such operands are evaluated into temporaries first, in order:

    pair(next(1), next(2));      ->   int32_t _t1 = next(1);
                                      pair(_t1, next(2));

A temporary for the right side of `&&`/`||` runs only when that side would; a
loop condition that needs temporaries is evaluated at the top of every round:

    while (f() < g()) { ... }    ->   while (true) {
                                          int32_t _t1 = f();
                                          if (!(_t1 < g())) break;
                                          ...
"""

from __future__ import annotations

from collections.abc import Container, Iterable

from commonlang.middle import ir

_LOGICAL = ("&&", "||")


class Ordering:
    """Rewrites one function's statements; `temporary(type)` names a fresh local
    (a Temporaries)."""

    def __init__(self, global_names, temporary) -> None:
        self.global_names = set(global_names)
        self.temporary = temporary
        # id(expression) -> (calls, reads globals); an operand is asked about at every
        # level of the chain above it, so the answers are kept (linear, not quadratic)
        # id(e) -> (e, (it can act, it reads globals)); e keeps its id from reuse
        self._facts: dict[int, tuple[object, tuple[bool, bool]]] = {}

    def _calls(self, e) -> bool:
        """Whether evaluating e can act on the world, change a global or fault."""
        return self._facts_of(e)[0]

    def _reads_globals(self, e) -> bool:
        """Whether e reads a global (a call may read any)."""
        return self._facts_of(e)[1]

    def _facts_of(self, e):
        known = self._facts.get(id(e))
        if known is not None:
            return known[1]
        if isinstance(e, ir.Var):
            facts = (False, e.name in self.global_names)
        elif isinstance(e, ir.Call):
            facts = (True, True)
        elif isinstance(e, ir.Binary):
            left, right = self._facts_of(e.left), self._facts_of(e.right)
            # a checked division may fault: nothing to its right may run before it
            facts = (bool(e.line) or left[0] or right[0], left[1] or right[1])
        elif isinstance(e, (ir.Unary, ir.ToString, ir.Wrap)):
            facts = self._facts_of(e.operand)
        else:
            facts = (False, False)
        # keeping `e` keeps its id from being reused by a later node
        self._facts[id(e)] = (e, facts)
        return facts

    # ----- expressions: (statements to run first, the expression) ---------------------

    def expr(self, e: ir.Expression) -> tuple[list[ir.Statement], ir.Expression]:
        if isinstance(e, ir.Binary) and e.op in _LOGICAL:
            return self._short_circuit(e)
        if isinstance(e, ir.Binary):
            before, (left, right) = self._in_order([e.left, e.right])
            return before, ir.Binary(e.op, left, right, e.type, e.line)
        if isinstance(e, ir.Call):
            before, args = self._in_order(e.args)
            return before, ir.Call(e.name, args, e.type, e.meta)
        if isinstance(e, ir.Unary):
            before, operand = self.expr(e.operand)
            return before, ir.Unary(e.op, operand, e.type)
        if isinstance(e, ir.ToString):
            before, operand = self.expr(e.operand)
            return before, ir.ToString(operand)
        if isinstance(e, ir.Wrap):
            before, operand = self.expr(e.operand)
            return before, ir.Wrap(operand)
        return [], e

    def _in_order(self, operands):
        """Operands whose order is unspecified, made to run left to right."""
        calls = [self._calls(o) for o in operands]
        reads = [self._reads_globals(o) for o in operands]
        before, out = [], []
        for index, operand in enumerate(operands):
            first, value = self.expr(operand)
            later_calls = any(calls[index + 1:])
            later_reads = any(reads[index + 1:])
            hoist = (reads[index] and later_calls) or (calls[index] and later_reads)
            before += first
            if hoist:
                name = self.temporary(operand.type)
                before.append(ir.Declare(name, operand.type, value))
                value = ir.Var(name, operand.type)
            out.append(value)
        return before, out

    def _short_circuit(self, e):
        before, left = self.expr(e.left)
        name = self.temporary("boolean")       # named before the right side's own
        after, right = self.expr(e.right)
        if not after:
            self.temporary.release(name)
            return before, ir.Binary(e.op, left, right, e.type, e.line)
        # the right side's temporaries run only when the left side does not decide
        result = ir.Var(name, "boolean")
        test = result if e.op == "&&" else ir.Unary("!", result, "boolean")
        return before + [
            ir.Declare(name, "boolean", left),
            ir.If(test, after + [ir.Assign(name, "=", right, "boolean")], None),
        ], result

    # ----- statements ------------------------------------------------------------

    def body(self, statements: Iterable[ir.Statement]) -> list[ir.Statement]:
        out = []
        for st in statements:
            out += self.statement(st)
        return out

    def statement(self, st: ir.Statement) -> list[ir.Statement]:
        if isinstance(st, ir.Declare):
            before, init = self.expr(st.init)
            return before + [ir.Declare(st.name, st.type, init, st.line)]
        if isinstance(st, ir.Assign):
            value = st.value
            if st.op != "=" and st.name in self.global_names and self._calls(value):
                # g += f(): g is read before f() runs, which may change it
                value = ir.Binary(st.op[0], ir.Var(st.name, st.type), value, st.type)
                before, value = self.expr(value)
                return before + [ir.Assign(st.name, "=", value, st.type, st.line)]
            before, value = self.expr(value)
            return before + [ir.Assign(st.name, st.op, value, st.type, st.line)]
        if isinstance(st, ir.Evaluate):
            before, call = self.expr(st.call)
            assert isinstance(call, ir.Call)     # ordering a call's arguments keeps the call
            return before + [ir.Evaluate(call, st.line)]
        if isinstance(st, ir.Return):
            if st.value is None:
                return [st]
            before, value = self.expr(st.value)
            return before + [ir.Return(value, st.line)]
        if isinstance(st, ir.If):
            before, condition = self.expr(st.condition)
            otherwise = self.body(st.otherwise) if st.otherwise is not None else None
            return before + [ir.If(condition, self.body(st.then), otherwise, st.line)]
        if isinstance(st, ir.While):
            before, condition = self.expr(st.condition)
            body = self.body(st.body)
            if not before:
                return [ir.While(condition, body, st.line)]
            return [ir.While(ir.Const("boolean", True), before + [self._exit_unless(condition)]
                             + body, st.line)]
        if isinstance(st, ir.For):
            return self._for(st)
        if isinstance(st, ir.Block):
            return [ir.Block(self.body(st.body), st.line)]
        return [st]       # Increment, Omitted, Break

    def _exit_unless(self, condition):
        return ir.If(ir.Unary("!", condition, "boolean"), [ir.Break()], None)

    def _for(self, st):
        init = self.statement(st.init) if st.init is not None else []
        before, condition = self.expr(st.condition) if st.condition is not None else ([], None)
        step = self.statement(st.step) if st.step is not None else []
        body = self.body(st.body)
        if not before and len(init) <= 1 and len(step) <= 1:
            return [ir.For(init[0] if init else None, condition, step[0] if step else None,
                           body, st.line)]
        # CommonLang has no `continue`, so the step always runs at the end of the body
        test = [self._exit_unless(condition)] if condition is not None else []
        loop = ir.While(ir.Const("boolean", True), before + test + body + step, st.line)
        return [ir.Block(init + [loop], st.line)]


class Temporaries:
    """Names for temporaries: _t1, _t2, ... in the order they are taken."""

    def __init__(self, taken) -> None:
        self.taken = taken
        self.count = 0

    def __call__(self, _type) -> str:
        while True:
            self.count += 1
            name = f"_t{self.count}"
            if name not in self.taken:
                return name

    def release(self, name: str) -> None:
        """Give back the name just taken, when it was not needed after all."""
        if name == f"_t{self.count}":
            self.count -= 1


def order_function(function: ir.Function, global_names: Iterable[str], taken: Container[str]
                   ) -> ir.Function:
    """The function with every order-sensitive operand evaluated left to right;
    temporaries are named _t1, _t2, ... avoiding the names in `taken`."""
    body = Ordering(global_names, Temporaries(taken)).body(function.body)
    return ir.Function(function.name, function.return_type, function.params, body,
                       function.line, function.globals_written)
