"""The reference model: a generated program run straight from its tree with the
semantics docs/language.md#same-on-every-robot prescribes, as a fourth opinion beside the back ends.

- ints are 32-bit two's complement and wrap after every operation (§2);
- `/` truncates toward zero, `%` takes the dividend's sign; INT_MIN / -1 wraps to
  INT_MIN and INT_MIN % -1 is 0 (the wrap of the exact results);
- operands, call arguments and compound assignments are evaluated left to right
  (`x op= e` reads x before it evaluates e); `&&` `||` `!&&` `!||` short-circuit;
- a division or `%` by zero at run time is a fault: the console's last line is
  `Prog.commonlang:LINE: division by zero`, LINE being the line of the statement
  that divides (every generated statement sits on one line), and the program halts;
- a declaration without an initialiser holds 0, "" or false.

The back ends are compared with each other and with this model: when all of them
agree on something the model does not, the model says which reading of the
language reference it took.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

from program_tree import (
    SOURCE_NAME,
    Assign,
    Binary,
    Block,
    Call,
    CallStmt,
    Decl,
    For,
    If,
    Lit,
    Log,
    Return,
    Step,
    Unary,
    Var,
    While,
    c_div,
    c_mod,
)

DEFAULTS = {"int": 0, "string": "", "boolean": False}


def wrap(n: int) -> int:
    return ((n + 0x80000000) & 0xFFFFFFFF) - 0x80000000


def fault_message(line: int) -> str:
    return f"{SOURCE_NAME}:{line}: division by zero"


@dataclass(frozen=True)
class Limits:
    """What a generated program may cost: an Uno must run it in a moment, in 2 KB."""

    steps: int = 20000          # statements and expression nodes evaluated
    lines: int = 200            # lines logged
    text: int = 6000            # characters logged
    string: int = 120           # the longest string built


@dataclass
class Outcome:
    lines: list                 # the console, one entry a line, a fault message last
    fault_line: object          # int or None
    steps: int
    text_bytes: int             # what the console received, for the AVR's UART time


class TooBig(Exception):
    """The program would exceed Limits (the generator drops it)."""


class _Fault(Exception):
    def __init__(self, line):
        self.line = line


class _Return(Exception):
    def __init__(self, value):
        self.value = value


def run_model(program, limits=Limits()) -> Outcome:
    """Run setup() (loop() is empty) and return what the console shows."""
    model = _Model(program, limits)
    fault = None
    depth = sys.getrecursionlimit()
    sys.setrecursionlimit(max(depth, 20000))    # a CommonLang call is ~30 Python frames
    try:
        for type_, name, init in program.globals:
            model.globals[name] = model.eval(init)
        model.call("setup", [])
    except _Fault as exc:
        fault = exc.line
    finally:
        sys.setrecursionlimit(depth)
    lines = []
    for text in model.logged:
        lines += text.split("\n")
    if fault is not None:
        lines.append(fault_message(fault))
    size = sum(len(t.encode()) + 2 for t in model.logged)
    return Outcome(lines, fault, model.steps, size)


class _Model:
    def __init__(self, program, limits):
        self.methods = {m.name: m for m in program.methods}
        self.limits = limits
        self.globals = {}
        self.frames = [[{}]]        # per call: the block scopes, innermost last
        self.logged = []
        self.chars = 0
        self.steps = 0
        self.line = 0

    def tick(self):
        self.steps += 1
        if self.steps > self.limits.steps:
            raise TooBig("steps")

    # ----- variables ---------------------------------------------------------------

    def scope_of(self, name):
        for scope in reversed(self.frames[-1]):
            if name in scope:
                return scope
        return self.globals

    def read(self, name):
        return self.scope_of(name)[name]

    def write(self, name, value):
        self.scope_of(name)[name] = value

    # ----- statements --------------------------------------------------------------

    def block(self, statements, scope=None):
        self.frames[-1].append({} if scope is None else scope)
        try:
            for s in statements:
                self.execute(s)
        finally:
            self.frames[-1].pop()

    def execute(self, s):
        self.tick()
        self.line = s.line
        if isinstance(s, Decl):
            value = DEFAULTS[s.type] if s.init is None else self.eval(s.init)
            self.frames[-1][-1][s.name] = value
        elif isinstance(s, Assign):
            if s.op == "=":
                self.write(s.name, self.eval(s.value))
            else:
                old = self.read(s.name)                   # before the right side runs
                self.write(s.name, self.arith(s.op[0], old, self.eval(s.value)))
        elif isinstance(s, Step):
            self.write(s.name, wrap(self.read(s.name) + (1 if s.op == "++" else -1)))
        elif isinstance(s, Log):
            self.log(self.eval(s.text))
        elif isinstance(s, CallStmt):
            self.eval(s.call)
        elif isinstance(s, If):
            branch = s
            while True:
                self.line = branch.line
                if self.eval(branch.cond):
                    self.block(branch.then)
                    break
                if isinstance(branch.orelse, If):
                    branch = branch.orelse
                    continue
                if branch.orelse is not None:
                    self.block(branch.orelse)
                break
        elif isinstance(s, For):
            self.for_loop(s)
        elif isinstance(s, While):
            self.while_loop(s)
        elif isinstance(s, Block):
            self.block(s.body)
        elif isinstance(s, Return):
            raise _Return(None if s.value is None else self.eval(s.value))
        else:
            raise TypeError(s)

    def for_loop(self, s):
        scope = {s.var: self.eval(s.start)}
        self.frames[-1].append(scope)
        try:
            while True:
                self.line = s.line
                self.tick()
                go = self.compare(s.cmp, scope[s.var], self.eval(s.bound))
                if go and s.extra is not None:
                    go = self.eval(s.extra)
                if not go:
                    break
                self.block(s.body)
                scope[s.var] = wrap(scope[s.var] + s.step)
        finally:
            self.frames[-1].pop()

    def while_loop(self, s):
        self.frames[-1][-1][s.counter] = 0
        while True:
            self.line = s.line
            self.tick()
            below = self.read(s.counter) < s.limit
            if s.extra is None:
                go = below
            elif s.extra_first:
                go = self.eval(s.extra) and below
            else:
                go = below and self.eval(s.extra)
            if not go:
                break
            self.block(s.body)
            self.write(s.counter, wrap(self.read(s.counter) + 1))

    def log(self, text):
        self.logged.append(text)
        self.chars += len(text) + 2
        if len(self.logged) > self.limits.lines or self.chars > self.limits.text:
            raise TooBig("output")

    # ----- expressions -------------------------------------------------------------

    def call(self, name, args):
        method = self.methods[name]
        line = self.line
        self.frames.append([{p: a for (_, p), a in zip(method.params, args)}])
        if len(self.frames) > 60:      # generated calls nest a dozen deep at most
            raise TooBig("recursion")
        try:
            for s in method.body:
                self.execute(s)
            value = None
        except _Return as done:
            value = done.value
        finally:
            self.frames.pop()
            self.line = line
        return value

    def eval(self, e):
        self.tick()
        if isinstance(e, Lit):
            return e.value
        if isinstance(e, Var):
            return self.read(e.name)
        if isinstance(e, Call):
            args = [self.eval(a) for a in e.args]            # left to right
            return self.call(e.name, args)
        if isinstance(e, Unary):
            value = self.eval(e.operand)
            return wrap(-value) if e.op == "-" else not value
        if isinstance(e, Binary):
            return self.binary(e)
        raise TypeError(e)

    def binary(self, e):
        op = e.op
        if op in ("&&", "!&&", "||", "!||"):
            left = self.eval(e.left)
            if op in ("&&", "!&&"):
                value = left and self.eval(e.right)
            else:
                value = left or self.eval(e.right)
            return (not value) if op.startswith("!") else value
        left = self.eval(e.left)
        right = self.eval(e.right)
        if op == "==":
            return left == right
        if op == "!=":
            return left != right
        if op in ("<", ">", "<=", ">="):
            return self.compare(op, left, right)
        if e.type == "string":
            text = f"{left}{right}"
            if len(text) > self.limits.string:
                raise TooBig("string")
            return text
        return self.arith(op, left, right)

    def arith(self, op, left, right):
        if isinstance(left, str):                         # string += string / int
            text = f"{left}{right}"
            if len(text) > self.limits.string:
                raise TooBig("string")
            return text
        if op in ("/", "%"):
            if right == 0:
                raise _Fault(self.line)
            return wrap(c_div(left, right) if op == "/" else c_mod(left, right))
        return wrap({"+": left + right, "-": left - right, "*": left * right}[op])

    @staticmethod
    def compare(op, left, right):
        return {"<": left < right, ">": left > right, "<=": left <= right,
                ">=": left >= right, "!=": left != right, "==": left == right}[op]
