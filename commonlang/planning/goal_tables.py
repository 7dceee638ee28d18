"""The grounded domain and the compile-time plans of a script as tables: what each
back end writes its on-board replanning from (C++: bit sets and tables in flash,
Python: ints as bit sets), so that every robot runs the same algorithm on the same
data and chooses the same plan.

Facts are numbered in the order of `Grounded.dynamic` (static facts are decided at
compile time and left out); actions in the order of `Grounded.actions`. Each goal
carries its plan and, for each position j of the plan, what must hold for the rest
of the plan (steps j..n) to reach the goal: its regression, `need[j]`. Execution
monitoring is a test of those sets against what the robot believes, and a replan
is a search for the shortest way to any of them (on_board_search below).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.frontend.syntax import GroundFact
from commonlang.planning.domain import fact_text

if TYPE_CHECKING:
    from commonlang.planning.goal_requests import GoalRequests

# how often one goal may fail before the robot gives it up
FAILURE_LIMIT = 8
# learnt facts the robot remembers at once (with the time each expires)
LEARNT_SLOTS = 8


@dataclass(frozen=True)
class TableAction:
    metamethod: int             # index into GoalTables.metamethods
    args: tuple                 # the object numbers passed
    text: str                   # GoTo(hall, kitchen)
    pre: tuple                  # fact numbers (dynamic facts only), ascending
    add: tuple
    delete: tuple               # what it makes false and does not make true again
    fail_add: tuple = ()
    fail_delete: tuple = ()
    can_fail: bool = False
    forget_ms: int = 0          # learnt facts expire after this long (0: never)
    key: int = -1               # the precondition the search tests first (-1: none)


@dataclass(frozen=True)
class TableGoal:
    number: int
    facts: tuple                # fact numbers to make true
    plan: tuple                 # action numbers, the compile-time plan
    need: tuple                 # per position 0..len(plan): fact numbers (regression)


@dataclass(frozen=True)
class GoalTables:
    """What a back end needs to write the robot's replanning."""

    facts: tuple                # fact texts, `placed(cup, office)`
    initial: tuple              # fact numbers that hold at the start
    objects: tuple              # object names, by number
    metamethods: tuple          # (name, arity, returns a boolean)
    actions: tuple              # TableAction
    goals: tuple                # TableGoal
    depth: int                  # the longest replan (bridge) the search looks for
    plan_max: int               # the longest plan the robot keeps (a repair + detour)
    nodes: int                  # the most search nodes one replan may visit
    log: bool                   # the robots have Log(string): the runtime reports
    # goals at run time (goal_requests.GoalRequests), or None: the programs keep one
    # more goal, planned whole on board from the robot's state
    requests: GoalRequests | None = None

    @property
    def arity(self) -> int:
        return max((a for _, a, _ in self.metamethods), default=0)

    @property
    def longest_plan(self) -> int:
        return max((len(g.plan) for g in self.goals), default=0)

    @property
    def fact_bytes(self) -> int:
        return max(1, (len(self.facts) + 7) // 8)


def search_limits(actions: Sequence[TableAction], goals: Sequence[TableGoal],
                  requests: bool = False) -> tuple[int, int]:
    """(depth, nodes) of the on-board search, from the domain: a detour as long as
    the longest compile-time plan (at least four steps: round a blocked way on a
    grid), never more steps than there are actions; and as many nodes as every
    action tried eight times at each depth of such a detour. (The Uno visits about
    3,000 nodes a second of a 20-object grid: bench/bench_planning.py.)"""
    longest = max((len(g.plan) for g in goals), default=0)
    if requests:
        # a received goal has no plan to return to: the search finds all of it, so it
        # may look as deep as there are actions (up to 16, the old fixed depth)
        longest = max(longest, min(len(actions), 16))
    # (at most 127: the robot keeps a detour and the plan after it in at most 255 steps)
    depth = max(1, min(max(4, longest), len(actions), 127))
    return depth, max(1000, 8 * len(actions) * depth)


def _keys(grounded, goals, number) -> dict:
    """GroundAction index -> the fact number the search tests first: of its
    preconditions the one true in the fewest states along the compile-time plans
    (`at(room)` rather than `path(a, b)`), then in the fewest actions' preconditions,
    then the lowest number; -1 without a precondition that changes."""
    states = [frozenset(grounded_state) for grounded_state in _plan_states(goals)]
    uses: dict[GroundFact, int] = {}    # fact -> how many actions need it
    for a in grounded.actions:
        for fact in a.pre:
            uses[fact] = uses.get(fact, 0) + 1
    keys = {}
    for a in grounded.actions:
        dynamic = [f for f in a.pre if f in number]
        if not dynamic:
            keys[a.index] = -1
            continue
        best = min(dynamic, key=lambda f: (sum(f in s for s in states), uses[f], number[f]))
        keys[a.index] = number[best]
    return keys


def _plan_states(goals):
    for goal in goals:
        state = goal.plan.start
        yield state
        for step in goal.plan.steps:
            state = step.apply(state)
            yield state


def regression(plan: Sequence[int], goal: Iterable[int], actions: Sequence[TableAction]
               ) -> tuple[tuple[int, ...], ...]:
    """need[j] for j = 0..len(plan): the facts that must hold before step j so that
    steps j.. reach the goal (STRIPS regression; sound because every precondition is
    positive and the plan was validated)."""
    need = [frozenset(goal)]
    for index in reversed(plan):
        action = actions[index]
        need.append(frozenset(action.pre) | (need[-1] - set(action.add)))
    return tuple(tuple(sorted(n)) for n in reversed(need))


def goal_tables(grounded, initial, goals, objects, log, forget=None,
                requests=None) -> GoalTables:
    """The tables of a script's planned goals (expand.ScriptPlans' grounded domain
    and onboard.GoalCode list); `forget`: metamethod -> ms its learnt facts last;
    `requests`: goal_requests.GoalRequests when it takes goals at run time."""
    forget = forget or {}
    number = {fact: i for i, fact in enumerate(grounded.dynamic)}
    names = sorted({a.metamethod for a in grounded.actions})
    meta_index = {name: i for i, name in enumerate(names)}
    arity, returns = {}, {}
    for a in grounded.actions:
        arity[a.metamethod] = len(a.numbers)
        returns[a.metamethod] = a.returns == "boolean"

    def facts(group):
        return tuple(sorted(number[f] for f in group if f in number))

    # the table's order: by the fact the search tests first (so that the C++ search
    # skips a group of actions at once), then as grounded; the search tries actions
    # in this order on every robot
    keys = _keys(grounded, goals, number)
    ordered = sorted(grounded.actions, key=lambda a: (keys[a.index] < 0, keys[a.index],
                                                      a.index))
    actions = []
    for a in ordered:
        pre = facts(a.pre)
        key = keys[a.index]
        # the key first: the C++ search tests it and can stop there
        pre = ((key,) + tuple(f for f in pre if f != key)) if key >= 0 else pre
        actions.append(TableAction(
            meta_index[a.metamethod], tuple(a.numbers), a.text, pre, facts(a.add),
            facts(a.delete - a.add), facts(a.fail_add),
            facts(a.fail_delete - a.fail_add), a.can_fail, forget.get(a.metamethod, 0),
            key))
    position = {a.index: i for i, a in enumerate(ordered)}
    table_goals = []
    for goal in goals:
        plan = tuple(position[step.index] for step in goal.plan.steps)
        wanted = facts(goal.goal)
        table_goals.append(TableGoal(goal.number, wanted, plan,
                                     regression(plan, wanted, actions)))
    depth, nodes = search_limits(actions, table_goals, requests is not None)
    return GoalTables(
        tuple(fact_text(f) for f in grounded.dynamic), facts(initial), tuple(objects),
        tuple((n, arity[n], returns[n]) for n in names), tuple(actions), tuple(table_goals),
        depth, min(255, max((len(g.plan) for g in table_goals), default=0) + depth), nodes,
        log, requests)


def fact_legend(facts: Sequence[GroundFact], comment: str = "//") -> list[str]:
    """Comment lines naming each fact number, a few a line, for a back end's tables
    (`comment`: its line comment)."""
    lines, line = [f"{comment} the facts that change, by number:"], comment
    for number, text in enumerate(facts):
        item = f" {number} {text}"
        if len(line) + len(item) > 90 and line != comment:
            lines.append(line)
            line = comment
        line += item + ("," if number + 1 < len(facts) else "")
    if line != comment:
        lines.append(line)
    return lines


# ----- what the tables cost on the robot -------------------------------------------

# the search and the executor as avr-gcc -Os compiles them, and the log's code and
# text on top (Arduino's String among it), rounded up from what avr-size gives on the
# Uno for tests/fixtures/goals/Grid.commonlang against the same errand as plain
# calls: 6.4 KB for the goals with their tables, 3.4 KB more with Log

_CODE_FLASH = 3400
_LOG_FLASH = 3400
# goals at run time on the Uno (backends/cpp/goal_requests.py): the request reader,
# the service, the link's hook and the Subscribe and answer they bring, from
# avr-size of tests/fixtures/goals/TwoRequests.commonlang on ShieldBot1 against the
# same script with one compile-time `achieve` instead (15172 - 11528 bytes, of
# which 131 are its name tables), rounded up (tests/firmware/test_firmware_planning.py)
_REQUEST_FLASH = 3600
# the queues the Uno keeps (MQTT_QUEUE_LIMIT of its configurations): the requests',
# and the link's message queue, which only a program that subscribes has; and the
# service's small globals (the flags, the counts, the topic entry)
_REQUEST_QUEUE = 4
_REQUEST_GLOBALS = 32


def _fact_width(tables) -> int:
    return 1 if len(tables.facts) < 256 else 2


def flash_needed(tables: GoalTables) -> tuple[int, str]:
    """(bytes, how they add up) of flash the goal tables and the search take on an
    AVR (an upper estimate)."""
    width = _fact_width(tables)
    lists = sum(len(a.pre) + len(a.add) + len(a.delete) + len(a.fail_add) +
                len(a.fail_delete) + 5 for a in tables.actions) * width
    # the calls, and two words per action: where its lists start, where its group ends
    calls = len(tables.actions) * (1 + tables.arity) + len(tables.actions) * 4
    goals = sum(len(g.facts) + 2 * len(g.plan) + sum(len(n) + 1 for n in g.need) +
                8 for g in tables.goals) * width
    names = 0
    if tables.log:
        names = sum(len(o) + 1 for o in tables.objects) + \
            sum(len(n) + 1 for n, _, _ in tables.metamethods) + _LOG_FLASH
    requests = _request_flash(tables)
    total = lists + calls + goals + names + _CODE_FLASH + requests
    return total, (f"{len(tables.actions)} actions x their fact lists and calls: "
                   f"{lists + calls} B, {len(tables.goals)} goal(s) with plans and "
                   f"regressions: {goals} B, names and log text: {names} B, the search's "
                   f"code: {_CODE_FLASH} B" +
                   (f", the goal request reader with its name tables: {requests} B"
                    if requests else ""))


def _request_flash(tables) -> int:
    """Flash of the goal request reader and its tables (0 without `goals from`)."""
    requests = tables.requests
    if requests is None:
        return 0
    width = 1 if len(requests.facts) + len(requests.objects) * 2 < 256 else 2
    arity = max((len(ts) for _, ts in requests.facts), default=0)
    names = sum(len(n) + 1 for n, _ in requests.facts) + \
        sum(len(n) + 1 for n, _ in requests.objects) + \
        sum(len(t) + 1 for t in {t for _, t in requests.objects})
    per_fact = sum(3 + len(ts) * width for _, ts in requests.facts)
    rows = (len(requests.dynamic) + len(requests.holding_facts)) * (1 + arity) * width
    return _REQUEST_FLASH + names + per_fact + len(requests.objects) * width + rows


def ram_needed(tables: GoalTables) -> tuple[int, str]:
    """(bytes, how they add up) of RAM the robot's replanning takes on an AVR: the
    believed state, one state per search level, the search's and the detour's action
    numbers, the learnt facts with their expiry times."""
    state = tables.fact_bytes
    levels = (tables.depth + 1) * state
    numbers = tables.depth * 4 + tables.plan_max * 2
    learnt = LEARNT_SLOTS * (2 + 2 + 4)
    # the executor's and the search's own frames, and the log line being built
    frames = 160
    requests = 0
    if tables.requests is not None:
        # the two queues, the id, the need set and the answer being built
        size = min(tables.requests.answer_limit, 64) + 1
        requests = 2 * _REQUEST_QUEUE * size + min(tables.requests.id_limit, 64) + 1 + \
            state + size + _REQUEST_GLOBALS
    total = state * 2 + levels + numbers + learnt + frames + requests
    return total, (f"{len(tables.facts)} facts in {state} B, x2 for the state and a "
                   f"scratch copy, {tables.depth + 1} search levels x {state} B, "
                   f"{numbers} B of action numbers, {learnt} B of learnt facts, "
                   f"{frames} B of stack" +
                   (f", {requests} B for goal requests" if requests else ""))
