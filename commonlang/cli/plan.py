"""`colc plan FILE`: the PDDL domain and problems of a script's goals, and their plans.

The same planning `colc build` does (commonlang/planning): each goal planned by
Fast Downward or pyperplan (planning/engines.py) from the state the goals before
it leave, each plan validated. The PDDL
is what any other PDDL planner reads; `-o DIR` writes it as files as well. A
team script (commonlang/planning/team.py) prints its team plan, each robot's part
and the hand-over messages between them.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.options import add_config_path_option, add_plan_timeout_option, plan_timeout_s
from commonlang.diagnostics import CompileError

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.planning.expand import ScriptPlans
    from commonlang.planning.teamcheck import ModelCheck
    from commonlang.planning.teamscript import TeamPlans
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("plan", help="print the PDDL and the plans of a script's goals",
                       description="Plan every `achieve` of a script as `colc build` "
                                   "does and print the PDDL domain, each goal's PDDL "
                                   "problem and its validated plan, and what replanning "
                                   "on the robot needs.")
    p.add_argument("script", help="the .commonlang file")
    add_config_path_option(p)
    add_plan_timeout_option(p)
    p.add_argument("-o", "--output", metavar="DIR",
                   help="also write SCRIPT-domain.pddl and SCRIPT-goalN.pddl into DIR")
    p.set_defaults(func=run_plan, failed_note="")


def run_plan(args: argparse.Namespace, console: Console) -> int:
    from commonlang.driver import check_source
    from commonlang.emit import write_files
    from commonlang.frontend.source import read_source

    source = read_source(args.script, "CommonLang file")
    front = check_source(source, args.config_path, plan_timeout_s=plan_timeout_s(args))
    if front.reporter.errors:
        raise CompileError(sorted(front.reporter.diagnostics,
                                  key=lambda d: (d.file, d.line, d.col)))
    console.diagnostics(front.reporter.diagnostics, failed_note=None)
    # (what the front end planned: the goals are planned once)
    plans = front.plans
    if not plans:
        console.info(f"colc: {args.script} has no world block and no goals to plan")
        return 0
    files: dict[Path, str] = {}     # the .pddl files to write: path -> text
    from commonlang.planning.engines import describe
    from commonlang.planning.teamscript import TeamPlans

    console.info(f";; planner: {describe()}")

    for name, script in plans.items():
        folder = Path(args.output or ".")
        lines = team_text(script, files, folder, name) if isinstance(script, TeamPlans) \
            else script_text(script, files, folder, name)
        for line in lines:
            console.info(line)
    if args.output:
        write_files(files)
        for path in files:
            console.info(f"colc: wrote {path}")
    return 0


def team_text(plans: TeamPlans, files: dict[Path, str], folder: Path, name: str
              ) -> Iterator[str]:
    """The lines `colc plan` prints for a team script; fills `files` with the PDDL."""
    from commonlang.planning import team
    from commonlang.planning.goal_tables import flash_needed, ram_needed
    from commonlang.planning.teamrepair import describe as describe_repair

    domain = team.domain_text(plans.members, name=name)
    files[folder / f"{name}-domain.pddl"] = domain
    robots = ", ".join(f"{m.robot} ({m.kind}: {', '.join(sorted(m.domain.actions))})"
                       for m in plans.members)
    yield f";; script {name}: a team of {robots}"
    yield domain.rstrip("\n")
    for number, (line, text, plan) in enumerate(plans.goals, 1):
        problem = team.problem_text(plans.members, plans.objects, plan.start, plan.goal,
                                    name=f"{name}-goal{number}", domain_name=name)
        files[folder / f"{name}-goal{number}.pddl"] = problem
        yield ""
        yield f";; goal {number} (line {line}): achieve {text}"
        yield problem.rstrip("\n")
        yield (f";; team plan (validated: {len(plan.steps)} step(s); split validated: "
               f"every order the robots' programs allow reaches the goal; search: "
               f"{plan.search})")
        check = plans.checks[number - 1]
        files[folder / f"{name}-goal{number}.pml"] = check.model
        yield ";; " + check_text(check)
        for step in plan.steps:
            action = step.action
            yield "(" + " ".join(x.lower() for x in (action.metamethod, step.robot,
                                                      *action.args)) + ")"
        for member in plans.members:
            mine = [plan.steps[i].action.text for i in plan.of(member.robot)]
            yield f";; {member.robot} runs: {', '.join(mine) or 'nothing'}"
        for member in plans.members:
            repairs = plans.repairs.get(member.robot)
            for repair in (repairs.repairs if repairs else []):
                if repair.goal == number:
                    yield (f";; {member.robot} replans its own part on board if "
                           f"{plan.steps[repair.step].action.text} fails (a repair from "
                           f"where the plan expects it: {describe_repair(repair)}); its "
                           "mates are told only if it gives up")
        for h in plan.handovers:
            yield (f";; hand-over {h.number}: {h.sender} publishes \"g{number}{h.message}#N\" "
                   f"(N: the goal's run) on {team.topic(name, h.receiver)} after "
                   f"{plan.steps[h.after].action.text}, again until {h.receiver} "
                   f"acknowledges it; {h.receiver} waits for it before "
                   f"{plan.steps[h.before].action.text} "
                   f"(it depends on {', '.join(h.facts)})")
    for member in plans.members:
        repairs = plans.repairs.get(member.robot)
        if repairs is not None and repairs.tables is not None:
            flash, ram = flash_needed(repairs.tables)[0], ram_needed(repairs.tables)[0]
            yield (f";; {member.robot}'s on-board repair: {len(repairs.tables.actions)} "
                   f"private action(s), searched {repairs.tables.depth} steps deep; about "
                   f"{flash} bytes of flash and {ram} of RAM on an AVR (an upper estimate)")
    yield ""
    yield (f";; colc build writes each robot its own program: script "
           f"{', '.join(name + '_' + m.robot for m in plans.members)}")


def check_text(check: ModelCheck) -> str:
    """What the model check of a team's split found, for `colc plan`."""
    from commonlang.planning.teamcheck import MAX_FAILURES, MAX_LOSS

    if not check.checked:
        return f"hand-overs not model-checked: {check.why}"
    return (f"model-checked with SPIN: no deadlock, every robot done in every weakly fair "
            f"run with up to {MAX_LOSS} messages lost and {MAX_FAILURES} failed step, the "
            f"goal reached unless a robot gave up its part ({check.states} states, "
            f"{check.facts} facts)")


def script_text(plans: ScriptPlans, files: dict[Path, str], folder: Path, name: str
                ) -> Iterator[str]:
    """The lines `colc plan` prints for one script; fills `files` with the PDDL."""
    from commonlang.planning.pddl import domain_text, has_costs, problem_text

    domain = domain_text(plans.domain, name=name)
    files[folder / f"{name}-domain.pddl"] = domain
    # planners without action costs (pyperplan) refuse :action-costs: a copy for them
    unit = f"{name}-unitcost"
    if has_costs(plans.domain):
        files[folder / f"{unit}-domain.pddl"] = domain_text(plans.domain, name=name,
                                                            costs=False)
    yield f";; script {name}: the domain (robot kinds {', '.join(plans.domain.kinds)})"
    if has_costs(plans.domain):
        yield (f";; (with action costs, as Fast Downward reads them; for a planner without "
               f"them, such as pyperplan, -o also writes {unit}-*.pddl)")
    yield domain.rstrip("\n")
    for goal in plans.goals:
        plan = goal.plan
        problem = problem_text(plans.domain, plans.world, plan.start,
                               goal.written, name=f"{name}-goal{goal.number}",
                               domain_name=name)
        files[folder / f"{name}-goal{goal.number}.pddl"] = problem
        if has_costs(plans.domain):
            files[folder / f"{unit}-goal{goal.number}.pddl"] = problem_text(
                plans.domain, plans.world, plan.start, goal.written,
                name=f"{name}-goal{goal.number}", domain_name=name, costs=False)
        yield ""
        yield f";; goal {goal.number} (line {goal.line}): achieve " \
              f"{plans.goal_text[goal.number]}"
        yield problem.rstrip("\n")
        yield f";; plan (validated: {len(plan.steps)} step(s), cost {plan.cost}; " \
              f"search: {plan.search})"
        for step in plan.steps:
            yield f"({' '.join([step.metamethod.lower(), *(a.lower() for a in step.args)])})"
    tables = plans.tables
    assert tables is not None      # a script with a world block has its goal tables
    yield ""
    yield (f";; replanning on the robot: {len(tables.actions)} grounded actions over "
           f"{len(tables.facts)} facts that change ({tables.fact_bytes} B as bits); a detour "
           f"of up to {tables.depth} steps, at most {tables.nodes} search nodes (from the "
           f"domain: the longest plan, the actions)")
    if tables.requests is not None:
        yield (f";; goals at run time: taken from {tables.requests.topic}, answered on "
               f"{tables.requests.answers}; each planned whole on board within those limits")
    for what, (needed, how), boards in (("flash", plans.flash, plans.board_flash),
                                        ("RAM", plans.ram, plans.board_ram)):
        board = "; ".join(f"{kind}: board {b} has {size} bytes" for kind, (b, size) in
                          sorted(boards.items()))
        yield (f";; {what} it needs on an 8-bit board: about {needed} bytes ({how})" +
               (f"; {board}" if board else ""))
