"""The CommonLang syntax tree: what a .commonlang file says, with positions.

The parser (parser.py) builds these nodes from the textX model; the checker fills in
`type` on expressions and `symbol` / `callee` on references. Every node carries a
1-based `line` and `col` so any stage can point at it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

INT, BOOLEAN, STRING, VOID = "int", "boolean", "string", "void"

# a fact about named world objects, as planning grounds it: (fact name, (object, ...))
GroundFact = tuple[str, tuple[str, ...]]


def _unset() -> None:
    return None


# What the checker fills in later (`type`, `symbol`, ...) is a field set to None by
# __init__ (a default_factory, not a class-level default), so that every node of a
# class has the same attributes from the start and CPython keeps their instance
# dicts key-sharing; an attribute added later gives each node a dict of its own,
# which for a 10,000-line script cost 5 MB of peak memory.
@dataclass(eq=False)
class Node:
    line: int
    col: int
    # made by the compiler (goals and tasks), not written in the file (see generated());
    # a class attribute, not a field: only the nodes it makes carry one of their own
    generated = False


@dataclass(eq=False)
class Symbol:
    """A variable, as the checker resolves a name to it: a script global, a method
    parameter or a local (what `symbol` of a reference or declaration is)."""

    name: str
    type: str
    role: str                  # 'global', 'param', 'local'
    line: int
    col: int


# ----- expressions ------------------------------------------------------------

@dataclass(eq=False)
class Expr(Node):
    type: str | None = field(default_factory=_unset, init=False)
    # constant_eval's memo of this subtree's value, (value,), or why it has none: its
    # NotConstant or ConstantError
    constant: tuple[int | bool | str] | Exception | None = \
        field(default_factory=_unset, init=False, repr=False)


@dataclass(eq=False)
class IntLiteral(Expr):
    value: int
    length: int = 1


@dataclass(eq=False)
class BoolLiteral(Expr):
    value: bool


@dataclass(eq=False)
class StringLiteral(Expr):
    value: str
    length: int = 2


@dataclass(eq=False)
class VarRef(Expr):
    name: str
    symbol: Symbol | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class Call(Expr):
    name: str
    args: list[Expr]
    # set by the checker: a Method (user) or a MetamethodDecl (meta)
    callee: Method | MetamethodDecl | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class Unary(Expr):
    op: str          # '-' or '!'
    operand: Expr


@dataclass(eq=False)
class Binary(Expr):
    op: str          # one of expressions.BINARY_PRECEDENCE
    left: Expr
    right: Expr
    op_line: int = 0
    op_col: int = 0


# ----- statements ------------------------------------------------------------

@dataclass(eq=False)
class VarDecl(Node):
    type: str
    name: str
    init: Expr | None
    name_col: int = 0
    symbol: Symbol | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class Assign(Node):
    target: str
    op: str          # '=', '+=', '-=', '*=', '/='
    value: Expr
    symbol: Symbol | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class Increment(Node):
    target: str
    op: str          # '++' or '--'
    symbol: Symbol | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class CallStmt(Node):
    call: Call


@dataclass(eq=False)
class Block(Node):
    statements: list[Node]
    end_line: int = 0
    end_col: int = 0


@dataclass(eq=False)
class If(Node):
    condition: Expr
    then: Block
    otherwise: If | Block | None


@dataclass(eq=False)
class While(Node):
    condition: Expr
    body: Block


@dataclass(eq=False)
class For(Node):
    init: Node | None
    condition: Expr | None
    step: Node | None
    body: Block


@dataclass(eq=False)
class Return(Node):
    value: Expr | None


# ----- goals and tasks (commonlang/planning) ------------------------------------

@dataclass(eq=False)
class Fact(Node):
    """`name(arg, ...)`: a fact about world objects; `arg_cols` are the columns of
    the arguments (a fact never spans lines in what the checks point at)."""

    name: str
    args: list[str]             # object names
    arg_cols: list[int] = field(default_factory=list)


@dataclass(eq=False)
class Achieve(Node):
    """`achieve fact && fact ...;`: make the conjunction true (a goal)."""

    facts: list[Fact]
    # set by planning: the facts grounded (None after an error in one), and the
    # goal's number once a plan reaches it
    ground: frozenset[GroundFact] | None = field(default_factory=_unset, init=False)
    number: int | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class AchieveExpr(Expr):
    """`achieve fact && fact ...` as a boolean expression, `if (!achieve f(a)) ...`:
    make the conjunction true; true when it holds, false when the robot gave it up."""

    facts: list[Fact]
    # set by planning, as on an Achieve
    ground: frozenset[GroundFact] | None = field(default_factory=_unset, init=False)
    number: int | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class Observe(Node):
    """`observe fact;` / `observe !fact;`: a sensor found the fact true / false."""

    fact: Fact
    holds: bool
    # set by planning: the fact grounded (None after an error in it)
    ground: GroundFact | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class WorldObjects(Node):
    """`room hall, kitchen;` in a world block."""

    type: str
    names: list[str]
    name_cols: list[int] = field(default_factory=list)


@dataclass(eq=False)
class World(Node):
    """`world { objects and initial facts }` in a script."""

    objects: list[WorldObjects]
    facts: list[Fact]           # true at the start
    goal_topics: list[GoalTopic] = field(default_factory=list)


@dataclass(eq=False)
class GoalTopic(Node):
    """`goals from "robots/ev3/goals";` in a world block: where goals arrive at run
    time; `topic` is a StringLiteral (its position is the string's)."""

    topic: StringLiteral


# ----- declarations -----------------------------------------------------------

@dataclass(eq=False)
class Param(Node):
    type: str
    name: str
    symbol: Symbol | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class Method(Node):
    return_type: str
    name: str
    params: list[Param]
    body: Block
    name_col: int = 0


@dataclass(eq=False)
class GlobalVar(Node):
    type: str
    name: str
    init: Expr | None
    name_col: int = 0
    symbol: Symbol | None = field(default_factory=_unset, init=False)


@dataclass(eq=False)
class TargetPair(Node):
    kind: str
    config: str
    kind_col: int = 0
    config_col: int = 0


@dataclass(eq=False)
class Script(Node):
    name: str
    targets: list[TargetPair]
    globals: list[GlobalVar]
    methods: list[Method]
    name_col: int = 0
    worlds: list[World] = field(default_factory=list)      # one is allowed


@dataclass(eq=False)
class MetamethodDecl(Node):
    return_type: str
    name: str
    params: list[Param]
    name_col: int = 0

    @property
    def signature(self) -> str:
        return signature_text(self.return_type, self.name, [p.type for p in self.params])


@dataclass(eq=False)
class Program(Node):
    file: str
    scripts: list[Script]
    metamethods: list[MetamethodDecl]


def generated(node: object) -> bool:
    """Whether the compiler made this member or statement (goals and tasks,
    commonlang/planning): it is checked and compiled, but an editor shows no
    names of it, as nothing of it is written in the file."""
    return isinstance(node, Node) and node.generated


def signature_text(return_type: str, name: str, param_types: Iterable[str]) -> str:
    """A signature as a person writes it, e.g. `void MoveForward(int)`."""
    return f"{return_type} {name}({', '.join(param_types)})"


def expression_end(expr: Expr) -> tuple[int, int]:
    """(line, column) just after an expression, as far as the tree tells: a call is
    taken to close right after its last argument (or its name's `()`), and the
    parentheses around a sub-expression are not in the tree."""
    if isinstance(expr, Binary):
        return expression_end(expr.right)
    if isinstance(expr, Unary):
        return expression_end(expr.operand)
    if isinstance(expr, Call):
        if expr.args:
            line, col = expression_end(expr.args[-1])
            return line, col + 1
        return expr.line, expr.col + len(expr.name) + 2
    if isinstance(expr, VarRef):
        return expr.line, expr.col + len(expr.name)
    if isinstance(expr, BoolLiteral):
        return expr.line, expr.col + (4 if expr.value else 5)
    return expr.line, expr.col + getattr(expr, "length", 1)


def expression_length(expr: Expr) -> int:
    """How many characters to underline for an expression: all of it when it is on
    one line, else its first character."""
    line, col = expression_end(expr)
    return col - expr.col if line == expr.line and col > expr.col else 1
