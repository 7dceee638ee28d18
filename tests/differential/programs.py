"""Hypothesis strategies for random well-typed CommonLang programs, in the spirit of
Csmith: every program terminates quickly and prints what it computes, so running it
on several back ends and comparing the printed lines finds miscompilations.

A program (program_tree.Program) has int / string / boolean globals (`calls` counts
the calls of side-effecting methods), predicates `pN` that bump `calls`, log and
return a boolean (the right operands of && || !&& !|| that must not run when the
left side decides), methods `fN` that log, change a global and return a value
depending on the call count (operands whose order of evaluation shows), possibly
one recursive method `rN(int d, ...)` whose depth `d` falls to a base case, helper
methods `mN` that may call the methods declared before them, and a `setup()` that
logs one line per `Log(...)` and ends with the globals and the line `end`. Ints
lean to the edges (+-2147483647, -2147483648, 46341, 0, +-1, ...); loops are `for`
and `while` loops of at most 4 trips (constant bounds, some next to an int edge, or
`v` to `v + K` with `v` fixed in the body); `/` and `%` may meet a zero divisor at
run time; some names are ones a target reserves (RESERVED_NAMES), which colc must
rename.

Well-typed by construction; the only semantic rule that needs a check is colc's
refusal of an overflowing constant expression and of a constant zero divisor
(program_tree.acceptable): an operand is swapped for a variable when it happens.
The reference model runs every program as it is drawn and rejects the rare one
that would run too long, print too much, or build strings too long for an Uno's
2 KB of RAM. Nothing is rejected for what it computes: a program that hits a
compiler bug is exactly what the tester is for.
"""

from __future__ import annotations

import functools
import itertools

from hypothesis import assume
from hypothesis import strategies as st
from program_tree import (
    INT_MAX,
    INT_MIN,
    LOGICAL,
    RESERVED_NAMES,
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
    Method,
    Program,
    Return,
    Step,
    Unary,
    Var,
    While,
    acceptable,
    statement_expressions,
    walk_expressions,
    walk_statements,
)
from reference_model import Limits, TooBig, run_model

EDGE_INTS = [0, 1, -1, INT_MAX, INT_MIN, 46341, -46341, 46340, 2, -2, 3, 7, -7, 10,
             INT_MAX - 1, INT_MIN + 1, 65536, 65535, 32767, 32768, -32768, -32769, 100,
             255, 1000000, 2 ** 30]
STRINGS = ["", "a", "ab", "b", "1", "-", "x y", 'q"uote', "back\\slash", "t\tab",
           "two\nlines", "caf\u00e9", "\u20ac5", "\u00fc\u00df"]
TYPES = ["int", "string", "boolean"]
LIMITS = Limits()
LOOP_STARTS = [0, 1, -1, 5, -5, INT_MAX - 3, INT_MAX, INT_MIN, INT_MIN + 2, 46340]

int_literals = st.one_of(st.sampled_from(EDGE_INTS), st.integers(-12, 12),
                         st.integers(INT_MIN, INT_MAX))
loop_starts = st.one_of(st.sampled_from(LOOP_STARTS), st.integers(-3, 3))
string_literals = st.one_of(st.sampled_from(STRINGS),
                            st.text(alphabet="abcxyz019 _-+*/=<>!?.,;:()[]{}#$%&'",
                                    max_size=6))


class Context:
    """What generation knows at the point being generated: the variables in scope
    (innermost last), the methods that may be called, fresh names, loop nesting."""

    def __init__(self):
        self.globals = {}           # name -> type
        self.scopes = []            # [{name: (type, writable)}]
        self.methods = []           # callable methods, in declaration order
        self.counter = itertools.count()
        self.labels = itertools.count()
        self.method = None          # the method being generated
        self.recursive_calls = 0    # recursive calls the current method may still make
        self.loop_depth = 0
        self.max_loop_depth = 0
        self.retired = []           # names whose scope closed (reused by a later one)
        self.reserved = list(RESERVED_NAMES)   # not yet used in this program

    def fresh(self, prefix):
        return f"{prefix}{next(self.counter)}"

    def reserved_name(self, draw):
        """A name from RESERVED_NAMES, once per program (globals, methods and
        locals must not meet: methods and globals share one namespace)."""
        return self.reserved.pop(draw(ints(0, len(self.reserved) - 1)))

    def label(self):
        return f"L{next(self.labels)}"

    def lookup(self, name):
        for scope in reversed(self.scopes):
            if name in scope:
                return scope[name]
        if name in self.globals:
            return self.globals[name], True
        return None

    def visible(self, type_, writable=False):
        names = [n for scope in self.scopes for n in scope] + list(self.globals)
        found = []
        for name in dict.fromkeys(names):
            binding = self.lookup(name)
            if binding[0] == type_ and (binding[1] or not writable) and name not in found:
                found.append(name)
        return found

    def declare(self, name, type_, writable=True):
        self.scopes[-1][name] = (type_, writable)

    def push(self):
        self.scopes.append({})

    def pop(self):
        self.retired += list(self.scopes.pop())

    def callable(self, ret=None):
        return [m for m in self.methods if ret is None or m.ret == ret]


@functools.cache
def ints(low, high):
    """st.integers(low, high), made once (a strategy made anew on every draw costs
    Hypothesis a validation each time)."""
    return st.integers(low, high)


BOOLEANS = st.booleans()


def pick(draw, options):
    """One of options; shrinks towards the first."""
    options = list(options)
    return options[draw(ints(0, len(options) - 1))]


def _paren(draw, e):
    """Now and then, redundant parentheses (never changing the meaning)."""
    if draw(ints(0, 9)) == 9:
        e.paren = True
    return e


# ----- expressions -----------------------------------------------------------------

def expression(draw, ctx, type_, depth):
    return {"int": int_expr, "boolean": bool_expr, "string": string_expr}[type_](
        draw, ctx, depth)


def int_expr(draw, ctx, depth):
    kinds = ["literal"]
    if ctx.visible("int"):
        kinds += ["variable", "variable"]
    if depth > 0:
        kinds += ["arithmetic", "arithmetic", "division", "negation"]
        if ctx.callable("int"):
            kinds += ["call", "call", "call"]
        if ctx.recursive_calls > 0:
            kinds.append("recursion")
    kind = pick(draw, kinds)
    if kind == "literal":
        return Lit(draw(int_literals), "int")
    if kind == "variable":
        return Var(pick(draw, ctx.visible("int")), "int")
    if kind == "negation":
        operand = int_expr(draw, ctx, depth - 1)
        e = Unary("-", operand, "int")
        return _paren(draw, e) if acceptable(e) else operand
    if kind == "call":
        return _paren(draw, call(draw, ctx, pick(draw, ctx.callable("int")), depth))
    if kind == "recursion":
        return recursive_call(draw, ctx, depth)
    if kind == "arithmetic":
        op = pick(draw, ["+", "-", "*"])
        left, right = int_expr(draw, ctx, depth - 1), int_expr(draw, ctx, depth - 1)
    else:
        op = pick(draw, ["/", "%"])
        left, right = int_expr(draw, ctx, depth - 1), divisor(draw, ctx, depth - 1)
    e = Binary(op, left, right, "int")
    if not acceptable(e):
        # a constant that overflows or a constant zero divisor: colc refuses it
        e = Binary(op, left, Var(pick(draw, ctx.visible("int")), "int"), "int")
        if not acceptable(e):
            return left
    return _paren(draw, e)


def divisor(draw, ctx, depth):
    """A divisor that is zero at run time now and then."""
    names = ctx.visible("int")
    kind = pick(draw, ["variable", "shifted", "literal", "expression"])
    if kind == "variable":
        return Var(pick(draw, names), "int")
    if kind == "shifted":
        shift = Lit(pick(draw, [1, 2, -1, 3]), "int")
        return Binary(pick(draw, ["-", "+"]),
                      Var(pick(draw, names), "int"), shift, "int")
    if kind == "literal":
        return Lit(pick(draw, [-1, 2, 3, -2, 7, 10, INT_MIN, INT_MAX]), "int")
    return int_expr(draw, ctx, depth)


def bool_expr(draw, ctx, depth):
    kinds = ["literal"]
    if ctx.visible("boolean"):
        kinds.append("variable")
    if depth > 0:
        kinds += ["comparison", "comparison", "logical", "logical", "not", "boolean ==",
                  "string =="]
        if ctx.callable("boolean"):
            kinds.append("call")
    kind = pick(draw, kinds)
    if kind == "literal":
        return Lit(draw(BOOLEANS), "boolean")
    if kind == "variable":
        return Var(pick(draw, ctx.visible("boolean")), "boolean")
    if kind == "not":
        return _paren(draw, Unary("!", bool_expr(draw, ctx, depth - 1), "boolean"))
    if kind == "call":
        return _paren(draw, call(draw, ctx, pick(draw, ctx.callable("boolean")), depth))
    if kind == "comparison":
        op = pick(draw, ["<", ">", "<=", ">=", "==", "!="])
        left, right = int_expr(draw, ctx, depth - 1), int_expr(draw, ctx, depth - 1)
    elif kind == "boolean ==":
        op = pick(draw, ["==", "!="])
        left, right = bool_expr(draw, ctx, depth - 1), bool_expr(draw, ctx, depth - 1)
    elif kind == "string ==":
        op = pick(draw, ["==", "!="])
        left, right = string_expr(draw, ctx, depth - 1), string_expr(draw, ctx, depth - 1)
    else:
        op = pick(draw, LOGICAL)
        left = side_effecting_bool(draw, ctx, depth - 1)
        right = side_effecting_bool(draw, ctx, depth - 1)
    e = Binary(op, left, right, "boolean")
    return _paren(draw, e) if acceptable(e) else left


def side_effecting_bool(draw, ctx, depth):
    """An operand of && || !&& !||: mostly a predicate call, which logs and counts."""
    predicates = [m for m in ctx.callable("boolean") if m.role == "predicate"]
    if predicates and draw(ints(0, 2)) > 0:
        return call(draw, ctx, pick(draw, predicates), max(depth, 1))
    return bool_expr(draw, ctx, depth)


def string_expr(draw, ctx, depth):
    kinds = ["literal"]
    if ctx.visible("string"):
        kinds += ["variable", "variable"]
    if depth > 0:
        kinds += ["string + int", "int + string", "string + string"]
        if ctx.callable("string"):
            kinds += ["call", "call"]
    kind = pick(draw, kinds)
    if kind == "literal":
        return Lit(draw(string_literals), "string")
    if kind == "variable":
        return Var(pick(draw, ctx.visible("string")), "string")
    if kind == "call":
        return _paren(draw, call(draw, ctx, pick(draw, ctx.callable("string")), depth))
    left_type, right_type = {"string + int": ("string", "int"),
                             "int + string": ("int", "string"),
                             "string + string": ("string", "string")}[kind]
    left = expression(draw, ctx, left_type, depth - 1)
    right = expression(draw, ctx, right_type, depth - 1)
    e = Binary("+", left, right, "string")
    return _paren(draw, e) if acceptable(e) else Lit("", "string")


def call(draw, ctx, method, depth):
    if method.role == "recursive":
        if draw(BOOLEANS):
            depth_arg = Binary("%", Var(pick(draw, ctx.visible("int")), "int"), Lit(5, "int"),
                               "int")
        else:
            depth_arg = Lit(draw(ints(0, 4)), "int")
        rest = [expression(draw, ctx, t, depth - 1) for t, _ in method.params[1:]]
        return Call(method.name, [depth_arg, *rest], method.ret)
    args = [expression(draw, ctx, t, max(depth - 1, 0)) for t, _ in method.params]
    return Call(method.name, args, method.ret)


def recursive_call(draw, ctx, depth):
    """The recursive method calling itself one level down (see recursive_method)."""
    ctx.recursive_calls -= 1
    method = ctx.method
    d = Var(method.params[0][1], "int")
    smaller = pick(draw, [
        Binary("-", d, Lit(1, "int"), "int"), Binary("-", d, Lit(2, "int"), "int"),
        Binary("/", d, Lit(2, "int"), "int")])
    rest = [expression(draw, ctx, t, depth - 1) for t, _ in method.params[1:]]
    return Call(method.name, [smaller, *rest], method.ret)


# ----- statements ------------------------------------------------------------------

@st.composite
def log_statement(draw, ctx, depth):
    label = Lit(ctx.label() + " ", "string")
    type_ = pick(draw, TYPES)
    if type_ == "boolean":
        value = Call("show", [bool_expr(draw, ctx, depth)], "string")
    else:
        value = expression(draw, ctx, type_, depth)
    if draw(ints(0, 4)) == 4 and type_ == "int":
        # the int first: `a + b + " Ln"` adds before it joins
        return Log(Binary("+", value, Lit(" " + label.value.strip(), "string"), "string"))
    return Log(Binary("+", label, value, "string"))


@st.composite
def statement(draw, ctx, depth):
    kinds = ["log", "log", "assign", "compound", "compound", "step", "declaration"]
    if ctx.callable():
        kinds.append("call")
    if depth > 0:
        kinds += ["if", "if", "block"]
        if ctx.loop_depth < ctx.max_loop_depth:
            kinds += ["for", "for", "while"]
    kind = pick(draw, kinds)
    e_depth = draw(ints(1, 3))
    if kind == "log":
        return draw(log_statement(ctx, e_depth))
    if kind == "assign":
        type_ = pick(draw, TYPES)
        names = ctx.visible(type_, writable=True)
        if not names:
            return draw(log_statement(ctx, e_depth))
        return Assign(pick(draw, names), "=", expression(draw, ctx, type_, e_depth))
    if kind == "compound":
        strings = ctx.visible("string", writable=True)
        if strings and draw(ints(0, 3)) == 3:
            value_type = pick(draw, ["string", "int"])
            return Assign(pick(draw, strings), "+=",
                          expression(draw, ctx, value_type, e_depth))
        op = pick(draw, ["+=", "-=", "*=", "/="])
        value = (divisor if op == "/=" else int_expr)(draw, ctx, e_depth)
        if not acceptable(Binary("/", Var("x", "int"), value, "int")):
            value = Var(pick(draw, ctx.visible("int")), "int")
        return Assign(pick(draw, ctx.visible("int", writable=True)), op, value)
    if kind == "step":
        return Step(pick(draw, ctx.visible("int", writable=True)),
                    pick(draw, ["++", "--"]))
    if kind == "declaration":
        return draw(declaration(ctx, e_depth))
    if kind == "call":
        method = pick(draw, ctx.callable())
        return CallStmt(call(draw, ctx, method, e_depth))
    if kind == "if":
        return draw(if_statement(ctx, depth))
    if kind == "block":
        return Block(draw(block(ctx, depth - 1)))
    if kind == "for":
        return draw(for_statement(ctx, depth))
    return draw(while_statement(ctx, depth))


def statements(ctx, depth, low, high):
    """A list of statements: Hypothesis's lists spread their lengths well (a drawn
    count sits at its minimum a third of the time) and shrink by deleting."""
    return st.lists(statement(ctx, depth), min_size=low, max_size=high)


@st.composite
def declaration(draw, ctx, depth):
    type_ = pick(draw, TYPES)
    taken = set(ctx.scopes[-1])
    reuse = [n for n in ctx.retired if n not in taken and ctx.lookup(n) is None]
    # a local may hide a global inside a nested block (not at a method's top level,
    # where setup()'s closing lines log the globals)
    shadow = [n for n in ctx.globals if n != "calls" and n not in taken
              and len(ctx.scopes) > 1]
    how = pick(draw, ["fresh", "fresh", "fresh", "reuse", "shadow", "reserved"])
    if how == "reuse" and reuse:
        name = pick(draw, reuse)
    elif how == "shadow" and shadow:
        name = pick(draw, shadow)
    elif how == "reserved":
        name = ctx.reserved_name(draw)
    else:
        name = ctx.fresh({"int": "n", "string": "s", "boolean": "b"}[type_])
    init = None if draw(ints(0, 9)) == 0 else expression(draw, ctx, type_, depth)
    ctx.declare(name, type_)
    return Decl(type_, name, init)


@st.composite
def block(draw, ctx, depth, low=1, high=3):
    """Statements in a scope of their own."""
    ctx.push()
    body = draw(statements(ctx, depth, low, high))
    method = ctx.method
    if method.role in ("helper", "recursive") and draw(ints(0, 5)) == 5:
        # an early return, last in its block (nothing unreachable follows it)
        value = None if method.ret == "void" else expression(draw, ctx, method.ret, 1)
        body.append(Return(value))
    ctx.pop()
    return body


@st.composite
def if_statement(draw, ctx, depth):
    cond = bool_expr(draw, ctx, draw(ints(1, 3)))
    then = draw(block(ctx, depth - 1))
    shape = pick(draw, ["if", "if else", "else if"])
    if shape == "if":
        return If(cond, then)
    if shape == "if else":
        return If(cond, then, draw(block(ctx, depth - 1)))
    return If(cond, then, draw(if_statement(ctx, depth - 1 if depth > 1 else 1)))


def counting_loop(var, start, trips, up, cmp, form, amount):
    """A for loop over `trips` values from `start` whose last step stays inside 32
    bits, or None when that is impossible from this start in this direction."""
    step = amount if up else -amount
    if cmp == "!=":
        step = 1 if up else -1
        bound = start + trips * step
    elif cmp in ("<", ">"):
        bound = start + (trips - 1) * step + (1 if up else -1)
    else:
        bound = start + (trips - 1) * step
    last = start + trips * step                     # the value that ends the loop
    if not (INT_MIN <= bound <= INT_MAX and INT_MIN <= last <= INT_MAX):
        return None
    if not up:
        cmp = {"<": ">", "<=": ">="}.get(cmp, cmp)
    forms = {"++": "++" if up else "--", "+=": "+=" if up else "-=",
             "=+": "=+" if up else "=-"}
    form = forms.get(form, form)
    if abs(step) != 1 and form in ("++", "--"):
        form = "+=" if up else "-="
    return For(var, Lit(start, "int"), cmp, Lit(bound, "int"), form, step, [])


@st.composite
def for_statement(draw, ctx, depth):
    var = ctx.fresh("i")
    trips = draw(ints(0, 4))
    up = draw(BOOLEANS)
    locals_ = [n for n in ctx.visible("int", writable=True) if n not in ctx.globals]
    frozen = []
    if locals_ and draw(ints(0, 3)) == 3:
        # for (int i = v; i < v + K; i++): v cannot change in the body
        v = pick(draw, locals_)
        frozen.append(v)
        sign = "+" if up else "-"
        loop = For(var, Var(v, "int"), "<" if up else ">",
                   Binary(sign, Var(v, "int"), Lit(trips, "int"), "int"),
                   pick(draw, ["++", "+=", "=+"]).replace("+", sign), 1 if up else -1, [])
    else:
        start = draw(loop_starts)
        cmp = pick(draw, ["<", "<=", "!="])
        form = pick(draw, ["++", "+=", "=+"])
        amount = pick(draw, [1, 2])
        loop = (counting_loop(var, start, trips, up, cmp, form, amount)
                or counting_loop(var, start, trips, not up, cmp, form, amount)
                or counting_loop(var, 0, trips, up, cmp, form, amount))
    if draw(ints(0, 4)) == 4:
        loop.extra = side_effecting_bool(draw, ctx, 1)
    ctx.push()
    ctx.declare(var, "int", writable=False)
    for v in frozen:
        ctx.declare(v, "int", writable=False)
    ctx.loop_depth += 1
    loop.body = draw(block(ctx, depth - 1))
    ctx.loop_depth -= 1
    ctx.pop()
    return loop


@st.composite
def while_statement(draw, ctx, depth):
    counter = ctx.fresh("w")
    limit = draw(ints(0, 3))
    extra = None
    if draw(BOOLEANS):
        extra = side_effecting_bool(draw, ctx, 1)
    loop = While(counter, limit, extra, draw(BOOLEANS), [])
    ctx.declare(counter, "int", writable=False)     # declared in the enclosing block
    ctx.loop_depth += 1
    loop.body = draw(block(ctx, depth - 1))
    ctx.loop_depth -= 1
    return loop


# ----- methods and programs --------------------------------------------------------

def _bump(draw):
    return pick(draw, [Step("calls", "++"), Assign("calls", "+=", Lit(1, "int"))])


def show_method():
    v = Var("v", "boolean")
    return Method("string", "show", [("boolean", "v")],
                  [If(v, [Return(Lit("true", "string"))]), Return(Lit("false", "string"))],
                  role="show")


@st.composite
def predicate(draw, ctx, name):
    """boolean pN(T v): counts and logs its call, may touch a global, returns."""
    param_type = pick(draw, ["boolean", "int"])
    method = Method("boolean", name, [(param_type, "v")], [], role="predicate")
    ctx.method, ctx.scopes = method, [{"v": (param_type, True)}]
    body = [_bump(draw), Log(Binary("+", Lit(f"{name} ", "string"), Var("calls", "int"),
                                    "string"))]
    if draw(BOOLEANS):
        body.append(Assign(pick(draw, ctx.visible("int", writable=True)),
                           pick(draw, ["+=", "-=", "="]),
                           int_expr(draw, ctx, 1)))
    if param_type == "boolean":
        result = pick(draw, [Var("v", "boolean"), Unary("!", Var("v", "boolean"),
                                                                  "boolean")])
    else:
        result = Binary(pick(draw, ["<", ">", "==", "!="]), Var("v", "int"),
                        Lit(pick(draw, [0, 1, 3]), "int"), "boolean")
    method.body = [*body, Return(result)]
    return method


@st.composite
def effect_method(draw, ctx, name):
    """int fN(int v) or string fN(string v): counts and logs its call, changes a
    global its caller may be reading, and returns what depends on the call count:
    the operand whose evaluation order shows."""
    ret = pick(draw, ["int", "int", "string"])
    method = Method(ret, name, [(ret, "v")], [], role="effect")
    ctx.method, ctx.retired, ctx.scopes = method, [], [{"v": (ret, True)}]
    ctx.loop_depth = ctx.max_loop_depth = 0
    v = Var("v", ret)
    body = [_bump(draw), Log(Binary("+", Lit(f"{name} ", "string"), v, "string"))]
    target = pick(draw, [n for n in ctx.globals if ctx.globals[n] == "int"])
    body.append(Assign(target, pick(draw, ["+=", "=", "*=", "-="]), int_expr(draw, ctx, 1)))
    strings = [n for n in ctx.globals if ctx.globals[n] == "string"]
    if ret == "string" and strings and draw(BOOLEANS):
        body.append(Assign(pick(draw, strings), "+=", v))
    if ret == "int":
        result = pick(draw, [
            Binary("+", Binary("*", Var("calls", "int"), Lit(10, "int"), "int"), v, "int"),
            Binary("-", v, Var(target, "int"), "int")])
    else:
        result = Binary("+", v, Var("calls", "int"), "string")
    method.body = [*body, Return(result)]
    return method


@st.composite
def recursive_method(draw, ctx, name):
    """int rN(int d, T x): a base case for d <= 0, else calls itself on a smaller d
    once or twice; the call sites pass d from 0 to 4."""
    extra_type = pick(draw, ["int", "string"])
    method = Method("int", name, [("int", "d"), (extra_type, "x")], [], role="recursive")
    ctx.retired = []
    ctx.method, ctx.scopes = method, [{"d": ("int", False), "x": (extra_type, True)}]
    ctx.loop_depth = ctx.max_loop_depth = 0
    base = Var("x", "int") if extra_type == "int" else int_expr(draw, ctx, 1)
    test = pick(draw, [("<=", 0), ("<", 1)])
    bottom = Binary(test[0], Var("d", "int"), Lit(test[1], "int"), "boolean")
    body = [_bump(draw), If(bottom, [Return(base)])]
    body += draw(statements(ctx, 1, 0, 2))
    ctx.recursive_calls = draw(ints(1, 2))
    result = int_expr(draw, ctx, 2)
    if ctx.recursive_calls > 0:          # no recursive call drawn yet: add one
        ctx.recursive_calls = 1
        result = Binary(pick(draw, ["+", "-", "*"]),
                        recursive_call(draw, ctx, 1), result, "int")
        if not acceptable(result):
            result = result.left
    ctx.recursive_calls = 0
    method.body = [*body, Return(result)]
    return method


@st.composite
def helper_method(draw, ctx, name):
    ret = pick(draw, ["void", "int", "string", "boolean"])
    params = [(pick(draw, TYPES), ctx.reserved_name(draw) if draw(ints(0, 4)) == 4 else f"a{k}")
              for k in range(draw(ints(0, 3)))]
    if draw(ints(0, 3)) == 3:
        name = ctx.reserved_name(draw)
    method = Method(ret, name, params, [], role="helper")
    ctx.method, ctx.retired = method, []
    ctx.scopes = [{p: (t, True) for t, p in params}]
    ctx.loop_depth, ctx.max_loop_depth = 0, 1
    shown = next((Var(p, "int") for t, p in params if t == "int"), Var("calls", "int"))
    body = [_bump(draw), Log(Binary("+", Lit(f"{name} ", "string"), shown, "string"))]
    body += draw(statements(ctx, 2, 0, 4))
    if ret != "void":
        body.append(Return(expression(draw, ctx, ret, 2)))
    method.body = body
    return method


@st.composite
def global_variables(draw, ctx):
    found = [("int", "calls", Lit(0, "int")), ("int", "g0", Lit(draw(int_literals), "int"))]
    for k in range(1, draw(ints(1, 3))):
        init = Lit(draw(int_literals), "int")
        if draw(ints(0, 3)) == 3:      # a constant expression colc folds
            folded = Binary(pick(draw, ["+", "-", "*", "/", "%"]), init,
                            Lit(draw(int_literals), "int"), "int")
            init = folded if acceptable(folded) else init
        name = ctx.reserved_name(draw) if draw(ints(0, 3)) == 3 else f"g{k}"
        found.append(("int", name, init))
    if draw(BOOLEANS):
        found.append(("string", "gs", Lit(draw(string_literals), "string")))
    if draw(BOOLEANS):
        found.append(("boolean", "gb", Lit(draw(BOOLEANS), "boolean")))
    ctx.globals = {name: type_ for type_, name, _ in found}
    return found


@st.composite
def calls_of_every_method(draw, ctx):
    """Most methods called once more at the end of setup(), their results logged: a
    program whose setup() happens to call none of them still runs them."""
    found = []
    for method in ctx.methods:
        if method.role == "show" or not draw(BOOLEANS):
            continue
        result = call(draw, ctx, method, 2)
        if method.ret == "void":
            found.append(CallStmt(result))
            continue
        if method.ret == "boolean":
            result = Call("show", [result], "string")
        found.append(Log(Binary("+", Lit(ctx.label() + " ", "string"), result, "string")))
    return found


def _final_logs(globals_):
    logs = []
    for type_, name, _ in globals_:
        value = Var(name, type_)
        if type_ == "boolean":
            value = Call("show", [value], "string")
        logs.append(Log(Binary("+", Lit(f"{name} ", "string"), value, "string")))
    return logs + [Log(Lit("end", "string"))]


def called_methods(methods, setup):
    """The methods setup() can reach, in their order (a shrunk program shows no
    method it does not call)."""
    by_name = {m.name: m for m in methods}
    reached, todo = set(), [setup]
    while todo:
        for s in walk_statements(todo.pop().body):
            for top in statement_expressions(s):
                for e in walk_expressions(top):
                    if isinstance(e, Call) and e.name not in reached:
                        reached.add(e.name)
                        todo.append(by_name[e.name])
    return [m for m in methods if m.name in reached]


@st.composite
def programs(draw, limits=LIMITS):
    """A random well-typed program that ends (normally or with a fault) within the
    reference model's limits."""
    ctx = Context()
    globals_ = draw(global_variables(ctx))
    methods = [show_method()]
    ctx.methods.append(methods[0])
    names = itertools.count()
    for _ in range(draw(ints(1, 2))):
        methods.append(draw(predicate(ctx, f"p{next(names)}")))
        ctx.methods.append(methods[-1])
    for _ in range(draw(ints(1, 2))):
        methods.append(draw(effect_method(ctx, f"f{next(names)}")))
        ctx.methods.append(methods[-1])
    if draw(BOOLEANS):
        methods.append(draw(recursive_method(ctx, f"r{next(names)}")))
        ctx.methods.append(methods[-1])
    for _ in range(draw(ints(0, 3))):
        methods.append(draw(helper_method(ctx, f"m{next(names)}")))
        ctx.methods.append(methods[-1])
    setup = Method("void", "setup", [], [], role="setup")
    ctx.method, ctx.scopes, ctx.retired = setup, [{}], []
    ctx.loop_depth, ctx.max_loop_depth = 0, 2
    # two lists: Hypothesis draws a list at its shortest so often that one
    # setup() in three would be a single statement
    body = draw(statements(ctx, 3, 1, 10)) + draw(statements(ctx, 3, 0, 10))
    setup.body = body + draw(calls_of_every_method(ctx)) + _final_logs(globals_)
    methods = called_methods(methods, setup)
    program = Program(globals_, [*methods, setup, Method("void", "loop", [], [], role="loop")])
    program.number_lines()    # the lines the model reports faults at
    try:
        program.outcome = run_model(program, limits)
    except TooBig:
        assume(False)
    return program
