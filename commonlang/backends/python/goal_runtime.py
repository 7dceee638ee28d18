"""The robot's goals in Python (docs/language.md §14): what the robot believes as one
int whose bits are the facts that change, each action's preconditions and effects
as int masks, and the same monitoring and search as the C++ back end's
(cpp/goal_runtime.py describes them), step for step and in the same order, so
every robot chooses the same plan. Python 3.5 and MicroPython: no f-strings, no
int methods beyond the operators.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from commonlang.planning.goal_tables import FAILURE_LIMIT, LEARNT_SLOTS, fact_legend

if TYPE_CHECKING:
    from commonlang.planning.goal_tables import GoalTables


def _mask(facts) -> int:
    value = 0
    for fact in facts:
        value |= 1 << fact
    return value


def _rows(name, values, per_line=8) -> list:
    """A module-level tuple, a few values a line."""
    values = [str(v) for v in values]
    lines = [f"{name} = ("]
    for start in range(0, len(values), per_line):
        lines.append("    " + ", ".join(values[start:start + per_line]) + ",")
    lines.append(")")
    return lines


def shared(tables: GoalTables, act: str, say: str, trace: bool = False) -> str:
    """The tables, the believed state and the search: once per program; the log as
    the C++ back end's (Log's, else in a traced build the trace's `colc_goal`)."""
    logs = bool(say) or trace
    actions = tables.actions
    forget = [0] * len(tables.metamethods)
    for action in actions:
        forget[action.metamethod] = max(forget[action.metamethod], action.forget_ms)
    uses_time = any(forget)
    out = [
        "# Goals (docs/language.md §14): what the robot believes of the world's facts that",
        "# change, one bit each of an int; per action the masks of its preconditions and",
        "# effects; the compile-time plans and what the rest of each needs; the search for",
        "# a detour when a plan fails (commonlang/backends/cpp/goal_runtime.py says how)",
        *fact_legend(tables.facts, "#"),
    ]
    if uses_time:
        out += ["", "",
                "def _colc_now():",
                "    # seconds, from the platform's clock: time.monotonic() (CPython, and",
                "    # the simulator's virtual clock), else MicroPython's utime.ticks_ms();",
                "    # looked up when called, where no script name can shadow them",
                "    try:",
                "        return __import__(\"time\").monotonic()",
                "    except (ImportError, AttributeError):",
                "        return __import__(\"utime\").ticks_ms() / 1000.0", "", ""]
    out += [f"_COLC_DEPTH = {tables.depth}", f"_COLC_PLAN_MAX = {tables.plan_max}",
            f"_COLC_NODES = {tables.nodes}",
            f"_COLC_FAILURES = {FAILURE_LIMIT}", f"_COLC_LEARNT = {LEARNT_SLOTS}"]
    out += _rows("_colc_pre", [hex(_mask(a.pre)) for a in actions], 6)
    out += _rows("_colc_add", [hex(_mask(a.add)) for a in actions], 6)
    out += _rows("_colc_del", [hex(_mask(a.delete)) for a in actions], 6)
    out += _rows("_colc_fail_add", [hex(_mask(a.fail_add)) for a in actions], 6)
    out += _rows("_colc_fail_del", [hex(_mask(a.fail_delete)) for a in actions], 6)
    # the facts a failure changes, in order, for what it teaches
    out += _rows("_colc_fail_facts",
                 [repr(tuple(a.fail_add + a.fail_delete)) for a in actions], 8)
    # the metamethod and its objects, padded to colc_act's parameters, an action a
    # line with its text (the masks above are in the same order)
    pad = tables.arity
    out.append("_colc_call = (")
    out += [f"    {(a.metamethod, *a.args, *[0] * (pad - len(a.args)))!r},  # {a.text}"
            for a in actions]
    out.append(")")
    out += _rows("_colc_arity", [a for _, a, _ in tables.metamethods] or [0], 16)
    out += _rows("_colc_forget_ms", forget)
    out += _rows("_colc_plans", [repr(tuple(g.plan)) for g in tables.goals], 4)
    out += _rows("_colc_needs", ["(" + ", ".join(hex(_mask(n)) for n in g.need) + ",)"
                                 for g in tables.goals], 2)
    if logs:
        out += _rows("_colc_names", [repr(n) for n in tables.objects], 8)
        out += _rows("_colc_metamethods", [repr(n) for n, _, _ in tables.metamethods], 8)
    out.append(f"_colc_belief = {hex(_mask(tables.initial))}")
    out.append("# what failures taught: [fact, held before, forgotten at (s), action]")
    out.append("_colc_learnt = []")
    out.append("# the detour being run: its actions, where in it, the plan position after")
    out.append("_colc_detour = [[], 0, -1]")
    out.append("# the compile-time plan's next step otherwise")
    out.append("_colc_next = [0]")
    code = _CODE.replace("@CALL@", f"{act}(*_colc_call[action])")
    now = "_colc_now()" if uses_time else "0.0"
    code = code.replace("@NOW@", now)
    out.append(code)
    if logs:
        # a line of the log: Log's, or colc sim's trace only (the robots have no Log)
        out.append(_LOG_CODE.replace("@SAY@", say or "_colc_goal_line"))
        if not say:
            out.append(_TRACE_LINE)
    else:
        out.append(_NO_LOG_CODE)
    return "\n".join(out)


_CODE = '''

def _colc_rejoin(state, goal):
    # the largest j whose need holds in state (len(plan): the goal holds), or -1
    best = -1
    j = 0
    for need in _colc_needs[goal]:
        if state & need == need:
            best = j
        j += 1
    return best


def _colc_detour_holds(goal):
    # whether the rest of the detour can run from the belief and leads onto the plan
    state = _colc_belief
    actions, at, rejoin = _colc_detour
    for action in actions[at:]:
        pre = _colc_pre[action]
        if state & pre != pre:
            return False
        state = (state & ~_colc_del[action]) | _colc_add[action]
    need = _colc_needs[goal][rejoin]
    return state & need == need


def _colc_search(goal, start, deepest, budget):
    # iterative deepening from start to any need of the goal's plan, at most deepest
    # steps and budget nodes: (0, the shortest way, the plan position it leads to),
    # (1,) nothing, (2,) a limit
    j = _colc_rejoin(start, goal)
    if j >= 0:
        return (0, [], j)
    visited = 0
    count = len(_colc_pre)
    for limit in range(1, deepest + 1):
        cut = False
        levels = [start]
        tried = [0]
        path = []
        while levels:
            depth = len(levels) - 1
            state = levels[depth]
            action = tried[depth]
            while action < count and state & _colc_pre[action] != _colc_pre[action]:
                action += 1
            if action == count:
                levels.pop()
                tried.pop()
                if path:
                    path.pop()
                continue
            tried[depth] = action + 1
            child = (state & ~_colc_del[action]) | _colc_add[action]
            if child in levels:
                continue
            visited += 1
            if visited > budget:
                return (2,)
            j = _colc_rejoin(child, goal)
            if j >= 0:
                return (0, path + [action], j)
            if depth + 1 < limit:
                levels.append(child)
                tried.append(0)
                path.append(action)
            else:
                cut = True
        if not cut:
            return (1,)
    return (2,)


def _colc_runnable(goal):
    # the steps of the plan being run that can still run, and the state they lead to
    state = _colc_belief
    kept = []
    actions, at, rejoin = _colc_detour
    plan = _colc_plans[goal]
    rest = plan[_colc_next[0]:]
    if at < len(actions):
        rest = actions[at:] + list(plan[rejoin:])
    for action in rest:
        pre = _colc_pre[action]
        if len(kept) >= _COLC_PLAN_MAX or state & pre != pre:
            break
        state = (state & ~_colc_del[action]) | _colc_add[action]
        kept.append(action)
    return state, kept


def _colc_replan(goal):
    # the steps that can still run and a way from where they lead back onto the
    # compile-time plan (a repair); or a way from where the robot is, if one is
    # shorter (looked for with an eighth of the nodes when there is a repair)
    steps = len(_colc_plans[goal])
    state, kept = _colc_runnable(goal)
    found = _colc_search(goal, state, min(_COLC_DEPTH, _COLC_PLAN_MAX - len(kept)), _COLC_NODES)
    length = 0xFFFF
    if found[0] == 0:
        found = (0, kept + found[1], found[2])
        length = len(found[1]) + steps - found[2]
    if kept:
        deepest = _COLC_DEPTH
        if found[0] == 0 and length - 1 < deepest:
            deepest = length - 1
        direct = _colc_search(goal, _colc_belief, deepest,
                              _COLC_NODES // 8 if found[0] == 0 else _COLC_NODES)
        if direct[0] == 0 and len(direct[1]) + steps - direct[2] < length:
            found = direct
        elif found[0] != 0:
            found = direct
    return found


def _colc_forget_expired():
    global _colc_belief
    now = @NOW@
    for slot in list(_colc_learnt):
        if now >= slot[2]:
            if slot[1]:
                _colc_belief |= 1 << slot[0]
            else:
                _colc_belief &= ~(1 << slot[0])
            _colc_learnt.remove(slot)
            _colc_say_forgot(slot[3])


def _colc_learn(fact, action, forget_ms):
    # believed until forget_ms have passed, then as before: its own slot if it is
    # learnt again, else a free one, else the one due first
    until = @NOW@ + forget_ms / 1000.0
    for slot in _colc_learnt:
        if slot[0] == fact:
            slot[2] = until
            slot[3] = action
            return
    if len(_colc_learnt) >= _COLC_LEARNT:
        first = _colc_learnt[0]
        for slot in _colc_learnt:
            if slot[2] < first[2]:
                first = slot
        _colc_learnt.remove(first)
    _colc_learnt.append([fact, bool(_colc_belief >> fact & 1), until, action])


def _colc_run(action):
    # one step: the metamethod's call, then its effects or what its failure taught
    global _colc_belief
    if @CALL@:
        _colc_belief = (_colc_belief & ~_colc_del[action]) | _colc_add[action]
        return True
    _colc_say_failed(action)
    forget_ms = _colc_forget_ms[_colc_call[action][0]]
    if forget_ms:
        for fact in _colc_fail_facts[action]:
            _colc_learn(fact, action, forget_ms)
    _colc_belief = (_colc_belief & ~_colc_fail_del[action]) | _colc_fail_add[action]
    return False


def _colc_observe(fact, holds):
    global _colc_belief
    if holds:
        _colc_belief |= 1 << fact
    else:
        _colc_belief &= ~(1 << fact)
    for slot in list(_colc_learnt):
        if slot[0] == fact:
            _colc_learnt.remove(slot)     # seen: no longer a guess to forget


def _colc_achieve(goal):
    # run goal (from 1) until it holds; False when it was given up
    goal -= 1
    plan = _colc_plans[goal]
    steps = len(plan)
    detour = _colc_detour
    detour[0], detour[1], detour[2] = [], 0, -1
    _colc_next[0] = 0
    if _colc_rejoin(_colc_belief, goal) < steps:
        _colc_say_plan(goal, plan)
    failures = 0
    while True:
        _colc_forget_expired()
        j = _colc_rejoin(_colc_belief, goal)
        if j == steps:
            return True
        if detour[1] < len(detour[0]) and j < detour[2] and _colc_detour_holds(goal):
            action = detour[0][detour[1]]
            detour[1] += 1
        elif j >= 0:
            detour[0], detour[1], detour[2] = [], 0, -1
            action = plan[j]
            _colc_next[0] = j + 1
        else:
            found = _colc_replan(goal)
            if found[0] != 0:
                _colc_say_given_up(goal, found[0])
                return False
            detour[0], detour[1], detour[2] = found[1], 1, found[2]
            _colc_say_replan(goal, len(found[1]) + steps - found[2], found[1][0])
            action = found[1][0]
        if not _colc_run(action):
            failures += 1
            if failures > _COLC_FAILURES:
                _colc_say_given_up(goal, 3)
                return False
'''

_LOG_CODE = '''

def _colc_action_text(action):
    call = _colc_call[action]
    objects = call[1:1 + _colc_arity[call[0]]]
    return _colc_metamethods[call[0]] + "(" + ", ".join(_colc_names[n] for n in objects) + ")"


def _colc_say_plan(goal, plan):
    # about 90 characters a line, as the C++ back end's log
    line = "colc plan " + str(goal + 1) + ":"
    first = True
    for k, action in enumerate(plan):
        if not first and len(line) > 90:
            @SAY@(line)
            line = "colc plan " + str(goal + 1) + " continued:"
            first = True
        line += " " + _colc_action_text(action) + ("," if k + 1 < len(plan) else "")
        first = False
    @SAY@(line)


def _colc_say_failed(action):
    @SAY@("colc failed: " + _colc_action_text(action))


def _colc_say_forgot(action):
    @SAY@("colc forgets what the failure of " + _colc_action_text(action) + " taught")


def _colc_say_replan(goal, steps, next_action):
    @SAY@("colc replan " + str(goal + 1) + ": " + str(steps) + " step(s), next " +
          _colc_action_text(next_action))


def _colc_say_given_up(goal, why):
    line = "colc: goal " + str(goal + 1)
    if why == 1:
        line += " cannot be reached from here"
    elif why == 2:
        line += (": search limit reached (" + str(_COLC_DEPTH) + " steps, " +
                 str(_COLC_NODES) + " nodes), given up")
    else:
        line += " given up after " + str(_COLC_FAILURES + 1) + " failures"
    @SAY@(line)
'''

_TRACE_LINE = '''

def _colc_goal_line(line):
    _colc_trace("colc_goal", line)
'''

_NO_LOG_CODE = '''

def _colc_say_plan(goal, plan):
    pass


def _colc_say_failed(action):
    pass


def _colc_say_forgot(action):
    pass


def _colc_say_replan(goal, steps, next_action):
    pass


def _colc_say_given_up(goal, why):
    pass
'''


def function_text(fn, with_runtime: bool, trace=False) -> str:
    """A goal member (ir.GoalRuntime) in Python; the first also brings the runtime."""
    head = shared(fn.tables, fn.act, fn.say, trace) + "\n\n\n" if with_runtime else ""
    names = [n for n, _ in fn.params]
    if fn.part == "serve":
        from commonlang.backends.python.goal_requests import serve_text

        return head + serve_text(fn, fn.say or ("_colc_goal_line" if trace else ""))
    if fn.part == "achieve":
        return f"{head}def {fn.name}({names[0]}):\n    return _colc_achieve({names[0]})"
    return (f"{head}def {fn.name}({names[0]}, {names[1]}):\n"
            f"    _colc_observe({names[0]}, {names[1]})")
