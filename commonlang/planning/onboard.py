"""What goals become in the script before the checks: a few small CommonLang members
through which each back end's own replanning (goal_tables.py) reaches the script's
metamethods, and the calls that replace `achieve` and `observe`.

    boolean colc_achieve(int goal)              -- body written by the back end
    void colc_observe(int fact, boolean holds)  -- body written by the back end
    boolean colc_act(int metamethod, int a0, ...)   one branch per action metamethod
    void colc_say(string text)                  -- Log(text), when the robots have Log

The plans, the facts, the actions and the search are not CommonLang: each back end
writes them in its own language from the same tables (C++: bit sets, tables in
flash; Python: ints as bit sets). What stays CommonLang is what must go through
the language's own calls: the metamethods, checked, lowered and traced like any
other call.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.planning.domain import fact_text

if TYPE_CHECKING:
    from commonlang.planning.domain import Grounded
    from commonlang.planning.goal_tables import GoalTables
    from commonlang.planning.solve import Plan

PREFIX = "colc_"
ACHIEVE = PREFIX + "achieve"
OBSERVE = PREFIX + "observe"
ACT = PREFIX + "act"
SAY = PREFIX + "say"


@dataclass(frozen=True)
class GoalHooks:
    """What lowering needs to hand a script's goals to its back end: the tables, and
    which generated members are which (their final names are lowering's to give)."""

    tables: object              # goal_tables.GoalTables
    parts: tuple = ((ACHIEVE, "achieve"), (OBSERVE, "observe"))
    act: str = ACT
    say: str = SAY
    listen: str = "colc_goal_listen"     # goal_requests.py's members, when it has them
    answer: str = "colc_goal_answer"


@dataclass
class GoalCode:
    """One `achieve` statement and its compile-time plan."""

    number: int
    goal: frozenset             # dynamic GroundFacts to make true
    plan: Plan
    line: int
    written: frozenset = frozenset()    # the goal as written (static facts too)


def members(tables: GoalTables) -> str:
    """The generated members, as the text of a script body."""
    lines = [f"    boolean {ACHIEVE}(int goal) {{",
             "        return false;",
             "    }",
             f"    void {OBSERVE}(int fact, boolean holds) {{",
             "    }"]
    arity = tables.arity
    params = "".join(f", int a{i}" for i in range(arity))
    lines.append(f"    boolean {ACT}(int metamethod{params}) {{")
    for index, (name, count, boolean) in enumerate(tables.metamethods):
        call = f"{name}({', '.join(f'a{i}' for i in range(count))})"
        lines.append(f"        if (metamethod == {index}) {{")
        if boolean:
            lines.append(f"            return {call};")
        else:
            lines += [f"            {call};", "            return true;"]
        lines.append("        }")
    lines += ["        return false;", "    }"]
    if tables.log:
        lines += [f"    void {SAY}(string text) {{", "        Log(text);", "    }"]
    return "\n".join(lines) + "\n"


def describe_facts(grounded: Grounded) -> str:
    return ", ".join(fact_text(f) for f in grounded.dynamic)
