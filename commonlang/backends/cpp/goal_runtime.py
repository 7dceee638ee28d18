"""The robot's goals in C++ (docs/language.md §14): the facts that change as one bit
each, the grounded actions and the compile-time plans as tables in flash (PROGMEM,
read with pgm_read_*), and a search without recursion.

What the robot does (the same in the Python back end, python/goal_runtime.py, step
for step, so both choose the same plan):

- For goal g with plan S (n steps), need[j] is what steps j..n need (their
  regression, computed at compile time). Before every step the robot takes the
  largest j whose need[j] holds in what it believes: j = n means the goal holds;
  otherwise it runs S[j]. This is the execution monitoring: after a failure or an
  observation the rest of the plan is checked at once, and a step that became
  unnecessary is skipped.
- When no need[j] holds, the plan cannot succeed from here: the robot searches,
  by iterative deepening with an explicit stack of states (one per level, at most
  `depth`), for the shortest detour to any need[j], trying actions in their number
  order (the same tie order on every robot), never to a state already on the path.
  It then runs the detour and the plan from S[j].
- A search that exhausts every path without reaching a need[j] says the goal
  cannot be reached; one that stops at its depth or node budget says so.
- Facts a failure taught expire after the action's forget-after (docs/robots.md).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, cast

from commonlang.backends.cpp import goal_requests
from commonlang.planning.goal_tables import FAILURE_LIMIT, LEARNT_SLOTS, fact_legend

if TYPE_CHECKING:
    from commonlang.middle import ir
    from commonlang.planning.goal_tables import GoalTables

_PER_LINE = 16


def _array(kind, name, values, progmem=True) -> list:
    """A C array definition, `_PER_LINE` values a line."""
    values = list(values) or [0]
    flash = " PROGMEM" if progmem else ""
    lines = [f"const {kind} {name}[{len(values)}]{flash} = {{"]
    for start in range(0, len(values), _PER_LINE):
        chunk = ", ".join(str(v) for v in values[start:start + _PER_LINE])
        lines.append(f"    {chunk},")
    lines.append("};")
    return lines


def _group_ends(actions) -> list:
    ends, end = [0] * len(actions), len(actions)
    for i in range(len(actions) - 1, -1, -1):
        if actions[i].key < 0 or i + 1 == len(actions) or actions[i + 1].key != actions[i].key:
            end = i + 1
        ends[i] = end
    return ends


def _names(tables) -> tuple:
    """(chars, offsets): object names, then metamethod names, NUL-terminated."""
    chars: list[int] = []
    offsets: list[int] = []
    for name in list(tables.objects) + [n for n, _, _ in tables.metamethods]:
        offsets.append(len(chars))
        chars.extend(ord(c) for c in name)
        chars.append(0)
    return chars, offsets


def shared(tables: GoalTables, act: str, say: str, trace: bool = False) -> str:
    """The tables, the believed state and the search: once per sketch. With `say`
    (Log's final name) the robot logs its plans, failures, replans and given-up
    goals; in a traced build without it they go to the trace channel."""
    logs = bool(say) or trace
    wide_facts = len(tables.facts) >= 256
    fact_t = "uint16_t" if wide_facts else "uint8_t"
    read_fact = "pgm_read_word" if wide_facts else "pgm_read_byte"
    facts: list[int] = []
    at: list[int] = []
    per_action: list[tuple[list[int], str]] = []    # (its facts, its text)
    for action in tables.actions:
        at.append(len(facts))
        mine: list[int] = []
        for group in (action.pre, action.add, action.delete, action.fail_add,
                      action.fail_delete):
            mine.append(len(group))
            mine.extend(group)
        facts.extend(mine)
        per_action.append((mine, action.text))
    calls = []
    for action in tables.actions:
        args = list(action.args) + [0] * (tables.arity - len(action.args))
        calls.extend([action.metamethod, *args])
    plan_at: list[int] = []
    steps: list[int] = []
    need_at: list[int] = []
    needs: list[int] = []
    for goal in tables.goals:
        plan_at.append(len(steps))
        steps.extend(goal.plan)
        need_at.append(len(needs))
        for need in goal.need:
            needs.append(len(need))
            needs.extend(need)
    plan_at.append(len(steps))
    if tables.requests is not None:
        # the received goal: no plan, one need whose facts are in RAM (goal_requests.py)
        plan_at.append(len(steps))
        need_at.append(len(needs))
        needs.append(0)
    belief = [0] * tables.fact_bytes
    for fact in tables.initial:
        belief[fact >> 3] |= 1 << (fact & 7)
    forget = [0] * len(tables.metamethods)
    for action in tables.actions:
        forget[action.metamethod] = max(forget[action.metamethod], action.forget_ms)
    objects_t = "uint16_t" if len(tables.objects) >= 256 else "uint8_t"
    read_object = "pgm_read_word" if len(tables.objects) >= 256 else "pgm_read_byte"
    out = [
        "// Goals (docs/language.md §14): what the robot believes of the world's facts",
        "// that change, one bit each; the grounded actions and the compile-time plans as",
        "// tables in flash; a search without recursion for a detour when a plan fails",
        "// (commonlang/backends/cpp/goal_runtime.py says how it works)",
        f"typedef {fact_t} ColcFact;",
        f"const uint8_t COLC_FACT_BYTES = {tables.fact_bytes};",
        f"const uint16_t COLC_ACTIONS = {len(tables.actions)};",
        f"const uint8_t COLC_ARITY = {tables.arity};",
        f"const uint8_t COLC_DEPTH = {tables.depth};",
        f"const uint8_t COLC_PLAN_MAX = {tables.plan_max};",
        f"const uint32_t COLC_NODES = {tables.nodes};",
        f"const uint8_t COLC_FAILURES = {FAILURE_LIMIT};",
        f"const uint8_t COLC_LEARNT = {LEARNT_SLOTS};",
        *fact_legend(tables.facts),
        "// per action: its preconditions, what it makes true, false, and on failure",
        "// true and false, each list as its length and its fact numbers",
        f"const ColcFact colcActionFacts[{max(1, len(facts))}] PROGMEM = {{",
        *[f"    {', '.join(map(str, mine))},  // {text}" for mine, text in per_action],
        *(["    0,"] if not facts else []),
        "};",
        *_array("uint16_t", "colcActionAt", at),
        "// per action: where the actions tested first by the same fact end (the tables",
        "// are in that order: when it does not hold, none of them can run)",
        *_array("uint16_t", "colcGroupEnd", _group_ends(tables.actions)),
        "// per action: its metamethod and the objects it passes",
        *_array(objects_t, "colcActionCall", calls),
        "// per metamethod: how long what its failure taught is believed (ms, 0: always)",
        *_array("uint32_t", "colcForgetMs", forget),
        "// the goals' plans (action numbers), and per plan position what the rest needs",
        *_array("uint16_t", "colcPlanAt", plan_at),
        *_array("uint16_t", "colcPlanSteps", steps),
        *_array("uint16_t", "colcNeedAt", need_at),
        *_array("ColcFact", "colcNeeds", needs),
    ]
    if logs:
        chars, offsets = _names(tables)
        names = list(tables.objects) + [n for n, _, _ in tables.metamethods]
        out += ["// object names, then metamethod names, for the log (each ends in a NUL)",
                f"const char colcNames[{len(chars)}] PROGMEM =",
                *[f'    "{name}\\0"' for name in names[:-1]],
                f'    "{names[-1]}";' if names else '    "";',
                *_array("uint16_t", "colcNameAt", offsets)]
    out += _array("uint8_t", "colcInitial", belief)
    out.append("uint8_t colcBelief[COLC_FACT_BYTES];")
    out.append("bool colcBeliefReady = false;")
    passed = "".join(f", args[{i}]" for i in range(tables.arity))
    words = {"@READ_FACT@": read_fact, "@READ_OBJECT@": read_object, "@SAY@": say,
             "@CALL@": f"{act}(metamethod{passed})", "@OBJECTS@": str(len(tables.objects))}
    parts = [_CODE, _SAY_LOG if say else _SAY_TRACE, _LOG_CODE] if logs else \
        [_CODE, _NO_LOG_CODE]
    for code in parts:
        for word, value in words.items():
            code = code.replace(word, value)
        out.append(code)
    return "\n".join(out)


_CODE = r"""
// the search: one state per level, the action to try next at each level, the path
uint8_t colcLevels[COLC_DEPTH + 1][COLC_FACT_BYTES];
uint16_t colcTried[COLC_DEPTH];
// the plan being run when it is not the compile-time one: the steps of that plan
// that can still run, then a detour back onto it at position colcRejoinAt
uint16_t colcDetour[COLC_PLAN_MAX];
uint8_t colcDetourLength = 0;
uint8_t colcDetourAt = 0;
int16_t colcRejoinAt = -1;
int16_t colcNext = 0;       // the compile-time plan's next step otherwise
uint32_t colcVisited = 0;
uint16_t colcPath[COLC_DEPTH];      // the way the search found
uint8_t colcPathLength = 0;
int16_t colcFoundAt = -1;
// what failures taught, and when it is forgotten
ColcFact colcLearntFact[COLC_LEARNT];
uint16_t colcLearntAction[COLC_LEARNT];
uint32_t colcLearntUntil[COLC_LEARNT];
uint8_t colcLearntHeld[COLC_LEARNT];    // 0: slot free, 1: it held before, 2: it did not
const uint8_t COLC_FOUND = 0, COLC_NONE = 1, COLC_LIMIT = 2;

static void colcStart() {
    if (!colcBeliefReady) {
        memcpy_P(colcBelief, colcInitial, COLC_FACT_BYTES);
        colcBeliefReady = true;
    }
}

static bool colcHolds(const uint8_t *state, ColcFact fact) {
    return state[fact >> 3] & (1 << (fact & 7));
}

static void colcSet(uint8_t *state, ColcFact fact, bool holds) {
    if (holds) {
        state[fact >> 3] |= 1 << (fact & 7);
    } else {
        state[fact >> 3] &= ~(1 << (fact & 7));
    }
}

// whether every fact of the list at `at` in `list` holds; `at` moves past the list
static bool colcAllHold(const uint8_t *state, const ColcFact *list, uint16_t &at) {
    ColcFact count = @READ_FACT@(&list[at]);
    uint16_t end = at + 1 + count;
    bool all = true;
    for (uint16_t i = at + 1; i < end && all; i++) {
        all = colcHolds(state, @READ_FACT@(&list[i]));
    }
    at = end;
    return all;
}

static void colcSetAll(uint8_t *state, uint16_t &at, bool holds) {
    ColcFact count = @READ_FACT@(&colcActionFacts[at]);
    for (uint16_t i = at + 1; i <= at + count; i++) {
        colcSet(state, @READ_FACT@(&colcActionFacts[i]), holds);
    }
    at += 1 + count;
}

static void colcSkip(uint16_t &at) {
    at += 1 + @READ_FACT@(&colcActionFacts[at]);
}

static bool colcApplicable(const uint8_t *state, uint16_t action) {
    uint16_t at = pgm_read_word(&colcActionAt[action]);
    return colcAllHold(state, colcActionFacts, at);
}

// the first action from `action` on that can run in `state` (COLC_ACTIONS: none)
static uint16_t colcNextApplicable(const uint8_t *state, uint16_t action) {
    while (action < COLC_ACTIONS) {
        uint16_t at = pgm_read_word(&colcActionAt[action]);
        ColcFact count = @READ_FACT@(&colcActionFacts[at]);
        if (count && !colcHolds(state, @READ_FACT@(&colcActionFacts[at + 1]))) {
            action = pgm_read_word(&colcGroupEnd[action]);
            continue;
        }
        if (colcAllHold(state, colcActionFacts, at)) {
            return action;
        }
        action++;
    }
    return action;
}

// what a successful call makes true and false, or (failed) what its failure taught
static void colcApply(uint8_t *state, uint16_t action, bool failed) {
    uint16_t at = pgm_read_word(&colcActionAt[action]);
    colcSkip(at);
    if (failed) {
        colcSkip(at);
        colcSkip(at);
    }
    colcSetAll(state, at, true);
    colcSetAll(state, at, false);
}

// the largest j whose need holds in `state` (j = plan length: the goal holds), or -1
static int16_t colcRejoin(const uint8_t *state, uint8_t goal) {
    uint16_t at = pgm_read_word(&colcNeedAt[goal]);
    uint16_t steps = pgm_read_word(&colcPlanAt[goal + 1]) - pgm_read_word(&colcPlanAt[goal]);
    int16_t best = -1;
    for (uint16_t j = 0; j <= steps; j++) {
        if (colcAllHold(state, colcNeeds, at)) {
            best = j;
        }
    }
    return best;
}

static bool colcNeedHolds(const uint8_t *state, uint8_t goal, int16_t j) {
    uint16_t at = pgm_read_word(&colcNeedAt[goal]);
    for (int16_t k = 0; k < j; k++) {
        at += 1 + @READ_FACT@(&colcNeeds[at]);
    }
    return colcAllHold(state, colcNeeds, at);
}

static uint16_t colcPlanStep(uint8_t goal, int16_t j) {
    return pgm_read_word(&colcPlanSteps[pgm_read_word(&colcPlanAt[goal]) + j]);
}

// whether the rest of the detour can run from what the robot believes and leads
// back onto the plan
static bool colcDetourHolds(uint8_t goal) {
    uint8_t *state = colcLevels[0];
    memcpy(state, colcBelief, COLC_FACT_BYTES);
    for (uint8_t k = colcDetourAt; k < colcDetourLength; k++) {
        if (!colcApplicable(state, colcDetour[k])) {
            return false;
        }
        colcApply(state, colcDetour[k], false);
    }
    return colcNeedHolds(state, goal, colcRejoinAt);
}

static bool colcOnPath(const uint8_t *state, uint8_t depth) {
    for (uint8_t level = 0; level <= depth; level++) {
        if (memcmp(state, colcLevels[level], COLC_FACT_BYTES) == 0) {
            return true;
        }
    }
    return false;
}

// iterative deepening from colcLevels[0] to any need of the goal's plan, at most
// `deepest` steps and `budget` nodes: the shortest way (colcPath, colcPathLength,
// the plan position it leads to in colcFoundAt); none; or a limit reached
static uint8_t colcSearch(uint8_t goal, uint8_t deepest, uint32_t budget) {
    colcVisited = 0;
    colcPathLength = 0;
    colcFoundAt = colcRejoin(colcLevels[0], goal);
    if (colcFoundAt >= 0) {
        return COLC_FOUND;
    }
    for (uint8_t limit = 1; limit <= deepest; limit++) {
        bool cut = false;
        int16_t depth = 0;
        colcTried[0] = 0;
        while (depth >= 0) {
            uint16_t action = colcNextApplicable(colcLevels[depth], colcTried[depth]);
            if (action == COLC_ACTIONS) {
                depth--;
                continue;
            }
            colcTried[depth] = action + 1;
            uint8_t *child = colcLevels[depth + 1];
            memcpy(child, colcLevels[depth], COLC_FACT_BYTES);
            colcApply(child, action, false);
            if (colcOnPath(child, depth)) {
                continue;
            }
            if (++colcVisited > budget) {
                return COLC_LIMIT;
            }
            colcPath[depth] = action;
            colcFoundAt = colcRejoin(child, goal);
            if (colcFoundAt >= 0) {
                colcPathLength = depth + 1;
                return COLC_FOUND;
            }
            if (depth + 1 < limit) {
                depth++;
                colcTried[depth] = 0;
            } else {
                cut = true;
            }
        }
        if (!cut) {
            return COLC_NONE;
        }
    }
    return COLC_LIMIT;
}

// the steps of the plan being run that can still run, moved to the start of
// colcDetour, and in colcLevels[0] the state they lead to; returns how many
static uint8_t colcRunnable(uint8_t goal, uint16_t steps) {
    uint8_t *state = colcLevels[0];
    memcpy(state, colcBelief, COLC_FACT_BYTES);
    uint8_t kept = 0;
    int16_t from = colcNext;
    if (colcDetourAt < colcDetourLength) {
        for (uint8_t k = colcDetourAt; k < colcDetourLength; k++) {
            uint16_t action = colcDetour[k];
            if (!colcApplicable(state, action)) {
                return kept;
            }
            colcApply(state, action, false);
            colcDetour[kept++] = action;
        }
        from = colcRejoinAt;
    }
    for (int16_t j = from; j < (int16_t)steps && kept < COLC_PLAN_MAX; j++) {
        uint16_t action = colcPlanStep(goal, j);
        if (!colcApplicable(state, action)) {
            return kept;
        }
        colcApply(state, action, false);
        colcDetour[kept++] = action;
    }
    return kept;
}

// a new plan: the steps that can still run and a way from where they lead back onto
// the compile-time plan (a repair); or a way from where the robot is, if one is
// shorter (looked for with an eighth of the nodes when there is a repair)
static uint8_t colcReplan(uint8_t goal, uint16_t steps) {
    uint8_t kept = colcRunnable(goal, steps);
    uint8_t deepest = COLC_PLAN_MAX - kept < COLC_DEPTH ? COLC_PLAN_MAX - kept : COLC_DEPTH;
    uint8_t outcome = colcSearch(goal, deepest, COLC_NODES);
    uint16_t length = 0xFFFF;
    if (outcome == COLC_FOUND) {
        memcpy(&colcDetour[kept], colcPath, colcPathLength * sizeof(uint16_t));
        colcDetourLength = kept + colcPathLength;
        colcRejoinAt = colcFoundAt;
        length = colcDetourLength + steps - colcRejoinAt;
    }
    if (kept) {
        memcpy(colcLevels[0], colcBelief, COLC_FACT_BYTES);
        deepest = COLC_DEPTH;
        if (outcome == COLC_FOUND && length - 1 < deepest) {
            deepest = length - 1;
        }
        uint8_t direct = colcSearch(goal, deepest, outcome == COLC_FOUND ? COLC_NODES / 8
                                                                        : COLC_NODES);
        if (direct == COLC_FOUND && colcPathLength + steps - colcFoundAt < length) {
            memcpy(colcDetour, colcPath, colcPathLength * sizeof(uint16_t));
            colcDetourLength = colcPathLength;
            colcRejoinAt = colcFoundAt;
            outcome = COLC_FOUND;
        } else if (outcome != COLC_FOUND) {
            outcome = direct;
        }
    }
    colcDetourAt = 0;
    return outcome;
}

static void colcForgetExpired() {
    for (uint8_t slot = 0; slot < COLC_LEARNT; slot++) {
        if (colcLearntHeld[slot] && (int32_t)(millis() - colcLearntUntil[slot]) >= 0) {
            colcSet(colcBelief, colcLearntFact[slot], colcLearntHeld[slot] == 1);
            colcLearntHeld[slot] = 0;
            colcSayForgot(colcLearntAction[slot]);
        }
    }
}

// a fact a failure changed, believed until forgetMs have passed, then as before:
// its own slot if it is learnt again, else a free one, else the one due first
static void colcLearn(ColcFact fact, uint16_t action, uint32_t forgetMs) {
    uint8_t slot = COLC_LEARNT;
    for (uint8_t s = 0; s < COLC_LEARNT && slot == COLC_LEARNT; s++) {
        if (colcLearntHeld[s] && colcLearntFact[s] == fact) {
            slot = s;
        }
    }
    if (slot == COLC_LEARNT) {
        slot = 0;
        for (uint8_t s = 0; s < COLC_LEARNT; s++) {
            if (!colcLearntHeld[s]) {
                slot = s;
                break;
            }
            if ((int32_t)(colcLearntUntil[s] - colcLearntUntil[slot]) < 0) {
                slot = s;
            }
        }
        colcLearntHeld[slot] = colcHolds(colcBelief, fact) ? 1 : 2;
    }
    colcLearntFact[slot] = fact;
    colcLearntAction[slot] = action;
    colcLearntUntil[slot] = millis() + forgetMs;
}

static void colcLearnAll(uint16_t at, uint16_t action, uint32_t forgetMs) {
    ColcFact count = @READ_FACT@(&colcActionFacts[at]);
    for (uint16_t i = at + 1; i <= at + count; i++) {
        colcLearn(@READ_FACT@(&colcActionFacts[i]), action, forgetMs);
    }
}

// one step: the metamethod's call, then its effects or what its failure taught
static bool colcRun(uint16_t action) {
    const uint16_t at = action * (1 + COLC_ARITY);
    int32_t args[COLC_ARITY + 1];
    for (uint8_t i = 0; i < COLC_ARITY; i++) {
        args[i] = @READ_OBJECT@(&colcActionCall[at + 1 + i]);
    }
    uint8_t metamethod = @READ_OBJECT@(&colcActionCall[at]);
    bool done = @CALL@;
    if (done) {
        colcApply(colcBelief, action, false);
        return true;
    }
    colcSayFailed(action);
    uint32_t forgetMs = pgm_read_dword(&colcForgetMs[metamethod]);
    if (forgetMs) {
        uint16_t facts = pgm_read_word(&colcActionAt[action]);
        colcSkip(facts);
        colcSkip(facts);
        colcSkip(facts);
        colcLearnAll(facts, action, forgetMs);
        colcSkip(facts);
        colcLearnAll(facts, action, forgetMs);
    }
    colcApply(colcBelief, action, true);
    return false;
}

// colc_observe: a sensor found that a fact holds or not
static void colcObserve(ColcFact fact, bool holds) {
    colcStart();
    colcSet(colcBelief, fact, holds);
    for (uint8_t slot = 0; slot < COLC_LEARNT; slot++) {
        if (colcLearntHeld[slot] && colcLearntFact[slot] == fact) {
            colcLearntHeld[slot] = 0;     // seen: no longer a guess to forget
        }
    }
}

// colc_achieve: run goal (from 1) until it holds; false when it was given up
static bool colcAchieve(uint8_t goal) {
    colcStart();
    goal--;
    uint16_t steps = pgm_read_word(&colcPlanAt[goal + 1]) - pgm_read_word(&colcPlanAt[goal]);
    colcDetourLength = 0;
    colcDetourAt = 0;
    colcNext = 0;
    if (colcRejoin(colcBelief, goal) < (int16_t)steps) {
        colcSayPlan(goal, steps);
    }
    uint8_t failures = 0;
    while (true) {
        colcForgetExpired();
        int16_t j = colcRejoin(colcBelief, goal);
        if (j == (int16_t)steps) {
            return true;
        }
        uint16_t action;
        if (colcDetourAt < colcDetourLength && j < colcRejoinAt && colcDetourHolds(goal)) {
            action = colcDetour[colcDetourAt++];
        } else if (j >= 0) {
            colcDetourLength = 0;
            colcDetourAt = 0;
            action = colcPlanStep(goal, j);
            colcNext = j + 1;
        } else {
            uint8_t outcome = colcReplan(goal, steps);
            if (outcome != COLC_FOUND) {
                colcSayGivenUp(goal, outcome);
                return false;
            }
            colcSayReplan(goal, colcDetourLength + steps - colcRejoinAt, colcDetour[0]);
            action = colcDetour[colcDetourAt++];
        }
        if (!colcRun(action) && ++failures > COLC_FAILURES) {
            colcSayGivenUp(goal, COLC_LIMIT + 1);
            return false;
        }
    }
}
"""

_SAY_LOG = r"""
// a line of the log: Log's
static void colcSay(const String &line) {
    @SAY@(line);
}
"""

# a traced build (colc sim) of a script without Log: the lines go to the trace
# channel, as a call of `colc_goal` (the trace's `meta colc_goal "colc replan ..."`)
_SAY_TRACE = r"""
// a line of the log, for colc sim's trace only (the robots have no Log)
static void colcSay(const String &line) {
    colcTrace.print(F("Mcolc_goal"));
    colcTrace.write(' ');
    colcTrace.text(line);
    colcTrace.write('\n');
}
"""

_LOG_CODE = r"""
// the log (Log): names from flash, a line at a time
static void colcName(String &line, uint16_t number) {
    for (uint16_t at = pgm_read_word(&colcNameAt[number]); ; at++) {
        char c = pgm_read_byte(&colcNames[at]);
        if (!c) {
            break;
        }
        line += c;
    }
}

static void colcActionText(String &line, uint16_t action) {
    const uint16_t at = action * (1 + COLC_ARITY);
    colcName(line, @OBJECTS@ + @READ_OBJECT@(&colcActionCall[at]));
    line += '(';
    uint8_t metamethod = @READ_OBJECT@(&colcActionCall[at]);
    for (uint8_t i = 0; i < colcArity[metamethod]; i++) {
        if (i) {
            line += F(", ");
        }
        colcName(line, @READ_OBJECT@(&colcActionCall[at + 1 + i]));
    }
    line += ')';
}

static void colcSayPlan(uint8_t goal, uint16_t steps) {
    String line = F("colc plan ");
    line += goal + 1;
    line += ':';
    bool first = true;
    for (uint16_t j = 0; j < steps; j++) {
        if (!first && line.length() > COLC_LINE) {
            colcSay(line);
            line = F("colc plan ");
            line += goal + 1;
            line += F(" continued:");
            first = true;
        }
        line += ' ';
        colcActionText(line, colcPlanStep(goal, j));
        if (j + 1 < steps) {
            line += ',';
        }
        first = false;
    }
    colcSay(line);
}

static void colcSayFailed(uint16_t action) {
    String line = F("colc failed: ");
    colcActionText(line, action);
    colcSay(line);
}

static void colcSayForgot(uint16_t action) {
    String line = F("colc forgets what the failure of ");
    colcActionText(line, action);
    line += F(" taught");
    colcSay(line);
}

static void colcSayReplan(uint8_t goal, uint16_t steps, uint16_t next) {
    String line = F("colc replan ");
    line += goal + 1;
    line += F(": ");
    line += steps;
    line += F(" step(s), next ");
    colcActionText(line, next);
    colcSay(line);
}

static void colcSayGivenUp(uint8_t goal, uint8_t why) {
    String line = F("colc: goal ");
    line += goal + 1;
    if (why == COLC_NONE) {
        line += F(" cannot be reached from here");
    } else if (why == COLC_LIMIT) {
        line += F(": search limit reached (");
        line += COLC_DEPTH;
        line += F(" steps, ");
        line += COLC_NODES;
        line += F(" nodes), given up");
    } else {
        line += F(" given up after ");
        line += COLC_FAILURES + 1;
        line += F(" failures");
    }
    colcSay(line);
}
"""

_NO_LOG_CODE = r"""
// no Log: nothing to report
static void colcSayPlan(uint8_t, uint16_t) {}
static void colcSayFailed(uint16_t) {}
static void colcSayForgot(uint16_t) {}
static void colcSayReplan(uint8_t, uint16_t, uint16_t) {}
static void colcSayGivenUp(uint8_t, uint8_t) {}
"""


def _prototypes() -> str:
    return ("static void colcSayPlan(uint8_t goal, uint16_t steps);\n"
            "static void colcSayFailed(uint16_t action);\n"
            "static void colcSayForgot(uint16_t action);\n"
            "static void colcSayReplan(uint8_t goal, uint16_t steps, uint16_t next);\n"
            "static void colcSayGivenUp(uint8_t goal, uint8_t why);")


def runtime_text(tables: GoalTables, act: str, say: str, trace: bool = False) -> str:
    """Everything the goal members share, ready for the sketch."""
    text = shared(tables, act, say, trace)
    arity = [a for _, a, _ in tables.metamethods] or [0]
    text = text.replace("// the search: one state", _prototypes() + "\n\n// the search: one state",
                        1)
    if tables.requests is not None:
        text = _with_requests(text, tables)
    if say or trace:
        text = text.replace("// the log (Log): names from flash, a line at a time",
                            "// the log (Log): names from flash, a line at a time\n"
                            "const uint8_t COLC_LINE = 90;\n"
                            f"const uint8_t colcArity[{len(arity)}] = "
                            f"{{{', '.join(map(str, arity))}}};", 1)
    return text


def _with_requests(text: str, tables: GoalTables) -> str:
    """The runtime of a script that takes goals at run time: the received goal's need
    set tested where a plan's need is, and the reason a goal is given up kept for
    the answer."""
    parts = goal_requests.runtime_parts(tables)
    for head, part in (("static int16_t colcRejoin(const uint8_t *state, uint8_t goal) {\n",
                        "rejoin"),
                       ("static bool colcNeedHolds(const uint8_t *state, uint8_t goal, "
                        "int16_t j) {\n", "need")):
        assert head in text
        text = text.replace(head, head + parts[part], 1)
    text = text.replace("// the largest j whose need holds", parts["globals"] +
                        "\n// the largest j whose need holds", 1)
    for why, indent in (("outcome", 16), ("COLC_LIMIT + 1", 12)):
        call = f"colcSayGivenUp(goal, {why});"
        text = text.replace(call, f"colcGoalWhy = {why};\n{' ' * indent}{call}", 1)
    return text


def function_text(fn: ir.GoalRuntime, with_runtime: bool, trace: bool = False) -> str:
    """A goal member (ir.GoalRuntime) in C++; the first also brings the runtime."""
    tables = cast("GoalTables", fn.tables)
    head = runtime_text(tables, fn.act, fn.say, trace) + "\n\n" if with_runtime else ""
    if fn.part == "serve":
        return head + goal_requests.serve_text(fn, trace)
    if fn.part == "achieve":
        goal_name = fn.params[0][0]
        return (f"{head}bool {fn.name}(int32_t {goal_name}) {{\n"
                f"    return colcAchieve({goal_name});\n}}")
    fact, holds = fn.params[0][0], fn.params[1][0]
    return (f"{head}void {fn.name}(int32_t {fact}, bool {holds}) {{\n"
            f"    colcObserve({fact}, {holds});\n}}")
