"""The target-neutral program one target generates from (built by lower.py).

Everything a generator needs is decided here: final identifier names (after
collision renaming), which metamethods and helpers are reachable, which calls a
target lacks (already dropped or replaced by a default), constant int arithmetic
folded, `!&&`/`!||` expanded, int-to-string conversions made explicit, 32-bit
wrapping made explicit where the target's ints do not wrap (int_wrapping.py), and
side effects ordered left to right where the target's compiler would not
(operand_order.py). Generators only choose spelling and layout.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from commonlang.robots.model import (
    Constant,
    Helper,
    Import,
    MetamethodImpl,
    NativeCode,
    Parameter,
    RobotConfiguration,
    RobotKind,
)

# ----- expressions ------------------------------------------------------------


@dataclass
class Const:
    type: str
    value: int | bool | str


@dataclass
class Default(Const):
    """The value a call to a metamethod this robot lacks evaluates to
    (docs/language.md#missing-metamethods); a traced program also reports that it was used."""

    metamethod: str = ""


@dataclass
class Var:
    name: str
    type: str


@dataclass
class Call:
    name: str
    args: list[Expression]
    type: str
    meta: bool          # a metamethod (native body) rather than a user method


@dataclass
class Unary:
    op: str             # '-' or '!'
    operand: Expression
    type: str


@dataclass
class Binary:
    op: str             # '+' on strings is concatenation
    left: Expression
    right: Expression
    type: str
    # '/' and '%' whose divisor may be 0 (a fault) or -1 (INT32_MIN / -1 wraps): the
    # script line the fault reports; 0 when the divisor is a constant that is neither
    line: int = 0


@dataclass
class Wrap:
    """An int result that may leave 32 bits, wrapped into them (two's complement)."""

    operand: Expression
    type: str = "int"


@dataclass
class ToString:
    """An int used where a string is needed (string concatenation)."""

    operand: Expression
    type: str = "string"


# ----- statements --------------------------------------------------------------


@dataclass
class Declare:
    name: str
    type: str
    init: Expression    # always present: a declaration without one gets the default
    line: int = 0


@dataclass
class Assign:
    name: str
    op: str             # '=', '+=', '-=', '*=', '/='
    value: Expression
    type: str
    line: int = 0
    wraps: bool = False  # `+=`/`-=` of a constant: bring the result back into 32 bits


@dataclass
class Increment:
    name: str
    delta: int          # +1 or -1
    line: int = 0
    wraps: bool = False  # the target must bring the result back into 32 bits


@dataclass
class Evaluate:
    call: Call
    line: int = 0


@dataclass
class If:
    condition: Expression
    then: list[Statement]
    otherwise: list[Statement] | None     # a list holding one If renders as else-if
    line: int = 0


@dataclass
class While:
    condition: Expression
    body: list[Statement]
    line: int = 0


@dataclass
class For:
    init: Statement | None
    condition: Expression | None    # None = forever
    step: Statement | None
    body: list[Statement]
    line: int = 0


@dataclass
class Omitted:
    """A call statement to a metamethod this robot lacks, left out
    (docs/language.md#missing-metamethods); only a traced program says it was skipped."""

    metamethod: str
    line: int = 0


@dataclass
class Idle:
    """Lets time pass doing nothing: the loop of a script without loop()
    (docs/language.md#loop-and-setup). Each language spells it; one where a busy loop
    would hold the processor (or a simulator's virtual clock) waits."""

    line: int = 0


@dataclass
class Break:
    """Leaves the innermost loop (only lowering makes these: CommonLang has no break)."""

    line: int = 0


@dataclass
class Return:
    value: Expression | None
    line: int = 0


@dataclass
class Block:
    body: list[Statement]
    line: int = 0


# ----- program -------------------------------------------------------------------


@dataclass
class Function:
    name: str
    return_type: str
    params: list[tuple[str, str]]       # (name, type)
    body: list[Statement]
    line: int = 0
    globals_written: list[str] = field(default_factory=list)


@dataclass
class GoalRuntime(Function):
    """A function the back end writes itself: the robot's goals (docs/language.md
    §14). `part` 'achieve' runs goal N's plan, watches it and replans (returns
    whether the goal holds); 'observe' sets what the robot believes of fact N. The
    first one a writer meets also brings the tables and the search they share.
    `tables` is a planning.goal_tables.GoalTables (the same for every target of a
    script); `act` and `say` are the final names of the generated functions that
    call an action's metamethod and Log."""

    tables: object = None
    part: str = "achieve"
    act: str = ""
    say: str = ""
    # part 'serve' (goals at run time): the names of the members that subscribe and
    # publish an answer (planning/goal_requests.py)
    listen: str = ""
    answer: str = ""


@dataclass
class Program:
    """One script for one target pair."""

    script: str
    source_file: str            # as given on the command line (for the header)
    source_path: str            # absolute, for #line directives
    kind: RobotKind
    config: RobotConfiguration
    imports: list[Import]
    constants: list[Constant]
    parameters: list[tuple[Parameter, int | bool | str | None]]  # with its build-time value
    helpers: list[Helper]               # reachable only, in file order
    metamethods: list[MetamethodImpl]   # reachable only, in declaration order
    globals: list[Declare]
    setup: Function             # robot setup code runs first, then this body
    loop: Function
    functions: list[Function]   # the other user methods, in source order
    runtime: set[str]           # runtime helpers used: 'c_div', 'c_mod', 'fault', 'wrap'
    fault: NativeCode | None = None     # what the kind runs on a fault

    def natives(self) -> list[NativeCode]:
        """The robot files' code this program holds, in the order it is written: the
        kind's globals, setup and main, the helpers and metamethods it uses, the fault
        handler (empty pieces left out). Back ends check and locate by it."""
        found = [self.kind.globals, self.kind.setup, self.kind.main]
        found += [helper.code for helper in self.helpers]
        found += [metamethod.body for metamethod in self.metamethods]
        found.append(self.fault)
        return [code for code in found if isinstance(code, NativeCode) and code.text.strip()]


# what an expression or a statement of a function body is (for the annotations)
Expression = Const | Var | Call | Unary | Binary | Wrap | ToString
Statement = (Declare | Assign | Increment | Evaluate | If | While | For | Omitted | Idle
             | Break | Return | Block)
