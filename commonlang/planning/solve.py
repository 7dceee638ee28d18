"""Planning one goal: reachability first, then an engine, then colc's own check of
the plan it gives.

    goal --reachability (delete relaxation, exclusive facts)--> Unreachable, or
    PDDL --engines (Fast Downward, else pyperplan; a time limit)--> plan
    plan --validate (our own simulation of the effects)--> Plan

The engines and why they were chosen are in engines.py. Every plan is validated
independently of the planner, by applying its steps to the state with colc's own
reading of the robot files (validate()).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.planning import engines, reachability
from commonlang.planning.domain import GroundAction, State, fact_text
from commonlang.planning.engines import (  # noqa: F401 -- raised through solve()
    EngineFailure,
    PlanningStopped,
    PlanTimeout,
)
from commonlang.planning.pddl import domain_text, problem_text

if TYPE_CHECKING:
    from commonlang.frontend.syntax import GroundFact
    from commonlang.planning.domain import Grounded

# how long one goal may take to plan unless --plan-timeout says otherwise
DEFAULT_TIMEOUT_S = 10.0


class Unreachable(Exception):
    """A goal proven out of reach before any search: the facts no action can make
    true, or the pairs of goal facts that can never hold together."""

    def __init__(self, missing=(), exclusive=()):
        self.missing, self.exclusive = list(missing), list(exclusive)
        super().__init__(self.why())

    def why(self) -> str:
        if self.missing:
            return f"no action can make {', '.join(fact_text(f) for f in self.missing)} true"
        return "; ".join(f"{fact_text(a)} and {fact_text(b)} can never hold together"
                         for a, b in self.exclusive)


@dataclass
class Plan:
    steps: list[GroundAction]
    start: State                # the state it starts from
    end: State                  # the state it leaves (all steps succeeded)
    search: str = ""            # how the engine found it
    optimal: bool = True        # proven to cost the least
    lower_bound: int | None = None      # when not: what the optimal cost is at least

    @property
    def cost(self) -> int:
        return sum(step.cost for step in self.steps)


def check_reachable(grounded: Grounded, state: State, goal: Iterable[GroundFact]) -> None:
    """Raises Unreachable when the goal is proven out of reach from `state`."""
    missing = reachability.unreachable(grounded.actions, state, goal)
    if missing:
        raise Unreachable(missing=missing)
    exclusive = reachability.exclusive_pairs(grounded.actions, state, goal)
    if exclusive:
        raise Unreachable(exclusive=exclusive)


def solve(domain, world, grounded, state, goal, seconds=DEFAULT_TIMEOUT_S, use=None):
    """A validated Plan from `state` to `goal` (GroundFacts), or None when the engine
    proves there is none. Raises Unreachable (proven before searching), PlanTimeout
    after `seconds`, EngineFailure when the engine fails, and AssertionError if the
    engine's plan does not validate."""
    if goal <= state:
        return Plan([], state, state, "none: the goal holds")
    check_reachable(grounded, state, goal)
    chosen = use or engines.engine()
    costs = chosen.honours_costs
    found = engines.solve_pddl(domain_text(domain, costs=costs),
                               problem_text(domain, world, state, goal, costs=costs),
                               seconds, chosen)
    if found == engines.UNSOLVABLE:
        return None
    search = found.search
    optimal = found.optimal
    if not costs and len({a.cost for a in grounded.actions}) > 1:
        # fewest steps is not cheapest when steps cost differently
        optimal = False
        search += (" (pyperplan reads no action costs: install Fast Downward, "
                   "pip install 'colc[planning]', to plan by cost)")
    by_name = {_operator_name(a): a for a in grounded.actions}
    unknown = [name for name in found.steps if name not in by_name]
    if unknown:
        raise AssertionError(f"{chosen.name}'s plan has steps colc did not ground: {unknown}")
    steps = [by_name[name] for name in found.steps]
    plan = Plan(steps, state, _end(steps, state), search, optimal, found.lower_bound)
    problem = validate(plan, goal)
    if problem:
        raise AssertionError(f"{chosen.name}'s plan does not validate: {problem}")
    return plan


def _operator_name(action) -> str:
    return "(" + " ".join([action.metamethod.lower()] + [a.lower() for a in action.args]) + ")"


def _end(steps, state):
    for step in steps:
        state = step.apply(state)
    return state


def validate(plan: Plan, goal: State) -> str | None:
    """None when every step's preconditions hold where it runs and the goal holds
    at the end; else what is wrong."""
    state = plan.start
    for number, step in enumerate(plan.steps, 1):
        missing = step.pre - state
        if missing:
            return (f"step {number}, {step.text}, needs "
                    f"{', '.join(fact_text(f) for f in sorted(missing))}")
        state = step.apply(state)
    missing = goal - state
    if missing:
        return f"the goal's {', '.join(fact_text(f) for f in sorted(missing))} do not hold"
    return None


def unreachable(grounded: Grounded, state: State, goal: State) -> list[GroundFact]:
    """The goal facts no sequence of actions can make true even if nothing were ever
    made false (the delete relaxation): the facts to name when a goal fails."""
    return reachability.unreachable(grounded.actions, state, goal)
