"""A team script (its world block declares `robot` objects, commonlang/planning/team.py):
checked, its goals planned once over all its robots, and each robot's part of the
plan written as a CommonLang program of its own, hand-overs as Publish and a wait
on ReceivedMessage. `colc plan FILE -o DIR` writes those programs; `colc build`
builds each of them like any script.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from commonlang.frontend import syntax as s
from commonlang.planning import onboard
from commonlang.planning.domain import Domain, fact_text
from commonlang.planning.goal_statements import goal_statements, place, replace_goals, stopped_error
from commonlang.planning.goal_tables import flash_needed, ram_needed
from commonlang.planning.solve import DEFAULT_TIMEOUT_S, PlanningStopped, Unreachable
from commonlang.planning.team import ROBOT, Member, TeamError, TeamPlan, own_facts, plan_team
from commonlang.planning.teamcheck import ModelCheck, model_check
from commonlang.planning.teamprogram import PREFIX, robot_members
from commonlang.planning.teamrepair import PartRepairs, part_repairs
from commonlang.robots.model import FactDecl

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.robots.model import Robot

# what a generated program calls besides the actions, with the signatures the
# messaging robot files give them (examples/Messages.commonlang)
MESSAGING = {
    "StartConnection": "meta void StartConnection();",
    "Subscribe": "meta void Subscribe(string topic);",
    "Publish": "meta void Publish(string topic, string message);",
    "ReceivedMessage": "meta boolean ReceivedMessage(string message);",
    "Delay": "meta void Delay(int time);",
}


@dataclass
class TeamPlans:
    script: str
    members: list[Member]
    objects: dict[str, str]         # name -> type
    goals: list[tuple[int, str, TeamPlan]] = field(default_factory=list)  # line, text, plan
    checks: list[ModelCheck] = field(default_factory=list)     # per goal
    # robot -> the steps of its part it replans on board when they fail
    repairs: dict[str, PartRepairs] = field(default_factory=dict)


def is_team(script: s.Script) -> bool:
    """A world block with `robot` objects naming robots the script targets (a
    `robot` object naming none of them is the error of an unknown object type, as
    in a script without a team)."""
    configs = {p.config for p in script.targets}
    return any(g.type == ROBOT and configs & set(g.names)
               for w in script.worlds[:1] for g in w.objects)


def _error(reporter, file, node, col, length, message, notes=(), *, code):
    reporter.error(message, file, node.line, col, length, notes=list(notes), code=code)


def team_members(script: s.Script, collection: Iterable[s.MetamethodDecl],
                 robots: Mapping[tuple[str, str], Robot], reporter: Reporter, file: str
                 ) -> list[Member] | None:
    """One Member per target pair named by a `robot` object of the world block."""
    declared = {m.name for m in collection}
    names = [n for g in script.worlds[0].objects if g.type == ROBOT for n in g.names]
    members, ok = [], True
    for pair in script.targets:
        robot = robots.get((pair.kind, pair.config))
        if robot is None:
            return None
        if pair.config not in names:
            _error(reporter, file, pair, pair.config_col, len(pair.config),
                   f"robot '{pair.config}' of team script '{script.name}' is not a "
                   "`robot` object of its world block",
                   [f"declare it: robot {', '.join(names + [pair.config])};"], code="E0614")
            ok = False
            continue
        kind = robot.kind
        actions = {n: (m, m.action) for n, m in kind.metamethods.items()
                   if m.action and n in declared}
        members.append(Member(pair.config, kind.name, Domain(dict(kind.facts), actions,
                                                             [kind.name])))
    for group in script.worlds[0].objects:
        if group.type != ROBOT:
            continue
        for name, col in zip(group.names, group.name_cols):
            if name not in {m.robot for m in members} and \
                    name not in {p.config for p in script.targets}:
                _error(reporter, file, group, col, len(name),
                       f"robot '{name}' is not one of the robots script '{script.name}' "
                       "targets", code="E0615")
                ok = False
    return members if ok else None


def _check_fact(fact, facts, own, objects, reporter, file):
    decl = facts.get(fact.name)
    if decl is None:
        _error(reporter, file, fact, fact.col, len(fact.name), f"unknown fact '{fact.name}'",
               [f"the robots' facts: {', '.join(sorted(facts))}"], code="E0610")
        return None
    types = ((ROBOT,) if fact.name in own else ()) + tuple(decl.types)
    if len(fact.args) != len(types):
        _error(reporter, file, fact, fact.col, len(fact.name),
               f"fact '{fact.name}' takes {len(types)} object(s) in a team "
               f"({', '.join(types) or 'none'}), not {len(fact.args)}",
               [f"{fact.name}({', '.join(types)})"
                + ("; it is about one robot, which comes first" if fact.name in own else "")],
               code="E0611")
        return None
    for name, col, wanted in zip(fact.args, fact.arg_cols, types):
        if objects.get(name) != wanted:
            what = f"is a {objects[name]}" if name in objects else "is no world object"
            _error(reporter, file, fact, col, len(name),
                   f"'{name}' {what}, but fact '{fact.name}' wants a {wanted} there", code="E0613")
            return None
    return (fact.name, tuple(fact.args))


def plan_team_script(program: s.Program, script: s.Script,
                     statements: Sequence[s.Achieve | s.AchieveExpr | s.Observe],
                     robots: Mapping[tuple[str, str], Robot], reporter: Reporter,
                     seconds: float | None = None,
                     board_memory: Callable[[str, str], tuple[int, int] | None] | None = None
                     ) -> TeamPlans | None:
    """The team's plans, checked; None when something was reported.
    `board_memory(target, board)`: (flash, RAM) bytes of a board, or None when it
    cannot tell (without it, a robot's repairs are not sized against its board)."""
    file = program.file
    members = team_members(script, program.metamethods, robots, reporter, file)
    if members is None:
        return None
    facts: dict[str, FactDecl] = {}
    for m in members:
        for name, f in m.domain.facts.items():
            facts.setdefault(name, f)
    own = own_facts(members)
    objects = {n: g.type for g in script.worlds[0].objects for n in g.names}
    initial = {_check_fact(f, facts, own, objects, reporter, file)
               for f in script.worlds[0].facts}
    if None in initial:
        return None
    declared = {m.name: m.signature for m in program.metamethods}
    missing = [text for name, text in MESSAGING.items() if name not in declared]
    if missing:
        _error(reporter, file, script, script.name_col or script.col, len(script.name),
               f"team script '{script.name}' needs the messaging metamethods for its "
               "hand-overs", ["declare them in the metamethodscollection: " +
                              " ".join(missing)], code="E0616")
        return None
    plans = TeamPlans(script.name, members, objects)
    state = frozenset(initial)
    for statement in statements:
        if not isinstance(statement, s.Achieve):
            _error(reporter, file, statement, statement.col, len("observe"),
                   "a team script cannot observe facts yet: its plan is made once, at "
                   "compile time", code="E0617")
            return None
        in_goal = [_check_fact(f, facts, own, objects, reporter, file) for f in statement.facts]
        if None in in_goal:                 # (reported)
            return None
        goal = frozenset(f for f in in_goal if f is not None)
        why = ("no sequence of its robots' actions makes "
               f"{', '.join(fact_text(f) for f in sorted(goal))} true")
        try:
            plan = plan_team(members, objects, state, goal, name=script.name, seconds=seconds)
        except TeamError as error:
            _error(reporter, file, script, script.col, len("script"), str(error), code="E0618")
            return None
        except PlanningStopped as stopped:
            stopped_error(reporter, file, statement, seconds or DEFAULT_TIMEOUT_S, stopped)
            return None
        except Unreachable as proven:
            plan, why = None, proven.why()
        if plan is None:
            _error(reporter, file, statement, statement.col, len("achieve"),
                   f"this goal cannot be reached by the team: {why}",
                   [f"planned from: {', '.join(fact_text(f) for f in sorted(state))}"],
                   code="E0602")
            return None
        plans.goals.append((statement.line, " && ".join(fact_text(f) for f in sorted(goal)),
                            plan))
        state = plan.end
    # what each robot can repair of its part depends on all the goals (a repair
    # must leave what the later goals need), and the model check on that
    logs = "Log" in declared
    plans.repairs = {m.robot: part_repairs(plans, m.robot, logs) for m in members}
    if board_memory is not None:
        _fit_repairs(plans, script, robots, board_memory, reporter, file)
    for number, (statement, (_, _, plan)) in enumerate(zip(statements, plans.goals), 1):
        repairable = frozenset(r.step for p in plans.repairs.values() for r in p.repairs
                               if r.goal == number)
        check = model_check(plan, number, statement, reporter, file, repairable)
        if not check.holds:
            return None
        plans.checks.append(check)
    return plans


def _fit_repairs(plans, script, robots, board_memory, reporter, file):
    """A robot's on-board repair may take at most half of its board's flash and RAM,
    as a single robot's goals (E0603); one that does not fit is left out with a
    warning, and a failed step of that robot is a team failure at once."""
    world = script.worlds[0]
    for pair in script.targets:
        repairs = plans.repairs.get(pair.config)
        kind = robots[(pair.kind, pair.config)].kind
        if repairs is None or repairs.tables is None or not kind.board:
            continue
        memory = board_memory(kind.target, kind.board)
        if memory is None:
            continue
        for what, (needed, how), size in (("flash", flash_needed(repairs.tables), memory[0]),
                                          ("RAM", ram_needed(repairs.tables), memory[1])):
            if size and needed > size // 2:
                reporter.warning(
                    f"{pair.config}'s on-board repair would need about {needed} bytes of "
                    f"{what}, more than half of the {size} bytes of board '{kind.board}': "
                    "it is built without it", file, world.line, world.col, len("world"),
                    notes=[how, f"a failed step of {pair.config} is then a team failure at "
                           "once; fewer objects or ways make its tables smaller",
                           "docs/language.md#team-repairs"], code="W0652")
                plans.repairs[pair.config] = PartRepairs(pair.config)
                break


def expand_team(program, script, plans, statements) -> list:
    """The scripts a team script becomes, one per robot: the team script's own
    variables and methods, its `achieve`s calling that robot's part of each
    plan, its setup connecting to the team's broker first."""
    import copy

    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import SourceFile

    numbers: dict[int, int] = {}        # id(statement) -> its goal's number
    for statement in statements:
        numbers[id(statement)] = len(numbers) + 1
    world = script.worlds[0]
    declared = {m.name for m in program.metamethods}
    scripts = []
    for member in plans.members:
        mine = copy.deepcopy(script)
        mine.name = f"{script.name}_{member.robot}"
        mine.name_in_source = script.name      # what the editor finds in the file
        mine.targets = [p for p in mine.targets if p.config == member.robot]
        mine.worlds = []
        repairs = plans.repairs.get(member.robot)
        members = robot_members(plans, member.robot, logs="Log" in declared, repairs=repairs)
        tables = repairs.tables if repairs is not None else None
        if tables is not None:
            # the on-board replanning of its repairable steps, as a single robot's goals
            members += onboard.members(tables)
            mine.goal_hooks = onboard.GoalHooks(tables)
        body = f"script P targets (A, B) {{\n{members}}}\nmetamethodscollection {{\n}}\n"
        generated = parse(SourceFile(program.file, body)).scripts[0]
        for node in generated.globals + generated.methods:
            _place(node, world.line, world.col)
            node.generated = True
        mine.globals.extend(generated.globals)
        mine.methods.extend(generated.methods)
        if tables is not None:
            # a repair's every step first serves the team: the robot keeps answering
            # and resending its hand-overs while it drives a detour
            _method(mine, program.file, onboard.ACT, world).body.statements.insert(
                0, _call(f"{PREFIX}serve", world))
        _method(mine, program.file, "setup", world).body.statements.insert(
            0, _call(f"{PREFIX}connect", world))
        # every loop() pass answers the hand-overs that arrive after this robot's
        # part is done (a copy whose acknowledgement was lost)
        _method(mine, program.file, "loop", world).body.statements.insert(
            0, _call(f"{PREFIX}serve", world))
        _replace_achieves(mine, list(statements), numbers, script)
        scripts.append(mine)
    return scripts


def _replace_achieves(mine, statements, numbers, original):
    """In the copy, each achieve becomes the call of this robot's part of its plan
    (the copy's statements stand where the original's do: found by position)."""

    copies = goal_statements(mine)
    replacements = {}
    for statement in copies:
        number = next(numbers[id(o)] for o in statements
                      if (o.line, o.col) == (statement.line, statement.col))
        call = s.Call(statement.line, statement.col, f"{PREFIX}achieve_{number}", [])
        replacements[statement] = s.CallStmt(statement.line, statement.col, call)
        replacements[statement].generated = True

    replace_goals(mine, replacements)


def _call(name, world):
    call = s.CallStmt(world.line, world.col, s.Call(world.line, world.col, name, []))
    call.generated = True
    return call


def _method(script, file, name, world):
    """The script's `name()` (setup or loop), an empty generated one if it has none."""
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import SourceFile

    found = next((m for m in script.methods if m.name == name), None)
    if found is None:
        found = parse(SourceFile(file, f"script P targets (A, B) {{\n    void {name}() {{\n"
                                 "    }\n}\nmetamethodscollection {\n}\n")).scripts[0].methods[0]
        _place(found, world.line, world.col)
        found.generated = True
        script.methods.insert(0 if name == "setup" else len(script.methods), found)
    return found


def _place(node, line, col):

    place(node, line, col)
