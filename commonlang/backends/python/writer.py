"""Spelling IR in Python (3.5-compatible: the EV3 brick's interpreter).

Python's precedence differs from CommonLang's: `not` binds looser than
comparisons, and comparisons chain (`a < b == c` means `a < b and b == c`), so a
comparison inside a comparison is always parenthesised. Integer `/` and `%` use
C semantics through the runtime helpers `_c_div` / `_c_mod` (see the template),
since Python's `//` and `%` round toward minus infinity.
"""

from __future__ import annotations

from commonlang.backends.python import goal_runtime
from commonlang.backends.writer import INDENT, Writer
from commonlang.middle import ir

_OR, _AND, _NOT, _COMPARE, _ADD, _MUL, _NEG, _ATOM = 1, 2, 3, 4, 5, 6, 7, 8
_BINARY = {"||": ("or", _OR), "&&": ("and", _AND),
           "==": ("==", _COMPARE), "!=": ("!=", _COMPARE), "<": ("<", _COMPARE),
           ">": (">", _COMPARE), "<=": ("<=", _COMPARE), ">=": (">=", _COMPARE),
           "+": ("+", _ADD), "-": ("-", _ADD), "*": ("*", _MUL)}
RUNTIME_FUNCTIONS = {"/": "_c_div", "%": "_c_mod"}


class PythonWriter(Writer):
    """Turns IR functions and statements into Python lines."""

    UNARY, ATOM = _NEG, _ATOM
    TRUE, FALSE = "True", "False"

    def control_escape(self, code):
        return f"\\x{code:02x}"

    # ----- expressions ------------------------------------------------------------

    def default_reported(self, e):
        return f'_colc_default("{e.metamethod}", {self.literal(e)})'

    def expr_ToString(self, e):
        return f"str({self.expr(e.operand)})", _ATOM

    def expr_Wrap(self, e):
        return f"_wrap({self.expr(e.operand)})", _ATOM

    def expr_Unary(self, e):
        text, prec = self._expr(e.operand)
        if e.op == "!":
            return (f"not {text}" if prec >= _NOT else f"not ({text})"), _NOT
        if prec < _NEG or text.startswith("-"):
            text = f"({text})"
        return f"-{text}", _NEG

    def expr_Binary(self, e):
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

    # ----- statements ------------------------------------------------------------

    def simple_Declare(self, st):
        return f"{st.name} = {self.expr(st.init)}"

    def simple_Assign(self, st):
        return f"{st.name} {st.op} {self.expr(st.value)}"

    def simple_Increment(self, st):
        return f"{st.name} {'+=' if st.delta > 0 else '-='} 1"

    def idle(self):
        # a sleep, not `pass`: loop() is called again at once, and a busy loop would
        # hold the brick's processor (and colc sim's virtual clock, which moves only
        # when the program waits); imported here, where no script name can shadow it
        return ["# the script has no loop(): after its setup the robot idles "
                "(docs/language.md#loop-and-setup)",
                "import time", "time.sleep(0.1)"]

    def block(self, body, depth) -> list:
        """The lines of an indented block; `pass` when it would be empty."""
        return super().block(body, depth) or [INDENT * depth + "pass"]

    def after_simple(self, st, pad):
        return self._wrap_check(st, pad) if getattr(st, "wraps", False) else []

    def skipped_reported(self, st):
        return f'_colc_skipped("{st.metamethod}")'

    def if_header(self, condition):
        return f"if {condition}:"

    def else_if_header(self, condition):
        return f"elif {condition}:"

    def else_header(self):
        return "else:"

    def while_header(self, condition):
        return f"while {condition}:"

    def statement_For(self, st, depth, lines):
        # for (init; cond; step) body  ==  init; while cond: body; step
        # (CommonLang has no 'continue', so the step always runs)
        pad = INDENT * depth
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

    def statement_Block(self, st, depth, lines):
        # Python has no block scope; lowering already made local names unique
        for inner in st.body:
            self._statement(inner, depth, lines)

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
        return f"{c.name} = {self.literal(ir.Const(c.type, c.value))}"

    def parameter(self, parameter, value) -> str:
        """A build parameter, read from COLC_<NAME> at run time, else the build value."""
        env = f"COLC_{parameter.name}"
        if parameter.type == "int":
            return f'{parameter.name} = int(os.environ.get("{env}", "{value or 0}"))'
        if parameter.type == "boolean":
            default = "true" if value else "false"
            return (f'{parameter.name} = os.environ.get("{env}", "{default}").lower() in '
                    f'("1", "true", "yes")')
        return f'{parameter.name} = os.environ.get("{env}", {self.string_literal(value or "")})'

    def trace_call(self, impl) -> str:
        """A line that reports a metamethod call with its argument values to the
        simulator, which runs the program with `_colc_trace` defined
        (commonlang/platforms/ev3dev/runner.py): no printed text, so nothing the program prints can
        pass for a call."""
        args = "".join(f", {name}" for _, name in impl.params)
        return f'{INDENT}_colc_trace("{impl.name}"{args})'

    def function(self, fn: ir.Function, prologue=None) -> str:
        """A def; `prologue` is native code (already indented) run before the body."""
        if isinstance(fn, ir.GoalRuntime):
            first = not getattr(self, "goal_runtime_written", False)
            self.goal_runtime_written = True
            return goal_runtime.function_text(fn, first, self.trace)
        lines = [f"def {fn.name}({', '.join(n for n, _ in fn.params)}):"]
        if fn.globals_written:
            # one `global` statement per line of at most about 100 characters, so a
            # function that writes many globals stays within a linter's line length
            line = ""
            for name in fn.globals_written:
                if line and len(line) + len(name) + 2 > 100:
                    lines.append(line)
                    line = ""
                line = f"{line}, {name}" if line else f"{INDENT}global {name}"
            lines.append(line)
        if prologue:
            lines.extend(prologue)
        body = self.block(fn.body, 1)
        if prologue and body == [INDENT + "pass"]:
            body = []
        lines.extend(body)
        return "\n".join(lines)
