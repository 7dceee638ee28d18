"""The front-end stage of goals and tasks: plan every `achieve` of a script at
compile time and put what it becomes into the syntax tree, before the checks.

`achieve G;` becomes a call of a generated method that runs G's plan (as
ordinary metamethod calls) and replans on the robot when the world is not as
planned; `observe F;` becomes an assignment of the robot's copy of fact F. Goals
are planned in the order they stand in the file, each from the state the plans
before it leave: a script's task is its goals one after another.

A goal no plan reaches is an error at its `achieve` naming the facts no action
can make true. Programs without world blocks or goals are left as they are.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from commonlang.diagnostics import Reporter
from commonlang.frontend import syntax as s
from commonlang.planning import goal_requests, onboard
from commonlang.planning.domain import (
    Domain,
    Grounded,
    World,
    check_fact,
    check_world,
    fact_text,
    ground,
    script_domain,
)
from commonlang.planning.goal_statements import goal_statements, place, replace_goals, stopped_error
from commonlang.planning.goal_tables import GoalTables, flash_needed, goal_tables, ram_needed
from commonlang.planning.solve import DEFAULT_TIMEOUT_S, PlanningStopped, Unreachable, solve

if TYPE_CHECKING:
    from commonlang.planning.teamscript import TeamPlans
    from commonlang.robots.files import SearchPath
    from commonlang.robots.model import Robot

# `achieve` as a statement and as a condition (`if (!achieve f(a)) ...`)
_ACHIEVES = (s.Achieve, s.AchieveExpr)


@dataclass
class ScriptPlans:
    """What planning made of one script (`colc plan` prints it)."""

    script: str
    domain: Domain
    world: World
    grounded: Grounded
    goals: list[onboard.GoalCode] = field(default_factory=list)
    goal_text: dict[int, str] = field(default_factory=dict)  # number -> the goal as written
    tables: GoalTables | None = None
    depth: int = 0
    flash: tuple[int, str] = (0, "")    # bytes the goal tables need on the robot, and why
    ram: tuple[int, str] = (0, "")      # bytes the plans need on the robot, and why
    board_ram: dict[str, tuple[str, int]] = field(default_factory=dict)    # kind -> (board, bytes)
    board_flash: dict[str, tuple[str, int]] = field(default_factory=dict)  # kind -> (board, bytes)



def uses_goals(program: s.Program) -> bool:
    return any(script.worlds or goal_statements(script) for script in program.scripts)


def planned(program: s.Program, folders: SearchPath, reporter: Reporter,
            plan_timeout_s: float = DEFAULT_TIMEOUT_S
            ) -> tuple[s.Program, dict[str, ScriptPlans | TeamPlans]]:
    """(the program with its goals expanded, script name -> ScriptPlans). A program
    that plans is copied first: the language server keeps the parsed tree to
    reuse its unchanged parts. Each goal may take `plan_timeout_s` to plan."""
    if not uses_goals(program):
        return program, {}
    import copy

    program = copy.deepcopy(program)
    return program, expand_goals(program, folders, reporter, plan_timeout_s=plan_timeout_s)


def expand_goals(program: s.Program, folders: SearchPath, reporter: Reporter,
                 robots: Mapping[tuple[str, str], Robot] | None = None,
                 plan_timeout_s: float = DEFAULT_TIMEOUT_S) -> dict[str, ScriptPlans | TeamPlans]:
    """Plan and expand every script of `program` in place; returns script name ->
    ScriptPlans (a TeamPlans for a team) for the scripts that plan; a team script
    is replaced by one script per robot. Problems go to `reporter`; each goal may
    take `plan_timeout_s` seconds to plan."""
    if not uses_goals(program):
        return {}
    if robots is None:
        from commonlang import targets
        from commonlang.robots.lookup import resolve

        # the checks after this resolve them again and report what is wrong there
        robots = resolve(program, folders, Reporter(), targets.available())
    from commonlang.planning.teamscript import expand_team, is_team

    plans, teams = {}, {}
    for script in program.scripts:
        statements = goal_statements(script)
        if not script.worlds and not statements:
            continue
        before = len(reporter.errors)
        if is_team(script):
            conditions = [n for n in statements if isinstance(n, s.AchieveExpr)]
            for condition in conditions:
                reporter.error("a team script cannot use `achieve` as a condition yet: "
                               "write it as a statement", program.file, condition.line,
                               condition.col, len("achieve"),
                               notes=["docs/language.md#14-goals-and-tasks"], code="E0619")
            if conditions:
                replace_goals(script, {})
                continue
            for world in script.worlds[:1]:
                for goal_topic in world.goal_topics:
                    reporter.error("a team takes no goals at run time yet", program.file,
                                   goal_topic.line, goal_topic.col, len("goals"),
                                   notes=[goal_requests.NOTE], code="E0662")
            team = _plan_team(program, script, statements, robots, reporter, plan_timeout_s)
            if team is not None and len(reporter.errors) == before:
                plans[script.name] = team
                teams[script.name] = expand_team(program, script, team, statements)
            else:
                replace_goals(script, {})
            continue
        result = _plan_script(program, script, statements, robots, reporter, plan_timeout_s)
        replacements = {}
        if result is not None and len(reporter.errors) == before:
            plans[script.name] = result
            replacements = _expand(program, script, result, statements, robots)
        replace_goals(script, replacements)
    if teams:
        # each team script becomes its robots' scripts, which talk over messages
        program.scripts[:] = [mine for script in program.scripts
                              for mine in teams.get(script.name, [script])]
    return plans


def _plan_team(program, script, statements, robots, reporter, seconds):
    from commonlang.planning.teamscript import plan_team_script

    if any((p.kind, p.config) not in robots for p in script.targets):
        return None     # reported by the robot checks
    return plan_team_script(program, script, statements, robots, reporter, seconds,
                            board_memory=_board_memory)


def _plan_script(program, script, statements, robots, reporter, seconds):
    file = program.file
    if not script.worlds:
        first = statements[0]
        reporter.error(f"'{'achieve' if isinstance(first, _ACHIEVES) else 'observe'}' needs "
                       f"a world block in script '{script.name}'", file, first.line,
                       first.col, 7, notes=["declare the objects and the facts that hold "
                                            "at the start: world { room hall; at(hall); }"],
                       code="E0601")
        return None
    if any((p.kind, p.config) not in robots for p in script.targets):
        return None     # reported by the robot checks
    domain = script_domain(script, program.metamethods, robots, reporter, file)
    if domain is None:
        return None
    world = check_world(script, domain, reporter, file)
    topic = goal_requests.goal_topic(script, reporter, file)
    if topic is False or (topic is not None and not goal_requests.check_script(
            script, program, robots, reporter, file)):
        topic = None        # reported; planning goes on to report the rest
    observed, observed_true = set(), set()
    for statement in statements:
        if isinstance(statement, s.Observe):
            fact = check_fact(statement.fact, domain, world, reporter, file)
            if fact is not None:
                observed.add(fact)
                if statement.holds:
                    observed_true.add(fact)
                statement.ground = fact
        else:
            facts = [check_fact(f, domain, world, reporter, file) for f in statement.facts]
            statement.ground = None if None in facts else frozenset(facts)
    grounded = ground(domain, world, observed, observed_true)
    plans = ScriptPlans(script.name, domain, world, grounded)
    state = world.initial
    for statement in statements:
        if not isinstance(statement, _ACHIEVES) or statement.ground is None:
            continue
        goal = statement.ground
        number = len(plans.goals) + 1
        try:
            plan = solve(domain, world, grounded, state, goal, seconds)
        except PlanningStopped as stopped:
            stopped_error(reporter, file, statement, seconds, stopped)
            continue
        except Unreachable as proven:
            plan, why = None, proven.why()
        else:
            why = (f"no sequence of actions makes "
                   f"{', '.join(fact_text(f) for f in sorted(goal))} true together")
        if plan is None:
            reporter.error(f"this goal cannot be reached: {why}", file, statement.line,
                           statement.col, len("achieve"),
                           notes=[f"planned from: {_state_text(state)}"], code="E0602")
            continue
        dynamic_goal = frozenset(f for f in goal if f not in grounded.static)
        plans.goals.append(onboard.GoalCode(number, dynamic_goal, plan, statement.line, goal))
        plans.goal_text[number] = " && ".join(fact_text(f) for f in sorted(goal))
        statement.number = number
        state = plan.end
    forget = {name: action.forget_ms for name, (_, action) in domain.actions.items()}
    requests = None if topic is None else \
        goal_requests.requests_of(topic, domain, world, grounded, script, robots)
    if requests is not None:
        goal_requests.check_payloads(requests, script, robots, reporter, file)
    plans.tables = goal_tables(grounded, world.initial, plans.goals, list(world.objects),
                               _log_available(program, robots, script), forget, requests)
    plans.depth = plans.tables.depth
    plans.flash = flash_needed(plans.tables)
    plans.ram = ram_needed(plans.tables)
    _check_memory(script, robots, plans, world, reporter, file)
    return plans


def _state_text(state) -> str:
    return ", ".join(fact_text(f) for f in sorted(state)) or "nothing true"


def _board_memory(target_name, board):
    """(flash, RAM) of a board, from the deployer of the robot kind's target, or None
    (a target without a deployer, or one that cannot tell)."""
    from commonlang import plugins, targets

    try:
        target = targets.load(target_name)
        if not target.deployer:
            return None
        deployer = plugins.named(plugins.DEPLOYERS, target.deployer)
    except (targets.TargetError, plugins.PluginError):    # reported where it is built
        return None
    return deployer.board_memory(board)


def _check_memory(script, robots, plans, world, reporter, file):
    """The robot's goal tables and search must fit a board's flash and RAM with room
    for the rest of the program: they may take at most half of each."""
    for pair in script.targets:
        robot = robots[(pair.kind, pair.config)]
        board = robot.kind.board
        if not board or robot.kind.name in plans.board_ram:
            continue
        memory = _board_memory(robot.kind.target, board)
        if memory is None:      # the deployer cannot size it (e.g. no core installed)
            continue
        flash, ram = memory
        plans.board_ram[robot.kind.name] = (board, ram)
        plans.board_flash[robot.kind.name] = (board, flash)
        for what, (needed, how), size in (("flash", plans.flash, flash),
                                          ("RAM", plans.ram, ram)):
            if not size or needed <= size // 2:
                continue
            reporter.error(f"the goals' tables and replanning on the robot need about "
                           f"{needed} bytes of {what}, more than half of the {size} bytes "
                           f"of board '{board}' ({robot.kind.name})", file, world.line,
                           world.col, len("world"),
                           notes=[how, "declare fewer objects or fewer goals, or target a "
                                  "robot kind on a bigger board (its board=\"mega2560\", "
                                  "say)",
                                  "docs/language.md#14-goals-and-tasks"], code="E0603")


def _log_available(program, robots, script) -> bool:
    decl = next((m for m in program.metamethods if m.name == "Log"), None)
    if decl is None or decl.return_type != "void" or [p.type for p in decl.params] != \
            ["string"]:
        return False
    return all("Log" in robots[(p.kind, p.config)].kind.metamethods for p in script.targets)


def _expand(program, script, plans, statements, robots) -> dict:
    """Add the generated members to the script and hand it the goal tables (each
    back end writes the replanning from them); returns statement -> replacement."""
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import SourceFile

    requests = plans.tables.requests
    extra = goal_requests.members(requests) if requests is not None else ""
    body = ("script Plans targets (A, B) {\n" + onboard.members(plans.tables) + extra +
            "}\nmetamethodscollection {\n}\n")
    generated = parse(SourceFile(program.file, body)).scripts[0]
    world = script.worlds[0]
    for node in generated.methods:
        place(node, world.line, world.col)
        node.generated = True
    script.methods.extend(generated.methods)
    script.goal_hooks = onboard.GoalHooks(plans.tables)
    if requests is not None:
        script.goal_hooks = onboard.GoalHooks(
            plans.tables, onboard.GoalHooks.parts + ((goal_requests.SERVE, "serve"),))
        goal_requests.serve_in_loop(script)
    fact_number = {fact: i for i, fact in enumerate(plans.grounded.dynamic)}
    replacements: dict[s.Node, s.Node] = {}
    for statement in statements:
        line, col = statement.line, statement.col
        if isinstance(statement, _ACHIEVES) and statement.number:
            call = s.Call(line, col, onboard.ACHIEVE, [s.IntLiteral(line, col,
                                                                    statement.number)])
            if isinstance(statement, s.AchieveExpr):
                # a condition: the call's value, whether the goal holds
                replacements[statement] = call
                continue
        elif isinstance(statement, s.Observe) and statement.ground in fact_number:
            call = s.Call(line, col, onboard.OBSERVE,
                          [s.IntLiteral(line, col, fact_number[statement.ground]),
                           s.BoolLiteral(line, col, statement.holds)])
        else:
            continue
        replacements[statement] = s.CallStmt(line, col, call)
        replacements[statement].generated = True
    return replacements
