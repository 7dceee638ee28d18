"""Spelling IR in C++ (the Arduino target and any other C++ target).

Expressions get the fewest parentheses that keep the IR's tree (C++ shares
CommonLang's precedence table). Strings are Arduino `String`s: a concatenation or
comparison whose left side is a literal or an int starts with `String(...)`, since
`"a" + 1` in C++ is pointer arithmetic and `"a" == "b"` compares addresses.
"""

from __future__ import annotations

from commonlang.middle import ir
INDENT = "    "
_PRECEDENCE = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, ">": 4, "<=": 4, ">=": 4,
               "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_UNARY, _ATOM = 7, 8
# '/' and '%' whose divisor may be 0 or -1 call the template's checked helpers
_CHECKED = {"/": "colcDiv", "%": "colcMod"}


def string_literal(value: str) -> str:
    out = []
    for ch in value:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\{ord(ch):03o}")   # octal: never swallows the next character
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def int_literal(value: int) -> str:
    if value == -(2 ** 31):
        # (2147483648 alone does not fit; `-2147483647L - 1` would be 64 bits where a
        # long is, and take the arithmetic around it out of 32 bits with it)
        return "INT32_MIN"
    return str(value)


def literal(const: ir.Const) -> str:
    if const.type == "boolean":
        return "true" if const.value else "false"
    if const.type == "string":
        return string_literal(const.value)
    return int_literal(const.value)


def _updates(name, value) -> bool:
    """Whether `value` is `name OP e` for an int OP that C++ can spell `name OP= e`."""
    return isinstance(value, ir.Binary) and value.type == "int" and not value.line and \
        value.op in ("+", "-", "*", "/") and isinstance(value.left, ir.Var) and \
        value.left.name == name


class CppWriter:
    """Turns IR functions and statements into C++ lines."""

    def __init__(self, types, line_directive=None, trace=False):
        self.types = types
        # called with a source line number, returns a '#line' line or None
        self.line_directive = line_directive
        self.trace = trace       # colc sim: report calls on the trace channel

    def type(self, name):
        return self.types[name]

    # ----- expressions ------------------------------------------------------------

    def expr(self, e) -> str:
        return self._expr(e)[0]

    def _expr(self, e):
        """(text, precedence) of an expression."""
        if isinstance(e, ir.Default) and self.trace:
            return f'(colcTraceDefault(F("{e.metamethod}")), {literal(e)})', _ATOM
        if isinstance(e, ir.Const):
            text = literal(e)
            return text, (_UNARY if text.startswith("-") else _ATOM)
        if isinstance(e, ir.Var):
            return e.name, _ATOM
        if isinstance(e, ir.Call):
            return f"{e.name}({', '.join(self.expr(a) for a in e.args)})", _ATOM
        if isinstance(e, ir.ToString):
            return f"String({self.expr(e.operand)})", _ATOM
        if isinstance(e, ir.Wrap):
            return self._expr(e.operand)     # the sketch's ints wrap already (-fwrapv)
        if isinstance(e, ir.Binary) and e.line and e.op in _CHECKED:
            args = f"{self.expr(e.left)}, {self.expr(e.right)}, {e.line}"
            return f"{_CHECKED[e.op]}({args})", _ATOM
        if isinstance(e, ir.Unary):
            text, prec = self._expr(e.operand)
            if prec < _UNARY or (e.op == "-" and text.startswith("-")):
                text = f"({text})"
            return f"{e.op}{text}", _UNARY
        if isinstance(e, ir.Binary):
            return self._binary(e)
        raise AssertionError(f"unknown IR expression {e!r}")

    def _binary(self, e):
        level = _PRECEDENCE[e.op]
        strings = e.op in ("+", "==", "!=") and e.left.type == "string"
        if strings and isinstance(e.left, ir.Const):
            left = f"String({literal(e.left)})"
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

    def simple(self, st) -> str:
        """A statement that can also stand in a for header (no ';')."""
        if isinstance(st, ir.Declare):
            return f"{self.type(st.type)} {st.name} = {self.expr(st.init)}"
        if isinstance(st, ir.Assign):
            value = st.value
            if st.op == "+=" and isinstance(value, ir.ToString):
                value = value.operand
            if st.op == "+=" and st.type == "string" and isinstance(value, ir.Var) and \
                    value.name == st.name:
                # the core's String::concat reads its argument after moving its own
                # buffer: `s += s` reads freed memory (found by tests/differential)
                return f"{st.name} = {st.name} + {st.name}"
            if st.op == "=" and _updates(st.name, value):
                # x = x / 2 (lowered from x /= 2) reads better as written
                return f"{st.name} {value.op}= {self.expr(value.right)}"
            return f"{st.name} {st.op} {self.expr(value)}"
        if isinstance(st, ir.Increment):
            return f"{st.name}{'++' if st.delta > 0 else '--'}"
        if isinstance(st, ir.Evaluate):
            return self.expr(st.call)
        raise AssertionError(f"not a simple statement: {st!r}")

    def statements(self, body, depth) -> list:
        lines = []
        for st in body:
            self._statement(st, depth, lines)
        return lines

    def _statement(self, st, depth, lines):
        pad = INDENT * depth
        if self.line_directive is not None and getattr(st, "line", 0):
            directive = self.line_directive(st.line)
            if directive:
                lines.append(directive)
        if isinstance(st, (ir.Declare, ir.Assign, ir.Increment, ir.Evaluate)):
            lines.append(f"{pad}{self.simple(st)};")
        elif isinstance(st, ir.Omitted):
            if self.trace:
                lines.append(f'{pad}colcTraceSkipped(F("{st.metamethod}"));')
        elif isinstance(st, ir.Break):
            lines.append(f"{pad}break;")
        elif isinstance(st, ir.Return):
            lines.append(f"{pad}return;" if st.value is None else f"{pad}return {self.expr(st.value)};")
        elif isinstance(st, ir.If):
            lines.append(f"{pad}if ({self.expr(st.condition)}) {{")
            node = st
            while True:
                lines.extend(self.statements(node.then, depth + 1))
                other = node.otherwise
                if other is not None and len(other) == 1 and isinstance(other[0], ir.If):
                    node = other[0]
                    lines.append(f"{pad}}} else if ({self.expr(node.condition)}) {{")
                    continue
                if other is not None:
                    lines.append(f"{pad}}} else {{")
                    lines.extend(self.statements(other, depth + 1))
                lines.append(f"{pad}}}")
                break
        elif isinstance(st, ir.While):
            lines.append(f"{pad}while ({self.expr(st.condition)}) {{")
            lines.extend(self.statements(st.body, depth + 1))
            lines.append(f"{pad}}}")
        elif isinstance(st, ir.For):
            init = self.simple(st.init) if st.init is not None else ""
            cond = self.expr(st.condition) if st.condition is not None else ""
            step = self.simple(st.step) if st.step is not None else ""
            header = init + ";" + (f" {cond}" if cond else "") + ";" + (f" {step}" if step else "")
            lines.append(f"{pad}for ({header}) {{")
            lines.extend(self.statements(st.body, depth + 1))
            lines.append(f"{pad}}}")
        elif isinstance(st, ir.Block):
            lines.append(f"{pad}{{")
            lines.extend(self.statements(st.body, depth + 1))
            lines.append(f"{pad}}}")
        else:
            raise AssertionError(f"unknown IR statement {st!r}")

    # ----- declarations -------------------------------------------------------------

    def signature(self, name, return_type, params) -> str:
        args = ", ".join(f"{self.type(t)} {n}" for n, t in params)
        return f"{self.type(return_type)} {name}({args})"

    def metamethod_signature(self, impl) -> str:
        return self.signature(impl.name, impl.return_type, [(n, t) for t, n in impl.params])

    def constant(self, c) -> str:
        """A robot configuration <assign> as a C++ constant."""
        if c.type == "native":
            return f"#define {c.name} {c.value}"
        if c.type == "string":
            return f"const char *const {c.name} = {string_literal(c.value)};"
        value = ("true" if c.value else "false") if c.type == "boolean" else int_literal(c.value)
        return f"const {self.type(c.type)} {c.name} = {value};"

    def parameter(self, parameter, value) -> str:
        """A build parameter as a constant (value None: the type's default)."""
        if parameter.type == "string":
            return f"const char *const {parameter.name} = {string_literal(value or '')};"
        if parameter.type == "boolean":
            return f"const bool {parameter.name} = {'true' if value else 'false'};"
        return f"const {self.type('int')} {parameter.name} = {int_literal(value or 0)};"

    def trace_call(self, impl) -> str:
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

    def function(self, fn: ir.Function) -> str:
        lines = [f"{self.signature(fn.name, fn.return_type, fn.params)} {{"]
        lines.extend(self.statements(fn.body, 1))
        lines.append("}")
        return "\n".join(lines)
