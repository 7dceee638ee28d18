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
from commonlang.robots.model import Constant, MetamethodImpl, Parameter

_OR, _AND, _NOT, _COMPARE, _ADD, _MUL, _NEG, _ATOM = 1, 2, 3, 4, 5, 6, 7, 8
_BINARY = {"||": ("or", _OR), "&&": ("and", _AND),
           "==": ("==", _COMPARE), "!=": ("!=", _COMPARE), "<": ("<", _COMPARE),
           ">": (">", _COMPARE), "<=": ("<=", _COMPARE), ">=": (">=", _COMPARE),
           "+": ("+", _ADD), "-": ("-", _ADD), "*": ("*", _MUL)}
RUNTIME_FUNCTIONS = {"/": "_c_div", "%": "_c_mod"}


# the longest line a call statement takes before its arguments go on lines of their own
LINE_LIMIT = 120


class PythonWriter(Writer):
    """Turns IR functions and statements into Python lines."""

    UNARY, ATOM = _NEG, _ATOM
    TRUE, FALSE = "True", "False"

    def control_escape(self, code: int) -> str:
        return f"\\x{code:02x}"

    # ----- expressions ------------------------------------------------------------

    def default_reported(self, e: ir.Default) -> str:
        return f'_colc_default("{e.metamethod}", {self.literal(e)})'

    def expr_ToString(self, e: ir.ToString) -> tuple[str, int]:
        return f"str({self.expr(e.operand)})", _ATOM

    def expr_Wrap(self, e: ir.Wrap) -> tuple[str, int]:
        return f"_wrap({self.expr(e.operand)})", _ATOM

    def expr_Unary(self, e: ir.Unary) -> tuple[str, int]:
        text, prec = self._expr(e.operand)
        if e.op == "!":
            return (f"not {text}" if prec >= _NOT else f"not ({text})"), _NOT
        if prec < _NEG or text.startswith("-"):
            text = f"({text})"
        return f"-{text}", _NEG

    def expr_Binary(self, e: ir.Binary) -> tuple[str, int]:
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

    def simple_Declare(self, st: ir.Declare) -> str:
        return f"{st.name} = {self.expr(st.init)}"

    def simple_Assign(self, st: ir.Assign) -> str:
        return f"{st.name} {st.op} {self.expr(st.value)}"

    def simple_Increment(self, st: ir.Increment) -> str:
        return f"{st.name} {'+=' if st.delta > 0 else '-='} 1"

    def idle(self) -> list[str]:
        # a sleep, not `pass`: loop() is called again at once, and a busy loop would
        # hold the brick's processor (and colc sim's virtual clock, which moves only
        # when the program waits); imported here, where no script name can shadow it
        return ["# the script has no loop(): after its setup the robot idles "
                "(docs/language.md#loop-and-setup)",
                "import time", "time.sleep(0.1)"]

    def block(self, body: list[ir.Statement], depth: int) -> list[str]:
        """The lines of an indented block; `pass` when it would be empty."""
        return super().block(body, depth) or [INDENT * depth + "pass"]

    def after_simple(self, st: ir.Statement, pad: str) -> list[str]:
        wraps = isinstance(st, (ir.Increment, ir.Assign)) and st.wraps
        return self._wrap_check(st, pad) if wraps else []

    def statement_Evaluate(self, st: ir.Evaluate, depth: int, lines: list[str]) -> None:
        # a call too long for one line (a team's hand-over texts with long robot names)
        # puts each argument on a line of its own, as a person would
        pad = INDENT * depth
        text = pad + self.expr(st.call)
        if len(text) <= LINE_LIMIT or not st.call.args:
            lines.append(text)
            return
        lines.append(f"{pad}{st.call.name}(")
        arguments = [self.expr(argument) for argument in st.call.args]
        lines.extend(f"{pad}{INDENT}{argument}," for argument in arguments[:-1])
        lines.append(f"{pad}{INDENT}{arguments[-1]})")

    def skipped_reported(self, st: ir.Omitted) -> str:
        return f'_colc_skipped("{st.metamethod}")'

    def if_header(self, condition: str) -> str:
        return f"if {condition}:"

    def else_if_header(self, condition: str) -> str:
        return f"elif {condition}:"

    def else_header(self) -> str:
        return "else:"

    def while_header(self, condition: str) -> str:
        return f"while {condition}:"

    def statement_For(self, st: ir.For, depth: int, lines: list[str]) -> None:
        # for (init; cond; step) body  ==  init; while cond: body; step
        # (CommonLang has no 'continue', so the step always runs)
        pad = INDENT * depth
        if st.init is not None:
            lines.append(pad + self.simple(st.init))
        cond = self.expr(st.condition) if st.condition is not None else "True"
        lines.append(f"{pad}while {cond}:")
        body: list[str] = []
        for inner in st.body:
            self._statement(inner, depth + 1, body)
        if st.step is not None:
            self._statement(st.step, depth + 1, body)
        lines.extend(body or [INDENT * (depth + 1) + "pass"])

    def statement_Block(self, st: ir.Block, depth: int, lines: list[str]) -> None:
        # Python has no block scope; lowering already made local names unique
        for inner in st.body:
            self._statement(inner, depth, lines)

    def _wrap_check(self, st: ir.Statement, pad: str) -> list[str]:
        """After `x++` or `x += 5`: the one bound the update can cross, and back into
        32 bits (two's complement) if it did."""
        assert isinstance(st, (ir.Increment, ir.Assign))     # (the statements that wrap)
        if isinstance(st, ir.Increment):
            up = st.delta > 0
            fix = f"{st.name} = {'-0x80000000' if up else '0x7FFFFFFF'}"
        else:
            # a `+=`/`-=` wraps only by a constant (lowering marks no other)
            assert isinstance(st.value, ir.Const) and isinstance(st.value.value, int)
            up = (st.value.value >= 0) == (st.op == "+=")
            fix = f"{st.name} {'-=' if up else '+='} 0x100000000"
        test = f"{st.name} > 0x7FFFFFFF" if up else f"{st.name} < -0x80000000"
        return [f"{pad}if {test}:", f"{pad}{INDENT}{fix}"]

    # ----- declarations -------------------------------------------------------------

    def constant(self, c: Constant) -> str:
        """A robot configuration <assign> as a module constant."""
        if c.type == "native":
            return f"{c.name} = {c.value}"
        return f"{c.name} = {self.literal(ir.Const(c.type, c.value))}"

    def parameter(self, parameter: Parameter, value: int | bool | str | None) -> str:
        """A build parameter, read from COLC_<NAME> at run time, else the build value."""
        env = f"COLC_{parameter.name}"
        if parameter.type == "int":
            return f'{parameter.name} = int(os.environ.get("{env}", "{value or 0}"))'
        if parameter.type == "boolean":
            default = "true" if value else "false"
            return (f'{parameter.name} = os.environ.get("{env}", "{default}").lower() in '
                    f'("1", "true", "yes")')
        return (f'{parameter.name} = os.environ.get("{env}", '
                f'{self.string_literal(str(value or ""))})')

    def trace_call(self, impl: MetamethodImpl) -> str:
        """A line that reports a metamethod call with its argument values to the
        simulator, which runs the program with `_colc_trace` defined
        (commonlang/platforms/ev3dev/runner.py): no printed text, so nothing the program prints can
        pass for a call."""
        args = "".join(f", {name}" for _, name in impl.params)
        return f'{INDENT}_colc_trace("{impl.name}"{args})'

    def function(self, fn: ir.Function, prologue: str | None = None) -> str:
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
