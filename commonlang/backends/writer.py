"""What every language writer shares: dispatch over the IR, the if/else-if chain,
and string-literal escaping. A language's writer (cpp/writer.py, python/writer.py)
only says how each construct is spelt.

Dispatch is by IR class name: an expression `ir.Call` is written by `expr_Call`, a
statement `ir.While` by `statement_While`, the simple statements a for header can
hold by `simple_Assign`... A writer for a new language starts from this class and
fills in the spellings its language needs; every writer gets the same tree.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from commonlang.middle import ir

INDENT = "    "


class Writer:
    """Turns IR functions and statements into lines of one language."""

    # precedence of what binds tightest: a name, a call, a literal
    ATOM = 100
    # precedence of a unary minus (a negative literal needs parentheses where one would)
    UNARY = 90
    # the spelling of `true` and `false`
    TRUE, FALSE = "true", "false"
    # string_literal's str.translate table, made once per writer class (_escapes)
    _ESCAPE_TABLE: ClassVar[dict[int, str]]
    # what ends a simple statement (';' in C++)
    TERMINATOR = ""
    # characters with a short escape in string literals (the control characters
    # docs/language.md#names: C++ and Python spell them alike)
    ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\t": "\\t", "\r": "\\r", "\b": "\\b",
               "\f": "\\f"}

    def __init__(self, types: Mapping[str, str], trace: bool = False) -> None:
        self.types = types
        self.trace = trace       # colc sim: metamethods report their calls

    def type(self, name: str) -> str:
        return self.types[name]

    # ----- literals -------------------------------------------------------------

    def control_escape(self, code: int) -> str:
        """The escape of a control character without a short one."""
        raise NotImplementedError

    def string_literal(self, value: str) -> str:
        return '"' + value.translate(self._escapes()) + '"'

    def _escapes(self) -> dict[int, str]:
        """The str.translate table of string_literal (per writer class: the control
        escapes differ), built on first use: a Python loop over the characters took
        seconds for a literal of megabytes."""
        table = type(self).__dict__.get("_ESCAPE_TABLE")
        if table is None:
            table = {code: self.control_escape(code) for code in [*range(0x20), 0x7F]}
            table.update({ord(ch): text for ch, text in self.ESCAPES.items()})
            type(self)._ESCAPE_TABLE = table
        return table

    def int_literal(self, value: int) -> str:
        return str(value)

    def literal(self, const: ir.Const) -> str:
        if const.type == "boolean":
            return self.TRUE if const.value else self.FALSE
        if const.type == "string":
            assert isinstance(const.value, str)
            return self.string_literal(const.value)
        assert isinstance(const.value, int)
        return self.int_literal(const.value)

    # ----- expressions ----------------------------------------------------------

    def expr(self, e: ir.Expression) -> str:
        return self._expr(e)[0]

    def _expr(self, e: ir.Expression) -> tuple[str, int]:
        """(text, precedence) of an expression."""
        method = getattr(self, f"expr_{type(e).__name__}", None)
        if method is None:
            raise AssertionError(f"unknown IR expression {e!r}")
        return method(e)

    def expr_Const(self, e: ir.Const) -> tuple[str, int]:
        text = self.literal(e)
        return text, (self.UNARY if text.startswith("-") else self.ATOM)

    def expr_Default(self, e: ir.Default) -> tuple[str, int]:
        """A default value standing in for a metamethod the robot lacks; the
        simulator hears of it through `default_reported`."""
        if self.trace:
            return self.default_reported(e), self.ATOM
        return self.expr_Const(e)

    def default_reported(self, e: ir.Default) -> str:
        raise NotImplementedError

    def expr_Var(self, e: ir.Var) -> tuple[str, int]:
        return e.name, self.ATOM

    def expr_Call(self, e: ir.Call) -> tuple[str, int]:
        return f"{e.name}({', '.join(self.expr(a) for a in e.args)})", self.ATOM

    # ----- statements -----------------------------------------------------------

    def simple(self, st: ir.Statement) -> str:
        """A statement that can also stand in a for header (no terminator)."""
        method = getattr(self, f"simple_{type(st).__name__}", None)
        if method is None:
            raise AssertionError(f"not a simple statement: {st!r}")
        return method(st)

    def simple_Evaluate(self, st: ir.Evaluate) -> str:
        return self.expr(st.call)

    def block(self, body: list[ir.Statement], depth: int) -> list[str]:
        """The lines of the statements of a block, at `depth` levels."""
        lines: list[str] = []
        for st in body:
            self._statement(st, depth, lines)
        return lines

    def _statement(self, st: ir.Statement, depth: int, lines: list[str]) -> None:
        lines.extend(self.before_statement(st))
        method = getattr(self, f"statement_{type(st).__name__}", None)
        if method is not None:
            method(st, depth, lines)
        elif hasattr(self, f"simple_{type(st).__name__}"):
            lines.append(INDENT * depth + self.simple(st) + self.TERMINATOR)
            lines.extend(self.after_simple(st, INDENT * depth))
        else:
            raise AssertionError(f"unknown IR statement {st!r}")

    def before_statement(self, st: ir.Statement) -> list[str]:
        """Lines before a statement (C++: a #line directive)."""
        return []

    def after_simple(self, st: ir.Statement, pad: str) -> list[str]:
        """Lines after a simple statement (Python: the wrap-around of `x++`)."""
        return []

    def statement_Omitted(self, st: ir.Omitted, depth: int, lines: list[str]) -> None:
        # a call of a metamethod the robot lacks: nothing runs; the simulator is told
        if self.trace:
            lines.append(INDENT * depth + self.skipped_reported(st) + self.TERMINATOR)

    def skipped_reported(self, st: ir.Omitted) -> str:
        raise NotImplementedError

    def statement_Idle(self, st: ir.Idle, depth: int, lines: list[str]) -> None:
        lines.extend(INDENT * depth + line for line in self.idle())

    def idle(self) -> list[str]:
        """The lines of a loop body that only lets time pass (ir.Idle)."""
        raise NotImplementedError

    def statement_Break(self, st: ir.Break, depth: int, lines: list[str]) -> None:
        lines.append(INDENT * depth + "break" + self.TERMINATOR)

    def statement_Return(self, st: ir.Return, depth: int, lines: list[str]) -> None:
        value = "" if st.value is None else " " + self.expr(st.value)
        lines.append(INDENT * depth + "return" + value + self.TERMINATOR)

    def statement_If(self, st: ir.If, depth: int, lines: list[str]) -> None:
        """if / else if ... / else: an else holding only an if continues the chain."""
        pad = INDENT * depth
        lines.append(pad + self.if_header(self.expr(st.condition)))
        node = st
        while True:
            lines.extend(self.block(node.then, depth + 1))
            other = node.otherwise
            if other is not None and len(other) == 1 and isinstance(other[0], ir.If):
                node = other[0]
                lines.append(pad + self.else_if_header(self.expr(node.condition)))
                continue
            if other:
                lines.append(pad + self.else_header())
                lines.extend(self.block(other, depth + 1))
            lines.extend(pad + end for end in self.block_end())
            break

    def statement_While(self, st: ir.While, depth: int, lines: list[str]) -> None:
        pad = INDENT * depth
        lines.append(pad + self.while_header(self.expr(st.condition)))
        lines.extend(self.block(st.body, depth + 1))
        lines.extend(pad + end for end in self.block_end())

    def if_header(self, condition: str) -> str:
        raise NotImplementedError

    def else_if_header(self, condition: str) -> str:
        raise NotImplementedError

    def else_header(self) -> str:
        raise NotImplementedError

    def while_header(self, condition: str) -> str:
        raise NotImplementedError

    def block_end(self) -> list[str]:
        """The lines that close a block (none where indentation does)."""
        return []
