"""Planning a goal with pyperplan, and checking the plan it gives.

Why pyperplan (PyPI `pyperplan`, GPL-3, pure Python, no dependencies): it reads
the very PDDL text `colc plan` prints, so what is solved is what a person sees and
can hand to any other planner; it grounds and searches in-process in milliseconds
for an errand, installs everywhere Python does (CI included), and is small
enough to keep `colc build` fast. unified-planning would add a large framework
and an engine plug-in on top of the same search for no gain here.

pyperplan plans STRIPS with unit costs. Up to OPTIMAL_LIMIT grounded operators
its A* with the LM-cut heuristic (which never overestimates) gives a plan with the
fewest steps; above that, A* with LM-cut grows too slow for a compile (seconds at
20 objects, minutes at 50), and greedy best-first search with the FF heuristic
finds a plan in a fraction of that, not always the shortest. Action costs are
written into the printed PDDL for cost-aware planners and summed for each plan.

Every plan is validated independently of the planner, by applying its steps to
the state with colc's own reading of the robot files (validate()).
"""

from __future__ import annotations

import contextlib
import io
import logging
from dataclasses import dataclass

from commonlang.planning.domain import GroundAction, State, fact_text
from commonlang.planning.pddl import domain_text, problem_text

OPTIMAL_LIMIT = 150


@dataclass
class Plan:
    steps: list[GroundAction]
    start: State                # the state it starts from
    end: State                  # the state it leaves (all steps succeeded)
    search: str = ""            # how pyperplan found it

    @property
    def cost(self) -> int:
        return sum(step.cost for step in self.steps)


def _pyperplan_task(domain, world, state, goal):
    from pyperplan import grounding
    from pyperplan.pddl.parser import Parser

    parser = Parser(None)
    parser.domInput = domain_text(domain, costs=False)
    parser.probInput = problem_text(domain, world, state, goal, costs=False)
    parsed = parser.parse_domain(read_from_file=False)
    problem = parser.parse_problem(parsed, read_from_file=False)
    return grounding.ground(problem)


def solve(domain, world, grounded, state, goal):
    """A validated Plan from `state` to `goal` (GroundFacts), or None when there is
    none. Raises AssertionError if the planner's plan does not validate."""
    from pyperplan.heuristics.lm_cut import LmCutHeuristic
    from pyperplan.heuristics.relaxation import hFFHeuristic
    from pyperplan.search.a_star import astar_search, greedy_best_first_search

    if goal <= state:
        return Plan([], state, state, "none: the goal holds")
    # pyperplan logs through the root logger and prints nothing else we want
    logger = logging.getLogger()
    level = logger.level
    logger.setLevel(logging.WARNING)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            task = _pyperplan_task(domain, world, state, goal)
            if len(task.operators) <= OPTIMAL_LIMIT:
                search = "A* with LM-cut: fewest steps"
                found = astar_search(task, LmCutHeuristic(task))
            else:
                search = (f"greedy best-first with hFF ({len(task.operators)} operators, "
                          f"over {OPTIMAL_LIMIT})")
                found = greedy_best_first_search(task, hFFHeuristic(task))
    finally:
        logger.setLevel(level)
    if found is None:
        return None
    by_name = {_operator_name(a): a for a in grounded.actions}
    steps = [by_name[op.name] for op in found]
    plan = Plan(steps, state, _end(steps, state), search)
    problem = validate(plan, goal)
    if problem:
        raise AssertionError(f"pyperplan's plan does not validate: {problem}")
    return plan


def _operator_name(action) -> str:
    return "(" + " ".join([action.metamethod.lower()] + [a.lower() for a in action.args]) + ")"


def _end(steps, state):
    for step in steps:
        state = step.apply(state)
    return state


def validate(plan, goal) -> str | None:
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


def unreachable(grounded, state, goal) -> list:
    """The goal facts no sequence of actions can make true even if nothing were ever
    made false (the delete relaxation): the facts to name when a goal fails."""
    reached = set(state)
    grew = True
    while grew:
        grew = False
        for action in grounded.actions:
            if action.pre <= reached and not action.add <= reached:
                reached |= action.add
                grew = True
    return sorted(goal - reached)
