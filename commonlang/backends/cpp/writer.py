"""Spelling IR in C++ (the Arduino target and any other C++ target).

Expressions get the fewest parentheses that keep the IR's tree (C++ shares
CommonLang's precedence table). Strings are Arduino `String`s: a concatenation or
comparison whose left side is a literal or an int starts with `String(...)`, since
`"a" + 1` in C++ is pointer arithmetic and `"a" == "b"` compares addresses.
"""

from __future__ import annotations

import dataclasses
from typing import TypeGuard

from commonlang.backends.cpp import goal_runtime
from commonlang.backends.cpp.printable import printing_body
from commonlang.backends.cpp.texts import form_of, made_parts, made_pieces, made_size
from commonlang.backends.writer import INDENT, Writer
from commonlang.middle import ir
from commonlang.robots.model import Constant, MetamethodImpl, NativeCode, Parameter

_PRECEDENCE = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, ">": 4, "<=": 4, ">=": 4,
               "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_UNARY, _ATOM = 7, 8
# '/' and '%' whose divisor may be 0 or -1 call the template's checked helpers
_CHECKED = {"/": "colcDiv", "%": "colcMod"}


def _updates(value: ir.Expression, name: str) -> TypeGuard[ir.Binary]:
    """Whether `value` is `name OP e` for an int OP that C++ can spell `name OP= e`."""
    return isinstance(value, ir.Binary) and value.type == "int" and not value.line and \
        value.op in ("+", "-", "*", "/") and isinstance(value.left, ir.Var) and \
        value.left.name == name


class CppWriter(Writer):
    """Turns IR functions and statements into C++ lines."""

    UNARY, ATOM = _UNARY, _ATOM
    TERMINATOR = ";"

    def __init__(self, types, line_directive=None, trace=False, printable=None,
                 not_code=r"(?!)", texts=None):
        super().__init__(types, trace)
        # what of native code is comments and literals (CppBackend.not_code)
        self.not_code = not_code
        # called with a source line number, returns a '#line' line or None
        self.line_directive = line_directive
        # metamethod -> indexes of the string parameters it takes as Printable
        # (printable.py): the template adds the join helpers when there are any
        self.printable = printable or {}
        # metamethod -> indexes of the string parameters it takes as C text (texts.py)
        self.texts = texts or {}
        # metamethod -> indexes of the String parameters it takes by const reference
        # (a traced build's printable parameters: only printed, never changed)
        self.by_reference = {}
        # the goal tables and search come with the first goal member written
        self.goal_runtime_written = False
        # script ints kept in a byte (narrow.py): name -> C++ type
        self.narrow: dict[str, str] = {}
        # literal texts passed at two places or more -> their flash array's name
        # (flash_pool.py): declared once by the template, named at each place
        self.flash_names: dict[str, str] = {}
        # (metamethod, parameter index) -> the forms its texts are passed as
        # (texts.form_parameters): set for a build that makes its texts
        self.forms: dict[tuple[str, int], list[tuple[str, ...]]] = {}
        # (metamethod, parameter index) whose made texts go as their pieces, a
        # ColcMade (texts.made_parameters): set for a build that makes its texts
        self.as_pieces: set[tuple[str, int]] = set()
        # (array, COLC_FORMS_ macro, characters) of each forms table (texts.form_tables)
        self.form_tables: list[tuple[str, str, str]] = []

    def flash_text(self, text: str) -> str:
        """A literal text as a `const __FlashStringHelper *`: its shared flash array
        when it has one, otherwise its own `F`."""
        name = self.flash_names.get(text)
        if name is not None:
            return name
        return f"F({self.string_literal(text)})"

    def control_escape(self, code: int) -> str:
        return f"\\{code:03o}"   # octal: never swallows the next character

    def int_literal(self, value: int) -> str:
        if value == -(2 ** 31):
            # (2147483648 alone does not fit; `-2147483647L - 1` would be 64 bits where a
            # long is, and take the arithmetic around it out of 32 bits with it)
            return "INT32_MIN"
        return str(value)

    # ----- expressions ------------------------------------------------------------

    def default_reported(self, e: ir.Default) -> str:
        return f'(colcTraceDefault(F("{e.metamethod}")), {self.literal(e)})'

    def expr_Call(self, e: ir.Call) -> tuple[str, int]:
        joined = self.printable.get(e.name, ()) if e.meta else ()
        texts = self.texts.get(e.name, ()) if e.meta else ()
        if not joined and not texts:
            return super().expr_Call(e)
        args = [self.printable_text(a) if i in joined else
                self.form_text(a, self.forms[(e.name, i)]) if (e.name, i) in self.forms else
                self.c_text(a, (e.name, i) in self.as_pieces) if i in texts else self.expr(a)
                for i, a in enumerate(e.args)]
        return f"{e.name}({', '.join(args)})", _ATOM

    def c_text(self, e: ir.Expression, as_pieces: bool = False) -> str:
        """A string argument as C text (texts.py): a literal's characters in flash, a
        computed string's characters in RAM (its String lives until the call returns);
        `as_pieces`: a text of a literal, an int and a literal as those pieces."""
        if isinstance(e, ir.Const) and e.type == "string" and not isinstance(e, ir.Default):
            return self.flash_text(str(e.value))
        if isinstance(e, ir.Default):
            return 'F("")'
        parts = made_parts(e) if as_pieces and not self.trace else None
        if parts is not None:
            before, hole, after = parts
            # (no text after the int is a null pointer; one before it is always given)
            return (f"colcMade({self.flash_text(before)}, "
                    f"{self.expr(hole)}, {self.flash_text(after) if after else 0})")
        made = self.made_text(e)
        if made is not None:
            return made
        text, prec = self._expr(e)
        if prec < _ATOM:
            text = f"({text})"
        return f"{text}.c_str()"

    def form_text(self, e: ir.Expression, forms: list[tuple[str, ...]]) -> str:
        """A string argument as its form's number and its int (texts.form_parameters)."""
        number, hole = form_of(e, forms)
        return f"colcForm({number}, {self.expr(hole) if hole is not None else 0})"

    def made_text(self, e: ir.Expression) -> str | None:
        """A concatenation of literals and ints passed as C text, made in a buffer on
        the caller's stack (ColcText, texts.made_pieces), or None for another text.
        A traced build passes a String (the trace reads the text as the String it
        has been)."""
        pieces = None if self.trace else made_pieces(e)
        if pieces is None:
            return None
        if len(pieces) == 1 and isinstance(pieces[0], str):
            return self.flash_text(pieces[0])
        made = ", ".join(self.flash_text(p) if isinstance(p, str) else self.expr(p)
                         for p in pieces if p != "")
        return f"ColcText<{made_size(pieces)}>({made}).c_str()"

    def printable_text(self, e: ir.Expression) -> str:
        """A string argument as its pieces, printed in turn: literals stay in flash,
        numbers are printed as numbers, and no String is built (printable.py)."""
        pieces = []

        def collect(node):
            if isinstance(node, ir.Binary) and node.op == "+" and node.type == "string":
                collect(node.left)
                collect(node.right)
            elif isinstance(node, ir.ToString):
                pieces.append(self.expr(node.operand))
            elif isinstance(node, ir.Const) and node.type == "string" and \
                    not isinstance(node, ir.Default):
                if node.value or not pieces:
                    pieces.append(self.flash_text(node.value))
            else:
                pieces.append(self.expr(node))

        collect(e)
        text = pieces[-1]
        for piece in reversed(pieces[:-1]):
            text = f"colcJoin({piece}, {text})"
        return text

    def expr_ToString(self, e: ir.ToString) -> tuple[str, int]:
        return f"String({self.expr(e.operand)})", _ATOM

    def expr_Wrap(self, e: ir.Wrap) -> tuple[str, int]:
        return self._expr(e.operand)     # the sketch's ints wrap already (-fwrapv)

    def expr_Unary(self, e: ir.Unary) -> tuple[str, int]:
        text, prec = self._expr(e.operand)
        if prec < _UNARY or (e.op == "-" and text.startswith("-")):
            text = f"({text})"
        return f"{e.op}{text}", _UNARY

    def expr_Binary(self, e: ir.Binary) -> tuple[str, int]:
        if e.line and e.op in _CHECKED:
            args = f"{self.expr(e.left)}, {self.expr(e.right)}, {e.line}"
            return f"{_CHECKED[e.op]}({args})", _ATOM
        level = _PRECEDENCE[e.op]
        strings = e.op in ("+", "==", "!=") and e.left.type == "string"
        if strings and isinstance(e.left, ir.Const):
            left = f"String({self.literal(e.left)})"
        else:
            left, lp = self._expr(e.left)
            if lp < level:
                left = f"({left})"
        right_node = e.right
        if e.op == "+" and isinstance(right_node, ir.ToString):
            # String + long appends the number's digits; no conversion needed
            right_node = right_node.operand
        right, rp = self._expr(right_node)
        if rp <= level:
            right = f"({right})"
        return f"{left} {e.op} {right}", level

    # ----- statements ------------------------------------------------------------

    def simple_Declare(self, st: ir.Declare) -> str:
        kind = self.narrow.get(st.name) or self.type(st.type)
        return f"{kind} {st.name} = {self.expr(st.init)}"

    def simple_Assign(self, st: ir.Assign) -> str:
        value = st.value
        if st.op == "+=" and isinstance(value, ir.ToString):
            value = value.operand
        if st.op == "+=" and st.type == "string" and isinstance(value, ir.Var) and \
                value.name == st.name:
            # the core's String::concat reads its argument after moving its own
            # buffer: `s += s` reads freed memory (found by tests/differential)
            return f"{st.name} = {st.name} + {st.name}"
        if st.op == "=" and _updates(value, st.name):
            # x = x / 2 (lowered from x /= 2) reads better as written
            return f"{st.name} {value.op}= {self.expr(value.right)}"
        return f"{st.name} {st.op} {self.expr(value)}"

    def simple_Increment(self, st: ir.Increment) -> str:
        return f"{st.name}{'++' if st.delta > 0 else '--'}"

    def before_statement(self, st: ir.Statement) -> list[str]:
        if self.line_directive is not None and st.line:
            directive = self.line_directive(st.line)
            if directive:
                return [directive]
        return []

    def skipped_reported(self, st: ir.Omitted) -> str:
        return f'colcTraceSkipped(F("{st.metamethod}"))'

    def if_header(self, condition: str) -> str:
        return f"if ({condition}) {{"

    def else_if_header(self, condition: str) -> str:
        return f"}} else if ({condition}) {{"

    def else_header(self) -> str:
        return "} else {"

    def while_header(self, condition: str) -> str:
        return f"while ({condition}) {{"

    def block_end(self) -> list[str]:
        return ["}"]

    def statement_For(self, st: ir.For, depth: int, lines: list[str]) -> None:
        pad = INDENT * depth
        init = self.simple(st.init) if st.init is not None else ""
        cond = self.expr(st.condition) if st.condition is not None else ""
        step = self.simple(st.step) if st.step is not None else ""
        header = init + ";" + (f" {cond}" if cond else "") + ";" + (f" {step}" if step else "")
        lines.append(f"{pad}for ({header}) {{")
        lines.extend(self.block(st.body, depth + 1))
        lines.append(f"{pad}}}")

    def statement_Block(self, st: ir.Block, depth: int, lines: list[str]) -> None:
        pad = INDENT * depth
        lines.append(f"{pad}{{")
        lines.extend(self.block(st.body, depth + 1))
        lines.append(f"{pad}}}")

    # ----- declarations -------------------------------------------------------------

    def signature(self, name: str, return_type: str, params: list[tuple[str, str]]) -> str:
        args = ", ".join(f"{self.type(t)} {n}" for n, t in params)
        return f"{self.type(return_type)} {name}({args})"

    def metamethod_signature(self, impl: MetamethodImpl) -> str:
        """A metamethod's C++ signature; one that only prints a string parameter is a
        template over its type (a piece or a ColcJoin of pieces: printable.py)."""
        joined = self.printable.get(impl.name, ())
        texts = self.texts.get(impl.name, ())
        by_reference = self.by_reference.get(impl.name, ())
        args = ", ".join(f"const ColcText{i} &{n}" if i in joined else
                         f"ColcText{i} {n}" if i in texts else
                         f"const {self.type(t)} &{n}" if i in by_reference else
                         f"{self.type(t)} {n}"
                         for i, (t, n) in enumerate(impl.params))
        signature = f"{self.type(impl.return_type)} {impl.name}({args})"
        if not joined and not texts:
            return signature
        types = ", ".join(f"typename ColcText{i}" for i in sorted(set(joined) | set(texts)))
        return f"template <{types}>\n{signature}"

    def metamethod_body(self, impl: MetamethodImpl) -> NativeCode:
        """A metamethod's native body, its prints of printable parameters written as
        colcPrint()/colcPrintln() (printable.py)."""
        joined = self.printable.get(impl.name, ())
        if not joined:
            return impl.body
        names = [impl.params[i][1] for i in sorted(joined)]
        return dataclasses.replace(impl.body, text=printing_body(impl.body.text, names,
                                                                 self.not_code))

    def constant(self, c: Constant) -> str:
        """A robot configuration <assign> as a C++ constant."""
        if c.type == "native":
            return f"#define {c.name} {c.value}"
        if c.type == "string":
            return f"const char *const {c.name} = {self.string_literal(str(c.value))};"
        if c.type == "boolean":
            value = "true" if c.value else "false"
        else:
            value = self.int_literal(int(c.value))
        return f"const {self.type(c.type)} {c.name} = {value};"

    def parameter(self, parameter: Parameter, value: int | bool | str | None) -> str:
        """A build parameter as a constant (value None: the type's default)."""
        if parameter.type == "string":
            return (f"const char *const {parameter.name} = "
                    f"{self.string_literal(str(value or ''))};")
        if parameter.type == "boolean":
            return f"const bool {parameter.name} = {'true' if value else 'false'};"
        return f"const {self.type('int')} {parameter.name} = {self.int_literal(int(value or 0))};"

    def trace_call(self, impl: MetamethodImpl) -> str:
        """Lines that report a metamethod call on the trace channel (for `colc sim`):
        `M<Name>`, then a space and each argument in binary, then a newline
        (sim/trace.py reads it)."""
        pad = INDENT
        lines = [f'{pad}colcTrace.print(F("M{impl.name}"));']
        spell = {"boolean": "flag", "string": "text"}
        for kind, name in impl.params:
            lines.append(f"{pad}colcTrace.write(' ');")
            lines.append(f"{pad}colcTrace.{spell.get(kind, 'number')}({name});")
        lines.append(f"{pad}colcTrace.write('\\n');")
        return "\n".join(lines)

    def idle(self) -> list[str]:
        # the Arduino core calls loop() again and again: an empty one idles
        return ["// the script has no loop(): after its setup the robot idles "
                "(docs/language.md#loop-and-setup)"]

    def function(self, fn: ir.Function) -> str:
        if isinstance(fn, ir.GoalRuntime):
            first, self.goal_runtime_written = not self.goal_runtime_written, True
            return goal_runtime.function_text(fn, first, self.trace)
        lines = [f"{self.signature(fn.name, fn.return_type, fn.params)} {{"]
        lines.extend(self.block(fn.body, 1))
        lines.append("}")
        return "\n".join(lines)
