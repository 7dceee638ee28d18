"""What goals become in the program: CommonLang members, generated as text.

For each `achieve`, a method runs the plan made at compile time as ordinary
metamethod calls, each step guarded by its preconditions (the world may not be as
planned: an earlier goal failed, a sensor observed otherwise) and followed by its
effects on the robot's own copy of the world, one boolean global per fact that
can change. When a step fails or cannot run, the robot replans (colc_reach): a
bounded iterative-deepening search over the grounded actions (colc_search) finds
the first step of a shortest plan from the state it believes, runs it, and looks
again, until the goal holds or no plan is left within the bounds.

Everything is plain CommonLang (booleans, ints, calls, recursion), so the same
replanning runs on every target; the language has no arrays, so the search keeps
its path on the call stack and undoes each step's effects as it backs out.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from commonlang.planning.domain import State, fact_text
from commonlang.planning.solve import Plan

PREFIX = "colc_"
# how many search nodes one replan may visit, and how often one goal may fail
NODE_BUDGET = 20000
FAILURE_LIMIT = 8


@dataclass
class GoalCode:
    """One `achieve` statement and its compile-time plan."""

    number: int
    goal: State                 # the dynamic ground facts to make true
    plan: Plan
    line: int
    written: State = frozenset()    # the goal as written (static facts too)


def fact_names(dynamic) -> dict:
    """GroundFact -> the global that holds it, e.g. colc_placed_cup_office."""
    names, taken = {}, set()
    for fact in dynamic:
        base = PREFIX + "_".join([fact[0], *fact[1]])
        base = re.sub(r"_+", "_", base)
        name, n = base, 2
        while name in taken:
            name, n = f"{base}_{n}", n + 1
        taken.add(name)
        names[fact] = name
    return names


def search_depth(goals, grounded) -> int:
    """How deep a replan looks: the longest compile-time plan and four steps of
    detour, at most 16 (the search is exponential in it) and at most the number
    of actions."""
    longest = max((len(g.plan.steps) for g in goals), default=0)
    return max(1, min(longest + 4, 16, len(grounded.actions)))


class _Text:
    def __init__(self) -> None:
        self.lines: list[str] = []

    def __call__(self, indent, text) -> None:
        self.lines.append("    " * indent + text)


def _condition(facts, names) -> str:
    parts = [names[f] for f in sorted(facts) if f in names]
    return " && ".join(parts) if parts else "true"


def _effects(out, indent, action, names, failed=False) -> None:
    deletes = action.fail_delete if failed else action.delete
    adds = action.fail_add if failed else action.add
    for fact in sorted(deletes - adds):
        if fact in names:
            out(indent, f"{names[fact]} = false;")
    for fact in sorted(adds):
        if fact in names:
            out(indent, f"{names[fact]} = true;")


def _call(action) -> str:
    return f"{action.metamethod}({', '.join(str(n) for n in action.numbers)})"


def _step(out, indent, action, names, flag, log) -> None:
    """One action run: its call, then its effects (or, if it failed, what failure
    teaches); `flag` is set to whether it succeeded."""
    if action.returns == "boolean":
        out(indent, f"{flag} = {_call(action)};")
        out(indent, f"if ({flag}) {{")
        _effects(out, indent + 1, action, names)
        out(indent, "} else {")
        if log:
            out(indent + 1, f'Log("colc failed: {action.text}");')
        _effects(out, indent + 1, action, names, failed=True)
        out(indent, "}")
    else:
        out(indent, f"{_call(action)};")
        _effects(out, indent, action, names)
        out(indent, f"{flag} = true;")


def members(grounded, initial, goals, log, depth) -> str:
    """The generated globals and methods, as the text of a script body."""
    names = fact_names(grounded.dynamic)
    out = _Text()
    for fact in grounded.dynamic:
        value = "true" if fact in initial else "false"
        out(1, f"boolean {names[fact]} = {value};")
    if not goals:
        # a world without goals: only the facts, for what `observe` tells
        return "\n".join(out.lines) + "\n"
    out(1, f"int {PREFIX}next = 0;")
    out(1, f"int {PREFIX}budget = 0;")
    # the goals
    out(1, f"boolean {PREFIX}goal(int goal) {{")
    for goal in goals:
        out(2, f"if (goal == {goal.number}) {{")
        out(3, f"return {_condition(goal.goal, names)};")
        out(2, "}")
    out(2, "return false;")
    out(1, "}")
    # one action by its number: preconditions, call, effects
    # (with Log, `note` says why it runs: the trace names the step there, and the
    # step's name is a literal of a Log argument, which stays in flash on an AVR)
    out(1, f"boolean {PREFIX}do(int action{', string note' if log else ''}) {{")
    out(2, "boolean done = false;")
    for action in grounded.actions:
        out(2, f"if (action == {action.index}) {{")
        out(3, f"if (!({_condition(action.pre, names)})) {{")
        out(4, "return false;")
        out(3, "}")
        if log:
            out(3, f'Log(note + "{action.text}");')
        _step(out, 3, action, names, "done", log)
        out(3, "return done;")
        out(2, "}")
    out(2, "return false;")
    out(1, "}")
    # the bounded search: the first step of a plan of at most `depth` steps
    out(1, f"boolean {PREFIX}search(int goal, int depth) {{")
    out(2, f"if ({PREFIX}goal(goal)) {{")
    out(3, "return true;")
    out(2, "}")
    out(2, f"{PREFIX}budget--;")
    out(2, f"if (depth == 0 || {PREFIX}budget < 0) {{")
    out(3, "return false;")
    out(2, "}")
    for action in grounded.actions:
        changed = sorted(f for f in action.add | action.delete if f in names)
        out(2, f"if ({_condition(action.pre, names)}) {{")
        for i, fact in enumerate(changed):
            out(3, f"boolean was{i} = {names[fact]};")
        _effects(out, 3, action, names)
        out(3, f"boolean found = {PREFIX}search(goal, depth - 1);")
        for i, fact in enumerate(changed):
            out(3, f"{names[fact]} = was{i};")
        out(3, "if (found) {")
        out(4, f"{PREFIX}next = {action.index};")
        out(4, "return true;")
        out(3, "}")
        out(2, "}")
    out(2, "return false;")
    out(1, "}")
    # replanning until the goal holds
    out(1, f"void {PREFIX}reach(int goal) {{")
    out(2, "int failures = 0;")
    out(2, f"while (!{PREFIX}goal(goal) && failures < {FAILURE_LIMIT}) {{")
    out(3, "int depth = 0;")
    out(3, "boolean found = false;")
    out(3, f"{PREFIX}budget = {NODE_BUDGET};")
    out(3, f"while (!found && depth < {depth} && {PREFIX}budget > 0) {{")
    out(4, "depth++;")
    out(4, f"found = {PREFIX}search(goal, depth);")
    out(3, "}")
    out(3, "if (!found) {")
    if log:
        out(4, 'Log("colc: goal " + goal + " cannot be reached from here");')
    out(4, "return;")
    out(3, "}")
    note = ', "colc replan " + goal + ": " + depth + " step(s), next "' if log else ""
    out(3, f"if (!{PREFIX}do({PREFIX}next{note})) {{")
    out(4, "failures++;")
    out(3, "}")
    out(2, "}")
    out(1, "}")
    for goal in goals:
        _achieve(out, goal, names, log)
    return "\n".join(out.lines) + "\n"


def _achieve(out, goal, names, log) -> None:
    out(1, f"void {PREFIX}achieve_{goal.number}() {{")
    out(2, f"boolean on_plan = !{PREFIX}goal({goal.number});")
    steps = goal.plan.steps
    if log and steps:
        out(2, "if (on_plan) {")
        for line in _plan_lines(goal.number, steps):
            out(3, f'Log("{line}");')
        out(2, "}")
    for step in steps:
        out(2, "if (on_plan) {")
        out(3, f"on_plan = {_condition(step.pre, names)};")
        out(3, "if (on_plan) {")
        _step(out, 4, step, names, "on_plan", log)
        out(3, "}")
        out(2, "}")
    out(2, f"{PREFIX}reach({goal.number});")
    out(1, "}")


def _plan_lines(number, steps, width=100) -> list:
    """The plan as the robot logs it: its steps on lines of at most about `width`
    characters (a long line would be long in the generated program too)."""
    lines, line = [], f"colc plan {number}:"
    for i, step in enumerate(steps):
        text = step.text + ("," if i < len(steps) - 1 else "")
        if len(line) + 1 + len(text) > width and not line.endswith(":"):
            lines.append(line)
            line = f"colc plan {number} continued:"
        line += " " + text
    lines.append(line)
    return lines


def ram_needed(grounded, depth) -> tuple:
    """(bytes, how they add up) of RAM the replanning takes on an 8-bit board: one
    byte per fact global, two ints, and per search level a frame of the two int
    parameters, the saved facts of the largest step, return address and saved
    registers (an upper estimate of what avr-gcc -Os makes of colc_search)."""
    facts = len(grounded.dynamic)
    widest = max((len(a.add | a.delete) for a in grounded.actions), default=0)
    frame = 8 + widest + 2 + 18
    total = facts + 8 + (depth + 2) * frame
    return total, (f"{facts} fact(s) x 1 byte + 8 bytes of counters + {depth + 2} search "
                   f"levels x {frame} bytes of stack")


def describe_facts(grounded) -> str:
    return ", ".join(fact_text(f) for f in grounded.dynamic)
