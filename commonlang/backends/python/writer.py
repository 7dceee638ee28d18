"""Spelling IR in Python (3.5-compatible: the EV3 brick's interpreter).

Python's precedence differs from CommonLang's: `not` binds looser than
comparisons, and comparisons chain (`a < b == c` means `a < b and b == c`), so a
comparison inside a comparison is always parenthesised. Integer `/` and `%` use
C semantics through the runtime helpers `_c_div` / `_c_mod` (see the template),
since Python's `//` and `%` round toward minus infinity.
"""

from __future__ import annotations

from commonlang.middle import ir
INDENT = "    "
_OR, _AND, _NOT, _COMPARE, _ADD, _MUL, _NEG, _ATOM = 1, 2, 3, 4, 5, 6, 7, 8
_BINARY = {"||": ("or", _OR), "&&": ("and", _AND),
           "==": ("==", _COMPARE), "!=": ("!=", _COMPARE), "<": ("<", _COMPARE),
           ">": (">", _COMPARE), "<=": ("<=", _COMPARE), ">=": (">=", _COMPARE),
           "+": ("+", _ADD), "-": ("-", _ADD), "*": ("*", _MUL)}
RUNTIME_FUNCTIONS = {"/": "_c_div", "%": "_c_mod"}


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
            out.append(f"\\x{ord(ch):02x}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def literal(const: ir.Const) -> str:
    if const.type == "boolean":
        return "True" if const.value else "False"
    if const.type == "string":
        return string_literal(const.value)
    return str(const.value)


class PythonWriter:
    """Turns IR functions and statements into Python lines."""

    def __init__(self, trace=False):
        self.trace = trace       # colc sim: report calls to the runner's _colc_* hooks

    # ----- expressions ------------------------------------------------------------

    def expr(self, e) -> str:
        return self._expr(e)[0]

    def _expr(self, e):
        if isinstance(e, ir.Default) and self.trace:
            return f'_colc_default("{e.metamethod}", {literal(e)})', _ATOM
        if isinstance(e, ir.Const):
            text = literal(e)
            return text, (_NEG if text.startswith("-") else _ATOM)
        if isinstance(e, ir.Var):
            return e.name, _ATOM
        if isinstance(e, ir.Call):
            return f"{e.name}({', '.join(self.expr(a) for a in e.args)})", _ATOM
        if isinstance(e, ir.ToString):
            return f"str({self.expr(e.operand)})", _ATOM
        if isinstance(e, ir.Wrap):
            return f"_wrap({self.expr(e.operand)})", _ATOM
        if isinstance(e, ir.Unary):
            if e.op == "!":
                text, prec = self._expr(e.operand)
                return (f"not {text}" if prec >= _NOT else f"not ({text})"), _NOT
            text, prec = self._expr(e.operand)
            if prec < _NEG or text.startswith("-"):
                text = f"({text})"
            return f"-{text}", _NEG
        if isinstance(e, ir.Binary):
            if e.op in RUNTIME_FUNCTIONS:
                args = f"{self.expr(e.left)}, {self.expr(e.right)}"
                if e.line:
                    args += f", {e.line}"     # reported if the divisor is 0
                return f"{RUNTIME_FUNCTIONS[e.op]}({args})", _ATOM
            spelling, level = _BINARY[e.op]
            left, lp = self._expr(e.left)
            right, rp = self._expr(e.right)
            if lp < level or (level == _COMPARE and lp == _COMPARE):
                left = f"({left})"
            if rp <= level:
                right = f"({right})"
            return f"{left} {spelling} {right}", level
        raise AssertionError(f"unknown IR expression {e!r}")

    # ----- statements ------------------------------------------------------------

    def simple(self, st) -> str:
        if isinstance(st, ir.Declare):
            return f"{st.name} = {self.expr(st.init)}"
        if isinstance(st, ir.Assign):
            return f"{st.name} {st.op} {self.expr(st.value)}"
        if isinstance(st, ir.Increment):
            return f"{st.name} {'+=' if st.delta > 0 else '-='} 1"
        if isinstance(st, ir.Evaluate):
            return self.expr(st.call)
        raise AssertionError(f"not a simple statement: {st!r}")

    def suite(self, body, depth) -> list:
        """The lines of an indented block; `pass` when it would be empty."""
        lines = []
        for st in body:
            self._statement(st, depth, lines)
        return lines or [INDENT * depth + "pass"]

    def _statement(self, st, depth, lines):
        pad = INDENT * depth
        if isinstance(st, (ir.Declare, ir.Assign, ir.Increment, ir.Evaluate)):
            lines.append(pad + self.simple(st))
            if getattr(st, "wraps", False):
                lines.extend(self._wrap_check(st, pad))
        elif isinstance(st, ir.Omitted):
            if self.trace:
                lines.append(f'{pad}_colc_skipped("{st.metamethod}")')
        elif isinstance(st, ir.Break):
            lines.append(pad + "break")
        elif isinstance(st, ir.Return):
            lines.append(pad + "return" if st.value is None else f"{pad}return {self.expr(st.value)}")
        elif isinstance(st, ir.If):
            lines.append(f"{pad}if {self.expr(st.condition)}:")
            node = st
            while True:
                lines.extend(self.suite(node.then, depth + 1))
                other = node.otherwise
                if other is not None and len(other) == 1 and isinstance(other[0], ir.If):
                    node = other[0]
                    lines.append(f"{pad}elif {self.expr(node.condition)}:")
                    continue
                if other:
                    lines.append(f"{pad}else:")
                    lines.extend(self.suite(other, depth + 1))
                break
        elif isinstance(st, ir.While):
            lines.append(f"{pad}while {self.expr(st.condition)}:")
            lines.extend(self.suite(st.body, depth + 1))
        elif isinstance(st, ir.For):
            # for (init; cond; step) body  ==  init; while cond: body; step
            # (CommonLang has no 'continue', so the step always runs)
            if st.init is not None:
                lines.append(pad + self.simple(st.init))
            cond = self.expr(st.condition) if st.condition is not None else "True"
            lines.append(f"{pad}while {cond}:")
            body = []
            for inner in st.body:
                self._statement(inner, depth + 1, body)
            if st.step is not None:
                self._statement(st.step, depth + 1, body)
            lines.extend(body or [INDENT * (depth + 1) + "pass"])
        elif isinstance(st, ir.Block):
            # Python has no block scope; lowering already made local names unique
            for inner in st.body:
                self._statement(inner, depth, lines)
        else:
            raise AssertionError(f"unknown IR statement {st!r}")

    def _wrap_check(self, st, pad) -> list:
        """After `x++` or `x += 5`: the one bound the update can cross, and back into
        32 bits (two's complement) if it did."""
        if isinstance(st, ir.Increment):
            up = st.delta > 0
            fix = f"{st.name} = {'-0x80000000' if up else '0x7FFFFFFF'}"
        else:
            up = (st.value.value >= 0) == (st.op == "+=")
            fix = f"{st.name} {'-=' if up else '+='} 0x100000000"
        test = f"{st.name} > 0x7FFFFFFF" if up else f"{st.name} < -0x80000000"
        return [f"{pad}if {test}:", f"{pad}{INDENT}{fix}"]

    # ----- declarations -------------------------------------------------------------

    def constant(self, c) -> str:
        """A robot configuration <assign> as a module constant."""
        if c.type == "native":
            return f"{c.name} = {c.value}"
        return f"{c.name} = {literal(ir.Const(c.type, c.value))}"

    def parameter(self, parameter, value) -> str:
        """A build parameter, read from COLC_<NAME> at run time, else the build value."""
        env = f"COLC_{parameter.name}"
        if parameter.type == "int":
            return f'{parameter.name} = int(os.environ.get("{env}", "{value or 0}"))'
        if parameter.type == "boolean":
            default = "true" if value else "false"
            return (f'{parameter.name} = os.environ.get("{env}", "{default}").lower() in '
                    f'("1", "true", "yes")')
        return f'{parameter.name} = os.environ.get("{env}", {string_literal(value or "")})'

    def trace_call(self, impl) -> str:
        """A line that reports a metamethod call with its argument values to the
        simulator, which runs the program with `_colc_trace` defined
        (sim/ev3_runner.py): no printed text, so nothing the program prints can
        pass for a call."""
        args = "".join(f", {name}" for _, name in impl.params)
        return f'{INDENT}_colc_trace("{impl.name}"{args})'

    def function(self, fn: ir.Function, prologue=None) -> str:
        """A def; `prologue` is native code (already indented) run before the body."""
        lines = [f"def {fn.name}({', '.join(n for n, _ in fn.params)}):"]
        if fn.globals_written:
            lines.append(f"{INDENT}global {', '.join(fn.globals_written)}")
        if prologue:
            lines.extend(prologue)
        body = self.suite(fn.body, 1)
        if prologue and body == [INDENT + "pass"]:
            body = []
        lines.extend(body)
        return "\n".join(lines)
