"""A team robot that repairs its own part: which of its steps it may replan on
board when they fail, and the goal tables its back end writes that replanning from
(goal_tables.py, the same runtime as a single robot's goals).

The rule that keeps a repair from disturbing the team: a robot's *private* facts
are the facts none of its mates' actions can touch (its own `of="robot"` facts,
`at(ShieldBot1, hall)`, and any other fact only it changes); its *private*
actions are those whose preconditions, effects and failure effects are all
private facts. A repair uses private actions only, so it cannot change a fact a
mate relies on, and only a private step is repaired: a step that changes a shared
fact interferes with a mate's (the hand-overs are made of such steps) and its
failure goes straight to the team (handover.py).

A failed private step at position k of the robot's part is repaired when, from
what its failure leaves, private actions reach what the rest of the part needs
of the private facts: `need[k + 1]`, the regression through the robot's later
steps of the goal's private facts and what the team's later goals need of them
(its mates never change those, so the regression is sound whatever they do).
The step then runs as one on-board goal, `colc_achieve(n)`, whose compile-time
plan is the step itself: on a failure the runtime learns what the failure
taught (expiring after the robot file's forget-after), replans a detour on board
and follows it, and only a goal it gives up becomes the team failure. Where no
repair exists even from the state the plan expects, the step is a plain call, as
before: a robot carries the runtime only for steps it can repair.

The runtime's belief of the private facts follows the plain steps too: after one,
the team code observes (`colc_observe`) the private facts it changed.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

from commonlang.frontend.syntax import GroundFact
from commonlang.planning.domain import GroundAction, Grounded, State
from commonlang.planning.goal_tables import GoalTables, goal_tables, search_limits
from commonlang.planning.handover import can_fail, part
from commonlang.planning.onboard import GoalCode
from commonlang.planning.solve import Plan
from commonlang.planning.team import ROBOT, Member, Step, TeamPlan, ground_team


class Team(Protocol):
    """What a repair and a robot's program read of a team's plans
    (teamscript.TeamPlans)."""

    script: str
    members: list[Member]
    objects: dict[str, str]
    goals: list[tuple[int, str, TeamPlan]]


@dataclass(frozen=True)
class Repair:
    """One step a robot may replan on board when it fails."""

    goal: int                   # the team goal (from 1)
    step: int                   # index in that goal's team plan
    number: int                 # its on-board goal, colc_achieve(number)
    needs: frozenset            # the private facts the rest of the part needs
    detour: tuple               # the repair from the state the plan expects (texts)


@dataclass
class PartRepairs:
    """A robot's repairable steps and the tables of its on-board replanning."""

    robot: str
    repairs: list[Repair] = field(default_factory=list)
    tables: GoalTables | None = None
    facts: dict = field(default_factory=dict)     # private fact -> its number on board

    def of(self, goal: int, step: int) -> Repair | None:
        return next((r for r in self.repairs if (r.goal, r.step) == (goal, step)), None)

    def observed(self, action: GroundAction) -> list[tuple[int, bool]]:
        """(fact number, holds) the team code tells the runtime after a plain step."""
        made = [(f, False) for f in action.delete - action.add] + [(f, True) for f in action.add]
        return sorted((self.facts[f], holds) for f, holds in made if f in self.facts)


def _facts(action) -> State:
    return action.pre | action.add | action.delete | action.fail_add | action.fail_delete


def private_facts(candidates: Sequence[Step], robot: str) -> State:
    """The facts `robot`'s actions touch and no mate's action can."""
    mine: set[GroundFact] = set()
    theirs: set[GroundFact] = set()
    for step in candidates:
        (mine if step.robot == robot else theirs).update(_facts(step.action))
    return frozenset(mine - theirs)


def _private_actions(candidates, robot, private, start) -> list:
    """The robot's private actions that can ever run: every precondition holds at
    the start or is made true by some action of the team."""
    made = set(start)
    for step in candidates:
        made |= step.action.add | step.action.fail_add
    return [s.action for s in candidates if s.robot == robot and _facts(s.action) <= private
            and s.action.pre <= made]


def _states_before(plan) -> list:
    """The state before each step of a team plan, in its own order (the robot's
    private facts are the same in every order the split allows)."""
    states, state = [], plan.start
    for step in plan.steps:
        states.append(state)
        state = step.action.apply(state)
    return states


def _needs(plan, robot, private, terminal) -> list:
    """need[i] for positions 0..len(part) of the robot's part: the private facts
    that must hold before its i-th step for the rest of its part to run and leave
    `terminal`."""
    actions = [plan.steps[stage.step].action for stage in part(plan, robot)]
    need = [frozenset(terminal)]
    for action in reversed(actions):
        need.append((action.pre & private) | (need[-1] - action.add))
    return list(reversed(need))


def detour(actions: Sequence[GroundAction], start: State, wanted: State,
           depth: int) -> tuple[GroundAction, ...] | None:
    """The shortest sequence of `actions` (at most `depth`) from `start` to a state
    holding `wanted`; None when there is none."""
    if wanted <= start:
        return ()
    seen = {start}
    frontier: deque[tuple[State, tuple[GroundAction, ...]]] = deque([(start, ())])
    while frontier:
        state, path = frontier.popleft()
        if len(path) >= depth:
            continue
        for action in actions:
            if action.pre <= state:
                child = action.apply(state)
                if child in seen:
                    continue
                if wanted <= child:
                    return path + (action,)
                seen.add(child)
                frontier.append((child, path + (action,)))
    return None


def part_repairs(plans: Team, robot: str, log: bool) -> PartRepairs:
    """What `robot` of a team (teamscript.TeamPlans) can repair of its part in each
    goal, with the tables of its on-board replanning (None when it can repair
    nothing)."""
    found = PartRepairs(robot)
    if not plans.goals:
        return found
    start = plans.goals[0][2].start
    candidates = ground_team(plans.members, plans.objects)
    private = private_facts(candidates, robot)
    actions = _private_actions(candidates, robot, private, start)
    if not actions:
        return found
    depth, _ = search_limits(actions, [])
    # the regression runs from the last goal back: each goal's part must leave what
    # the later goals' parts need
    later: frozenset = frozenset()
    needs_by_goal = {}
    for number in range(len(plans.goals), 0, -1):
        plan = plans.goals[number - 1][2]
        needs_by_goal[number] = _needs(plan, robot, private, (plan.goal & private) | later)
        later = needs_by_goal[number][0]
    codes = []
    for number, (_, _, plan) in enumerate(plans.goals, 1):
        states = _states_before(plan)
        for position, stage in enumerate(part(plan, robot)):
            action = plan.steps[stage.step].action
            if not can_fail(plan, stage) or action not in actions:
                continue
            assert not stage.sends and not stage.waits   # (private: no mate waits on it)
            after = (states[stage.step] - action.fail_delete) | action.fail_add
            wanted = needs_by_goal[number][position + 1]
            way = detour(actions, after & private, wanted, depth)
            if way is None:
                continue
            repair = Repair(number, stage.step, len(found.repairs) + 1, wanted,
                            tuple(a.text for a in way))
            found.repairs.append(repair)
            codes.append(GoalCode(repair.number, wanted,
                                  Plan([action], states[stage.step] & private,
                                       action.apply(states[stage.step] & private)), 0))
    if not codes:
        return found
    touched = frozenset().union(*(_facts(a) for a in actions))
    dynamic = sorted(touched, key=lambda f: (f[0], f[1]))
    grounded = Grounded(actions, dynamic, frozenset())
    objects = [name for name, kind in plans.objects.items() if kind != ROBOT]
    forget = {}
    for member in plans.members:
        if member.robot == robot:
            forget = {name: decl.forget_ms for name, (_, decl) in member.domain.actions.items()}
    found.tables = goal_tables(grounded, start & touched, codes, objects, log, forget)
    found.facts = {fact: n for n, fact in enumerate(dynamic)}
    return found


def describe(repair: Repair) -> str:
    """How `colc plan` names a repair."""
    return ", ".join(repair.detour) or "nothing to do"

