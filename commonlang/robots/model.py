"""Robot kinds and robot configurations, as loaded from their XML files.

A robot kind is generic for all robots of that kind (target, imports, globals, setup
code, the metamethods it implements); a robot configuration is one concrete robot of
a kind (helper functions and named constants for its pins and ports). Native code
is kept as `NativeCode`: the text plus where it came from, so generated code and
compiler messages can point back at the XML line.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from commonlang.diagnostics import CompileError
from commonlang.frontend.syntax import signature_text


class RobotFileError(CompileError):
    """A robot kind or configuration file that cannot be used: its diagnostics."""


@dataclass(frozen=True)
class NativeCode:
    """A piece of native code from an XML file; `line` is where its text starts."""

    text: str
    file: str
    line: int


@dataclass(frozen=True)
class Import:
    module: str                 # 'Arduino.h', 'time', 'ev3dev2.motor'
    names: tuple = ()           # Python 'from module import names'
    alias: str = ""             # Python 'import module as alias'
    line: int = 0               # of the <import> in the kind's file (0: made by colc)

    @property
    def bound_name(self):
        """The name a plain import binds in Python."""
        return self.alias or self.module.split(".")[0]


@dataclass(frozen=True)
class ParamRole:
    """What a metamethod argument means (a `role` on its <param>), so that a
    constant argument can be checked at compile time: 'mqtt-filter' or
    'mqtt-topic', with the most bytes the robot takes (a number, or the name of an
    int constant of the configuration), or None for no limit of its own."""

    role: str
    max_length: str | None
    file: str
    line: int


@dataclass(frozen=True)
class FactDecl:
    """A <fact> of a robot kind's <world>: a relation between world objects of the
    given types (`placed(item, room)`), or a plain condition (no types)."""

    name: str
    types: tuple
    doc: str
    file: str
    line: int
    # of="robot": a fact about the robot itself (where it is, what it carries);
    # a team plan gives each robot its own copy of it (commonlang/planning/team.py)
    of_robot: bool = False


@dataclass(frozen=True)
class FactUse:
    """A fact in an action, over the metamethod's parameter names."""

    name: str
    params: tuple

    def __str__(self):
        return f"{self.name}({', '.join(self.params)})"


@dataclass(frozen=True)
class ActionDecl:
    """The <action> of a metamethod: preconditions and effects for planning."""

    pre: tuple                  # FactUse
    add: tuple
    delete: tuple
    fail_add: tuple = ()        # what holds instead when a can-fail action failed
    fail_delete: tuple = ()
    cost: int = 1
    can_fail: bool = False
    file: str = ""
    line: int = 0
    forget_ms: int = 0          # what a failure taught expires after this (0: never)

    def same_as(self, other) -> bool:
        """Whether two kinds declare the same action (where it is written aside)."""
        keys = ("pre", "add", "delete", "fail_add", "fail_delete", "cost", "can_fail",
                "forget_ms")
        return all(getattr(self, k) == getattr(other, k) for k in keys)


@dataclass
class MetamethodImpl:
    """A robot kind's implementation of one metamethod."""

    name: str
    return_type: str
    params: list                # [(type, name)]
    body: NativeCode
    doc: str
    file: str
    line: int
    roles: dict = field(default_factory=dict)     # parameter index -> ParamRole
    objects: dict = field(default_factory=dict)   # parameter index -> world object type
    action: ActionDecl | None = None           # planning: preconditions, effects
    # indexes of the string parameters a C++ body takes as C text (pass="text" on
    # the <param>: a literal's characters in flash, or a RAM text), never a String
    texts: frozenset = frozenset()

    @property
    def signature(self):
        return signature_text(self.return_type, self.name, [t for t, _ in self.params])

    @property
    def named_signature(self):
        """The signature with parameter names, e.g. `void MoveForward(int time)`."""
        params = ", ".join(f"{t} {n}" for t, n in self.params)
        return f"{self.return_type} {self.name}({params})"

    @property
    def declaration(self):
        """The declaration a script puts in metamethodscollection to call it."""
        return f"meta {self.named_signature};"


@dataclass
class Helper:
    """A native function (or other top-level definition) metamethods may use."""

    name: str
    code: NativeCode
    line: int = 0               # of the <helper> element


@dataclass
class Constant:
    """An <assign>: a named constant of the generated program."""

    name: str
    type: str                   # int, boolean, string, native
    value: object               # int, bool, str; native: the verbatim expression
    file: str
    line: int


@dataclass(frozen=True)
class Parameter:
    """A <parameter> of a robot kind: a value the build (or, on Python targets,
    the environment at run time) supplies, e.g. a broker address."""

    name: str
    type: str                   # int, boolean, string
    default: str | None
    required: bool
    doc: str
    file: str
    line: int
    # certificates or private-key: the value names a PEM file whose text the
    # program holds (pem_files.py); "" for an ordinary value
    embed: str = ""


@dataclass(frozen=True)
class Setting:
    """A <setting> of a robot kind: a constant each configuration must assign, of a
    type and (int) within a range or (string) one of some values."""

    name: str
    type: str                   # int, boolean, string, native
    minimum: int | None
    maximum: int | None
    one_of: tuple               # allowed string values; empty: any
    doc: str
    file: str
    line: int


@dataclass
class RobotKind:
    name: str
    target: str
    file: str
    doc: str = ""
    extension: str | None = None
    board: str | None = None
    imports: list = field(default_factory=list)
    parameters: list = field(default_factory=list)
    settings: list = field(default_factory=list)        # of Setting
    globals: NativeCode | None = None
    setup: NativeCode | None = None
    main: NativeCode | None = None
    fault: NativeCode | None = None     # stops the robot before a fault is reported
    metamethods: dict = field(default_factory=dict)     # name -> MetamethodImpl
    helpers: list = field(default_factory=list)
    facts: dict = field(default_factory=dict)           # name -> FactDecl (<world>)


@dataclass
class RobotConfiguration:
    name: str
    kind: str
    file: str
    line: int
    doc: str = ""
    constants: list = field(default_factory=list)
    helpers: list = field(default_factory=list)


@dataclass
class Robot:
    """One target pair resolved: a kind and one configuration of it."""

    kind: RobotKind
    config: RobotConfiguration

    @property
    def helpers(self):
        return self.kind.helpers + self.config.helpers
