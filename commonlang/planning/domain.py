"""The planning domain of a script: facts and actions from its robot kinds, objects
and initial facts from its `world` block, grounded over those objects.

Facts come from each kind's <world>; actions are the metamethods the script's
metamethodscollection declares and its kinds implement with an <action>. All kinds
of one script must agree on them, since one script is one behaviour and one plan
for every robot it targets. Every problem is reported at its place in the script.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from commonlang.frontend.syntax import GroundFact  # (fact name, (object name, ...))
from commonlang.robots.model import ActionDecl, FactDecl, MetamethodImpl

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.frontend import syntax as s

# what holds at one moment: a set of ground facts
State = frozenset[GroundFact]


def _a(word) -> str:
    return ("an " if word[:1].lower() in "aeiou" else "a ") + word


def fact_text(fact: GroundFact) -> str:
    """`placed(cup, office)`, as a script writes it."""
    return f"{fact[0]}({', '.join(fact[1])})"


@dataclass
class Domain:
    """What a script's robots know how to do."""

    facts: dict[str, FactDecl]
    actions: dict[str, tuple[MetamethodImpl, ActionDecl]]   # by metamethod name
    kinds: list[str]            # the robot kinds it came from


@dataclass
class World:
    """A script's world block, checked."""

    objects: dict[str, str]     # name -> type, in declaration order
    initial: State
    line: int = 0
    col: int = 0

    def number(self, name: str) -> int:
        """The int an object is passed to a metamethod as (its declaration order)."""
        return list(self.objects).index(name)


@dataclass(frozen=True)
class GroundAction:
    """One metamethod call with its objects, as a plan step."""

    index: int
    metamethod: str
    args: tuple[str, ...]       # object names
    numbers: tuple[int, ...]    # the ints passed
    pre: State
    add: State
    delete: State
    fail_add: State = frozenset()
    fail_delete: State = frozenset()
    cost: int = 1
    can_fail: bool = False
    returns: str = "void"

    @property
    def text(self) -> str:
        return f"{self.metamethod}({', '.join(self.args)})"

    def apply(self, state: State) -> State:
        """The state after a successful call (deletes first, then adds, as PDDL)."""
        return (state - self.delete) | self.add


@dataclass
class Grounded:
    """The domain grounded over a world's objects."""

    actions: list[GroundAction]     # those whose static preconditions hold
    dynamic: list[GroundFact]       # what some action or observe statement changes
    static: State                   # what holds and never changes
    observed: set[GroundFact] = field(default_factory=set)


def script_domain(script, collection, robots, reporter, file) -> Domain | None:
    """The domain of one script, or None (with errors) when its kinds disagree."""
    declared = {m.name: m for m in collection}
    facts: dict[str, FactDecl] = {}
    actions: dict[str, tuple[MetamethodImpl, ActionDecl]] = {}
    kinds: list[str] = []
    ok = True
    for pair in script.targets:
        robot = robots.get((pair.kind, pair.config))
        if robot is None or robot.kind.name in kinds:
            continue
        kind = robot.kind
        kinds.append(kind.name)
        for name, fact in kind.facts.items():
            if name in facts and facts[name].types != fact.types:
                reporter.error(f"robot kinds of script '{script.name}' declare fact '{name}' "
                               f"differently: ({' '.join(facts[name].types)}) and "
                               f"({' '.join(fact.types)}) in {kind.name}", file, pair.line,
                               pair.kind_col, len(pair.kind), code="E0604")
                ok = False
            facts.setdefault(name, fact)
        mine = {n: m for n, m in kind.metamethods.items() if m.action and n in declared}
        if len(kinds) == 1:
            actions = {n: (m, m.action) for n, m in mine.items()}
            continue
        for name in sorted(set(actions) | set(mine)):
            if name not in mine or name not in actions or \
                    not mine[name].action.same_as(actions[name][1]):
                reporter.error(f"robot kinds {kinds[0]} and {kind.name} of script "
                               f"'{script.name}' declare action '{name}' differently",
                               file, pair.line, pair.kind_col, len(pair.kind),
                               notes=["a script is one plan for all its robots: give their "
                                      "kinds the same <action> for each metamethod"], code="E0605")
                ok = False
    return Domain(facts, actions, kinds) if ok else None


def check_world(script: s.Script, domain: Domain, reporter: Reporter, file: str) -> World | None:
    """The script's world block, checked against the domain's facts."""
    worlds = script.worlds
    if not worlds:
        return None
    for extra in worlds[1:]:
        reporter.error(f"script '{script.name}' has more than one world block", file,
                       extra.line, extra.col, len("world"),
                       notes=[f"the first is at line {worlds[0].line}"], code="E0606")
    block = worlds[0]
    types = {t for fact in domain.facts.values() for t in fact.types}
    objects: dict[str, str] = {}
    folded: dict[str, str] = {}     # an object's name as PDDL folds it -> as written
    for group in block.objects:
        if group.type not in types:
            reporter.error(f"'{group.type}' is not a type of world object the robots of "
                           f"'{script.name}' know", file, group.line, group.col,
                           len(group.type),
                           notes=[f"types: {', '.join(sorted(types)) or 'none'}"], code="E0607")
            continue
        for name, col in zip(group.names, group.name_cols):
            if name in objects:
                reporter.error(f"world object '{name}' is declared twice", file, group.line,
                               col, len(name), code="E0608")
            elif name.lower() in folded:
                # PDDL does not tell upper from lower case
                reporter.error(f"world objects '{folded[name.lower()]}' and '{name}' differ "
                               "only in case", file, group.line, col, len(name), code="E0609")
            else:
                objects[name] = group.type
                folded[name.lower()] = name
    world = World(objects, frozenset(), block.line, block.col)
    initial = set()
    for fact in block.facts:
        ground = check_fact(fact, domain, world, reporter, file)
        if ground is not None:
            initial.add(ground)
    world.initial = frozenset(initial)
    return world


def check_fact(fact: s.Fact, domain: Domain, world: World, reporter: Reporter, file: str
               ) -> GroundFact | None:
    """A fact of the script as a GroundFact, or None after an error."""
    declared = domain.facts.get(fact.name)
    if declared is None:
        known = ", ".join(sorted(domain.facts)) or "none"
        reporter.error(f"unknown fact '{fact.name}'", file, fact.line, fact.col,
                       len(fact.name), notes=[f"the robots' facts: {known}"], code="E0610")
        return None
    if len(fact.args) != len(declared.types):
        shown = ", ".join(declared.types)
        reporter.error(f"fact '{fact.name}' takes {len(declared.types)} object(s) "
                       f"({shown or 'none'}), not {len(fact.args)}", file, fact.line,
                       fact.col, len(fact.name),
                       notes=[f"{fact.name}({shown})"], code="E0611")
        return None
    ok = True
    for name, col, wanted in zip(fact.args, fact.arg_cols, declared.types):
        if name not in world.objects:
            reporter.error(f"unknown world object '{name}'", file, fact.line, col, len(name),
                           notes=["declare it in the script's world block, e.g. "
                                  f"`{wanted} {name};`"], code="E0612")
            ok = False
        elif world.objects[name] != wanted:
            reporter.error(f"'{name}' is {_a(world.objects[name])}, but fact '{fact.name}' "
                           f"wants {_a(wanted)} there", file, fact.line, col, len(name),
                           code="E0613")
            ok = False
    return (fact.name, tuple(fact.args)) if ok else None


def ground(domain, world, observed=(), observed_true=()) -> Grounded:
    """Every action over every choice of objects of its parameters' types that can
    ever run; facts that no action and no observe statement changes are static
    and decided now, and so are facts that can never hold (false)."""
    by_type: dict[str, list[str]] = {}
    for name, kind in world.objects.items():
        by_type.setdefault(kind, []).append(name)
    candidates = []
    for name in sorted(domain.actions):
        impl, action = domain.actions[name]
        params = [impl.params[i][1] for i in range(len(impl.params))]
        kinds = [impl.objects.get(i) for i in range(len(impl.params))]
        for choice in itertools.product(*(by_type.get(k, []) for k in kinds)):
            binding = dict(zip(params, choice))

            def facts(uses, binding=binding):
                return frozenset((u.name, tuple(binding[p] for p in u.params)) for u in uses)
            candidates.append({
                "metamethod": name, "args": tuple(choice),
                "numbers": tuple(world.number(o) for o in choice), "pre": facts(action.pre),
                "add": facts(action.add), "delete": facts(action.delete),
                "fail_add": facts(action.fail_add), "fail_delete": facts(action.fail_delete),
                "cost": action.cost, "can_fail": action.can_fail, "returns": impl.return_type})
    # what can ever hold: the initial facts, what an observe statement may find
    # true, and what actions can add from there (ignoring what they make false)
    possible = set(world.initial) | set(observed_true)
    grew = True
    while grew:
        grew = False
        for c in candidates:
            if c["pre"] <= possible and not (c["add"] | c["fail_add"]) <= possible:
                possible |= c["add"] | c["fail_add"]
                grew = True
    candidates = [c for c in candidates if c["pre"] <= possible]
    changed = set(observed)
    for c in candidates:
        changed |= c["add"] | c["delete"] | c["fail_add"] | c["fail_delete"]
    static = frozenset(f for f in world.initial if f not in changed)
    actions = [GroundAction(i, **c) for i, c in enumerate(candidates)]
    dynamic = sorted((f for f in changed if f in possible), key=lambda f: (f[0], f[1]))
    return Grounded(actions, dynamic, static, set(observed))
