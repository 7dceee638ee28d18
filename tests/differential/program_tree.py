"""The syntax tree of a generated CommonLang program, how it prints, and what it uses.

programs.py builds these trees with Hypothesis; `Program.source` prints one as
CommonLang text, one statement a line, and records the line of every statement (a
division fault reports its line); reference_model.py runs the same tree with the
semantics of docs/language.md#same-on-every-robot; `features` lists what a program
exercises, so the tests can check that a seeded sample covers everything the tester
is meant to probe.

Programs use double-quoted strings with the escapes \\" \\\\ \\n \\t and `else`
followed by a block or an `if`; the other forms the first implementation accepted
(single quotes, more escapes, `else` with one statement, empty list elements) are
tested in tests/test_compat.py and tests/same_behaviour/compat_forms.commonlang.
"""

from __future__ import annotations

from dataclasses import dataclass, field

INT_MIN, INT_MAX = -2 ** 31, 2 ** 31 - 1
SCRIPT = "Prog"
SOURCE_NAME = f"{SCRIPT}.commonlang"      # the FILE of `FILE:LINE: division by zero`
TARGETS = "(HostKind, HostBot), (PyKind, PyBot)"
END = "end"                                # the last line setup() logs

# docs/language.md#precedence: loosest (1) to tightest; unary operators are 7, primaries 8
LEVEL = {"||": 1, "!||": 1, "&&": 2, "!&&": 2, "==": 3, "!=": 3, "<": 4, ">": 4,
         "<=": 4, ">=": 4, "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
LOGICAL = ("&&", "||", "!&&", "!||")


# ----- expressions ---------------------------------------------------------------

@dataclass(eq=False)
class Lit:
    value: object                 # int, bool or str
    type: str
    paren: bool = False           # printed in redundant parentheses


@dataclass(eq=False)
class Var:
    name: str
    type: str
    paren: bool = False


@dataclass(eq=False)
class Unary:
    op: str                       # '-' or '!'
    operand: object
    type: str
    paren: bool = False


@dataclass(eq=False)
class Binary:
    op: str
    left: object
    right: object
    type: str
    paren: bool = False


@dataclass(eq=False)
class Call:
    name: str                     # a user method
    args: list
    type: str
    paren: bool = False


# ----- statements ----------------------------------------------------------------

@dataclass(eq=False)
class Decl:
    type: str
    name: str
    init: object | None
    line: int = 0


@dataclass(eq=False)
class Assign:
    name: str
    op: str                       # = += -= *= /=
    value: object
    line: int = 0


@dataclass(eq=False)
class Step:
    name: str
    op: str                       # ++ or --
    line: int = 0


@dataclass(eq=False)
class Log:
    text: object                  # a string expression
    line: int = 0


@dataclass(eq=False)
class CallStmt:
    call: Call
    line: int = 0


@dataclass(eq=False)
class If:
    cond: object
    then: list
    orelse: object = None         # None, a list (else block) or an If (else if)
    line: int = 0


@dataclass(eq=False)
class For:
    """for (int VAR = START; VAR CMP BOUND [&& extra]; STEP): STEP is ++, --, += n,
    -= n or VAR = VAR +/- n. START and BOUND are constants chosen so that the loop
    ends, or `v` and `v +/- K` with `v` a local the body cannot change (the
    condition then keeps the step inside 32 bits)."""
    var: str
    start: object                 # an int expression
    cmp: str
    bound: object                 # an int expression, evaluated before every trip
    step_form: str                # '++', '--', '+=', '-=', '=+', '=-'
    step: int                     # the signed change of VAR per iteration
    body: list
    extra: object | None = None   # a boolean expression after `&&`
    line: int = 0


@dataclass(eq=False)
class While:
    """int COUNTER = 0; while (COUNTER < LIMIT [&& extra]) { body COUNTER++; }"""
    counter: str
    limit: int
    extra: object | None       # a boolean expression, or None
    extra_first: bool             # extra && COUNTER < LIMIT instead
    body: list
    line: int = 0                 # the line of the while (the declaration is above)


@dataclass(eq=False)
class Block:
    body: list
    line: int = 0


@dataclass(eq=False)
class Return:
    value: object | None
    line: int = 0


@dataclass(eq=False)
class Method:
    ret: str                      # int boolean string void
    name: str
    params: list                  # [(type, name)]
    body: list
    role: str = "helper"          # helper, predicate, recursive, show, setup, loop
    line: int = 0


@dataclass(eq=False, repr=False)
class Program:
    globals: list                 # [(type, name, constant expression)]
    methods: list                 # every method, setup() and loop() included
    outcome: object = field(default=None, repr=False)   # what the reference model printed
    _source: str | None = field(default=None, repr=False)

    @property
    def source(self) -> str:
        """The CommonLang text (printing also sets every statement's line)."""
        if self._source is None:
            self._source = Printer().program(self)
        return self._source

    def number_lines(self):
        """Print the program once, which records the line of every statement."""
        return self.source

    def method(self, name):
        return next(m for m in self.methods if m.name == name)

    def __repr__(self):
        return "\n" + self.source

    def _repr_pretty_(self, printer, cycle):
        """How Hypothesis shows a falsifying example: as CommonLang text."""
        printer.text(repr(self))


# ----- printing ------------------------------------------------------------------

def string_literal(text: str) -> str:
    out = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return '"' + out.replace("\t", "\\t") + '"'


def level(e) -> int:
    if e.paren:
        return 8
    if isinstance(e, Binary):
        return LEVEL[e.op]
    if isinstance(e, Unary) or (isinstance(e, Lit) and e.type == "int" and e.value < 0):
        return 7
    return 8


def expression(e) -> str:
    """An expression in CommonLang, with the parentheses its tree needs (binary
    operators are left-associative) and the redundant ones it asks for."""
    text = _bare(e)
    return f"({text})" if e.paren else text


def _bare(e) -> str:
    if isinstance(e, Lit):
        if e.type == "string":
            return string_literal(e.value)
        if e.type == "boolean":
            return "true" if e.value else "false"
        return str(e.value)           # a negative literal reads as unary minus
    if isinstance(e, Var):
        return e.name
    if isinstance(e, Call):
        return f"{e.name}({', '.join(expression(a) for a in e.args)})"
    if isinstance(e, Unary):
        inner = expression(e.operand)
        if level(e.operand) < 7:
            inner = f"({inner})"
        if e.op == "-" and inner.startswith("-"):
            return f"- {inner}"      # '--' would not read as two minus signs
        return e.op + inner
    if isinstance(e, Binary):
        left, right = expression(e.left), expression(e.right)
        if level(e.left) < LEVEL[e.op]:
            left = f"({left})"
        if level(e.right) <= LEVEL[e.op]:
            right = f"({right})"
        return f"{left} {e.op} {right}"
    raise TypeError(e)


class Printer:
    def __init__(self):
        self.lines = []

    def emit(self, depth, text) -> int:
        self.lines.append("    " * depth + text)
        return len(self.lines)

    def program(self, program: Program) -> str:
        self.emit(0, f"script {SCRIPT} targets {TARGETS} {{")
        for type_, name, init in program.globals:
            self.emit(1, f"{type_} {name} = {expression(init)};")
        for method in program.methods:
            self.emit(0, "")
            params = ", ".join(f"{t} {n}" for t, n in method.params)
            method.line = self.emit(1, f"{method.ret} {method.name}({params}) {{")
            self.block(method.body, 2)
            self.emit(1, "}")
        self.emit(0, "}")
        self.emit(0, "")
        self.emit(0, "metamethodscollection {")
        self.emit(1, "meta void Log(string text);")
        self.emit(0, "}")
        return "\n".join(self.lines) + "\n"

    def block(self, statements, depth):
        for statement in statements:
            self.statement(statement, depth)

    def statement(self, s, depth):
        if isinstance(s, If):
            self.if_chain(s, depth, "if")
        elif isinstance(s, For):
            s.line = self.emit(depth, f"for ({for_header(s)}) {{")
            self.block(s.body, depth + 1)
            self.emit(depth, "}")
        elif isinstance(s, While):
            self.emit(depth, f"int {s.counter} = 0;")
            bound = f"{s.counter} < {s.limit}"
            cond = bound
            if s.extra is not None:
                extra = expression(s.extra)
                if level(s.extra) <= LEVEL["&&"]:
                    extra = f"({extra})"
                cond = f"{extra} && {bound}" if s.extra_first else f"{bound} && {extra}"
            s.line = self.emit(depth, f"while ({cond}) {{")
            self.block(s.body, depth + 1)
            self.emit(depth + 1, f"{s.counter}++;")
            self.emit(depth, "}")
        elif isinstance(s, Block):
            s.line = self.emit(depth, "{")
            self.block(s.body, depth + 1)
            self.emit(depth, "}")
        else:
            s.line = self.emit(depth, simple_statement(s) + ";")

    def if_chain(self, s, depth, keyword):
        s.line = self.emit(depth, f"{keyword} ({expression(s.cond)}) {{")
        self.block(s.then, depth + 1)
        if s.orelse is None:
            self.emit(depth, "}")
        elif isinstance(s.orelse, If):
            self.if_chain(s.orelse, depth, "} else if")
        else:
            self.emit(depth, "} else {")
            self.block(s.orelse, depth + 1)
            self.emit(depth, "}")


def for_header(s: For) -> str:
    v = s.var
    step = {"++": f"{v}++", "--": f"{v}--", "+=": f"{v} += {abs(s.step)}",
            "-=": f"{v} -= {abs(s.step)}", "=+": f"{v} = {v} + {abs(s.step)}",
            "=-": f"{v} = {v} - {abs(s.step)}"}[s.step_form]
    cond = f"{v} {s.cmp} {expression(s.bound)}"
    if s.extra is not None:
        extra = expression(s.extra)
        cond += f" && {f'({extra})' if level(s.extra) <= LEVEL['&&'] else extra}"
    return f"int {v} = {expression(s.start)}; {cond}; {step}"


def simple_statement(s) -> str:
    if isinstance(s, Decl):
        return f"{s.type} {s.name}" + ("" if s.init is None else f" = {expression(s.init)}")
    if isinstance(s, Assign):
        return f"{s.name} {s.op} {expression(s.value)}"
    if isinstance(s, Step):
        return f"{s.name}{s.op}"
    if isinstance(s, Log):
        return f"Log({expression(s.text)})"
    if isinstance(s, CallStmt):
        return expression(s.call)
    if isinstance(s, Return):
        return "return" + ("" if s.value is None else f" {expression(s.value)}")
    raise TypeError(s)


# ----- constants (the checker's rules, docs/language.md#constant-expressions) -----

class NotConstant(Exception):
    pass


class InvalidConstant(Exception):
    """colc rejects this: a constant int expression overflows, or a divisor is a
    constant zero."""


def c_div(a, b):
    q = abs(a) // abs(b)
    return -q if (a < 0) != (b < 0) else q


def c_mod(a, b):
    r = abs(a) % abs(b)
    return -r if a < 0 else r


def constant(e):
    """The value of a constant expression (as colc's checker folds it), NotConstant,
    or InvalidConstant when colc would report it."""
    if isinstance(e, Lit):
        return e.value
    if isinstance(e, Unary):
        value = constant(e.operand)
        return _in_range(-value) if e.op == "-" else not value
    if isinstance(e, Binary):
        if e.op in LOGICAL:
            left = constant(e.left)
            decided = (e.op in ("&&", "!&&") and not left) or (e.op in ("||", "!||") and left)
            value = left if decided else constant(e.right)
            return (not value) if e.op.startswith("!") else value
        left, right = constant(e.left), constant(e.right)
        if e.op == "==":
            return left == right
        if e.op == "!=":
            return left != right
        if e.type == "string":
            return f"{left}{right}"
        if e.op in ("<", ">", "<=", ">="):
            return {"<": left < right, ">": left > right, "<=": left <= right,
                    ">=": left >= right}[e.op]
        if e.op in ("/", "%"):
            if right == 0:
                raise InvalidConstant("constant zero divisor")
            return _in_range(c_div(left, right) if e.op == "/" else c_mod(left, right))
        return _in_range({"+": left + right, "-": left - right, "*": left * right}[e.op])
    raise NotConstant()


def _in_range(value):
    if not INT_MIN <= value <= INT_MAX:
        raise InvalidConstant(f"constant {value} overflows")
    return value


def acceptable(e) -> bool:
    """False when colc would reject e (or a part of it) as an invalid constant."""
    for node in walk_expressions(e):
        if isinstance(node, Binary) and node.op in ("/", "%"):
            try:
                if constant(node.right) == 0:
                    return False
            except (NotConstant, InvalidConstant):
                pass
        if node.type == "int":
            try:
                constant(node)
            except InvalidConstant:
                return False
            except NotConstant:
                pass
    return True


# ----- walking and features ------------------------------------------------------

def walk_expressions(e):
    yield e
    if isinstance(e, Unary):
        yield from walk_expressions(e.operand)
    elif isinstance(e, Binary):
        yield from walk_expressions(e.left)
        yield from walk_expressions(e.right)
    elif isinstance(e, Call):
        for a in e.args:
            yield from walk_expressions(a)


def statement_expressions(s):
    """The expressions a statement evaluates itself."""
    if isinstance(s, Decl):
        return [s.init] if s.init is not None else []
    if isinstance(s, Assign):
        return [s.value]
    if isinstance(s, Log):
        return [s.text]
    if isinstance(s, CallStmt):
        return [s.call]
    if isinstance(s, If):
        return [s.cond]
    if isinstance(s, (While, For)):
        extras = [s.extra] if s.extra is not None else []
        return [s.start, s.bound, *extras] if isinstance(s, For) else extras
    if isinstance(s, Return):
        return [s.value] if s.value is not None else []
    return []


def walk_statements(statements):
    for s in statements:
        yield s
        if isinstance(s, If):
            yield from walk_statements(s.then)
            if isinstance(s.orelse, If):
                yield from walk_statements([s.orelse])
            elif s.orelse is not None:
                yield from walk_statements(s.orelse)
        elif isinstance(s, (For, While, Block)):
            yield from walk_statements(s.body)


def _loop_depth(statements) -> int:
    deepest = 0
    for s in statements:
        inner = []
        if isinstance(s, If):
            inner = [_loop_depth(s.then)]
            if isinstance(s.orelse, If):
                inner.append(_loop_depth([s.orelse]))
            elif s.orelse is not None:
                inner.append(_loop_depth(s.orelse))
        elif isinstance(s, Block):
            inner = [_loop_depth(s.body)]
        elif isinstance(s, (For, While)):
            inner = [1 + _loop_depth(s.body)]
        deepest = max([deepest, *inner])
    return deepest


# lower-case names a target reserves or its generated code uses (Python keywords and
# builtins, C++ keywords, Arduino and C library functions, colc's own helpers): colc
# must rename them (docs/language.md#generated-names), and rejects none of these
RESERVED_NAMES = [
    "abs", "str", "print", "len", "sys", "lambda", "def", "pass", "class", "global",
    "import", "from", "yield", "none", "min", "max", "sum", "range", "list", "type", "id",
    "exit", "self", "and", "or", "not", "is", "in", "del", "try", "except", "raise",
    "assert", "elif", "async", "await", "sleep", "time", "wrap", "fault", "c_div", "c_mod",
    "auto", "register", "new", "delete", "char", "long", "short", "double", "float",
    "signed", "unsigned", "const", "static", "struct", "union", "enum", "switch", "case",
    "default", "break", "continue", "goto", "sizeof", "typedef", "volatile", "extern",
    "inline", "virtual", "template", "typename", "namespace", "using", "this", "throw",
    "catch", "operator", "friend", "private", "public", "explicit", "mutable", "nullptr",
    "null", "std", "size_t", "uint8_t", "int32_t", "delay", "millis", "noInterrupts",
    "interrupts", "colcDiv", "colcMod", "colcFault", "t1", "g_", "setup_", "loop_", "main",
    "map", "random", "constrain", "round", "pow", "sq", "sqrt", "xor", "bitand", "not_eq",
    "decltype", "constexpr", "export", "word", "byte", "text", "line", "serial",
    # declared by the C library, avr-libc and Arduino core headers a sketch includes
    "putchar", "getchar", "printf", "sprintf", "fprintf", "scanf", "sscanf", "fputs",
    "vsnprintf", "fdevopen", "atoi", "atol", "itoa", "ltoa", "dtostrf", "isdigit",
    "isalpha", "isspace", "isupper", "islower", "tolower", "toupper", "cli", "sei",
    "ptrdiff_t", "makeWord", "isAlpha", "isDigit", "digitalPinToPort", "bitToggle",
    "pgm_read_byte", "eeprom_read_byte", "timer0_millis", "serialEventRun",
]

EDGE_INTS = {INT_MAX: "int max", INT_MIN: "int min", 46341: "46341", 0: "0", 1: "1",
             -1: "-1"}


def features(program: Program) -> set:
    """What the program exercises, as short tags (see the coverage test)."""
    found = set()
    user = {m.name: m for m in program.methods}
    global_names = {name for _, name, _ in program.globals}
    if len(program.globals) > 1:
        found.add("globals")
    declared = {name for _, name, _ in program.globals} | {m.name for m in program.methods}
    declared |= {p for m in program.methods for _, p in m.params}
    declared |= {s.name for m in program.methods for s in walk_statements(m.body)
                 if isinstance(s, Decl)}
    if declared & set(RESERVED_NAMES):
        found.add("a name a target reserves")
    for method in program.methods:
        if _loop_depth(method.body) >= 2:
            found.add("nested loops")
        local = set()
        for s in walk_statements(method.body):
            if isinstance(s, Decl):
                local.add(s.name)
            if isinstance(s, For):
                found.add("for")
                if isinstance(s.start, Lit) and abs(s.start.value) > 2 ** 30:
                    found.add("loop near an int edge")
                if not isinstance(s.bound, Lit):
                    found.add("loop with a variable bound")
            if isinstance(s, While):
                found.add("while")
            if isinstance(s, Assign):
                found.add(f"assign {s.op}")
                if s.name in global_names and s.name not in local:
                    found.add("global written")
            if isinstance(s, Step):
                found.add(f"x{s.op}")
            if isinstance(s, Return) and method.role != "show" and s is not method.body[-1]:
                found.add("early return")
            if isinstance(s, Decl) and s.name in global_names:
                found.add("local shadows a global")
            for top in statement_expressions(s):
                for e in walk_expressions(top):
                    _expression_features(e, user, method, found)
    return found


def _expression_features(e, user, method, found):
    if isinstance(e, Lit) and e.type == "int" and e.value in EDGE_INTS:
        found.add(f"literal {EDGE_INTS[e.value]}")
    if isinstance(e, Binary):
        if e.op in ("/", "%"):
            found.add(f"operator {e.op}")
        if e.op in LOGICAL and any(isinstance(n, Call) and user[n.name].role == "predicate"
                                   for n in walk_expressions(e.right)):
            found.add(f"short-circuit {e.op} with a side effect")
        if e.type == "string" and e.op == "+":
            found.add("string + int" if "int" in (e.left.type, e.right.type)
                      else "string + string")
        if e.op in ("==", "!=") and e.left.type == "string":
            found.add(f"string {e.op}")
        if e.op == "*":
            found.add("operator *")
    if isinstance(e, Call):
        callee = user[e.name]
        if callee.role == "recursive" and method.name == e.name:
            found.add("recursion")
        if callee.role in ("predicate", "effect"):
            found.add("side-effecting method")
        if sum(_calls_effects(a, user) for a in e.args) >= 2:
            found.add("two arguments with side effects")
    if isinstance(e, Binary) and e.op not in LOGICAL and _calls_effects(e.left, user) \
            and _calls_effects(e.right, user):
        found.add(f"side effects on both sides of {e.op}")
        if e.type == "int":
            found.add("side effects on both sides of + - * / %")


def _calls_effects(e, user) -> bool:
    return any(isinstance(n, Call) and user[n.name].role != "show"
               for n in walk_expressions(e))
