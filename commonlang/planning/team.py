"""Teams: one plan for several robots, split into one program per robot, with the
hand-overs between them as messages.

A script is a team when its world block declares objects of type `robot`, named
after the robot configurations of its target pairs (`robot ShieldBot1, EV3_1;`).
Each robot is then an object of the planning problem: every action takes the
robot as its first parameter, and so does every fact its kind marks
`of="robot"` (where the robot is, what it carries, which ways it can drive), so
`at(ShieldBot1, hall)` and `at(EV3_1, office)` are different facts. A robot can
take a step only if its own kind declares the action (a static `can-ACTION`
fact), which is how the planner gives each goal to a robot able to reach it.

The plan pyperplan finds is a sequence of steps of all robots. Split by robot,
each program keeps its own steps in order; a step of robot B that interferes
with an earlier step of robot A on a shared fact (it needs, makes true or
false what A's step made true or false, or undoes what A's step needed) must
wait for it: A publishes a hand-over message after its step, and B waits for it
with ReceivedMessage before its own. Steps on a robot's own facts never
interfere with another robot's, so those run side by side. validate_split()
checks the claim: every order of the steps that keeps each robot's order and
every hand-over reaches the goal.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from commonlang.planning.domain import Domain, GroundAction, State, fact_text

ROBOT = "robot"


class TeamError(Exception):
    """A team the planner cannot handle; the message says why."""


@dataclass
class Member:
    robot: str                  # the robot configuration, a world object of type robot
    kind: str
    domain: Domain              # of its kind alone


@dataclass(frozen=True)
class Step:
    robot: str
    action: GroundAction        # its facts already carry the robot where they are its own

    @property
    def text(self) -> str:
        return f"{self.robot}: {self.action.text}"


@dataclass(frozen=True)
class HandOver:
    number: int
    sender: str
    after: int                  # index in the team plan of the step it follows
    receiver: str
    before: int                 # index of the step that waits for it
    facts: tuple[str, ...]      # what the receiver's step depends on (fact texts)

    @property
    def message(self) -> str:
        return f"handover{self.number}"


@dataclass
class TeamPlan:
    members: list[Member]
    steps: list[Step]           # in the planner's order
    start: State
    goal: State
    end: State
    handovers: list[HandOver] = field(default_factory=list)
    search: str = ""

    def of(self, robot: str) -> list[int]:
        """Indices of the robot's steps, in order."""
        return [i for i, step in enumerate(self.steps) if step.robot == robot]


def topic(team: str, robot: str) -> str:
    """The topic a robot of a team listens on for its hand-overs."""
    return f"colc/{team.lower()}/{robot.lower()}"


def own_facts(members: list[Member]) -> set[str]:
    return {name for m in members for name, f in m.domain.facts.items() if f.of_robot}


def check_actions(members):
    """Kinds may declare different sets of actions, but an action two kinds both
    declare must mean the same to the planner (one PDDL action serves both)."""
    seen = {}
    for member in members:
        for name, (impl, action) in member.domain.actions.items():
            # the same preconditions and effects over the same parameters
            shape = (tuple(impl.params), tuple(sorted(impl.objects.items())))
            if name in seen and (not action.same_as(seen[name][1]) or shape != seen[name][2]):
                raise TeamError(f"robot kinds {seen[name][0]} and {member.kind} declare "
                                f"action '{name}' differently")
            seen.setdefault(name, (member.kind, action, shape))


def ground_team(members, objects) -> list:
    """Every step any robot could take: (robot, action, objects of its types)."""
    own = own_facts(members)
    by_type: dict[str, list[str]] = {}
    for name, kind in objects.items():
        if kind != ROBOT:
            by_type.setdefault(kind, []).append(name)
    numbers = {name: i for i, name in enumerate(n for n, k in objects.items() if k != ROBOT)}
    steps: list[Step] = []
    for member in members:
        for name in sorted(member.domain.actions):
            impl, action = member.domain.actions[name]
            params = [p[1] for p in impl.params]
            kinds = [impl.objects.get(i) for i in range(len(impl.params))]
            for choice in itertools.product(*(by_type.get(k, []) for k in kinds)):
                binding = dict(zip(params, choice))

                def facts(uses, robot=member.robot, binding=binding):
                    return frozenset(
                        (u.name, ((robot,) if u.name in own else ()) +
                         tuple(binding[p] for p in u.params)) for u in uses)
                steps.append(Step(member.robot, GroundAction(
                    len(steps), name, tuple(choice), tuple(numbers[o] for o in choice),
                    facts(action.pre), facts(action.add), facts(action.delete),
                    # what a failure teaches: a robot that repairs its part learns it
                    facts(action.fail_add), facts(action.fail_delete),
                    cost=action.cost, can_fail=action.can_fail,
                    returns=impl.return_type)))
    return steps


def _n(text) -> str:
    return text.lower()


def domain_text(members, name="team") -> str:
    """The team's PDDL domain: a robot parameter on every action and own fact."""
    check_actions(members)
    own = own_facts(members)
    facts, actions = {}, {}
    for member in members:
        facts.update({n: f for n, f in member.domain.facts.items() if n not in facts})
        actions.update({n: a for n, a in member.domain.actions.items() if n not in actions})
    types = sorted({t for f in facts.values() for t in f.types} |
                   {t for impl, _ in actions.values() for t in impl.objects.values()})
    out = [f"(define (domain {_n(name)})", "  (:requirements :strips :typing)",
           f"  (:types {' '.join([ROBOT] + [_n(t) for t in types])} - object)",
           "  (:predicates"]
    for fact in facts.values():
        params = [f"?{chr(97 + i)} - {_n(t)}" for i, t in enumerate(fact.types)]
        if fact.name in own:
            params.insert(0, f"?r - {ROBOT}")
        out.append(f"    ({' '.join([_n(fact.name)] + params)})")
    for action in sorted(actions):
        out.append(f"    (can-{_n(action)} ?r - {ROBOT})")
    out[-1] += ")"

    def atom(use):
        robot = ["?r"] if use.name in own else []
        return "(" + " ".join([_n(use.name)] + robot + ["?" + _n(p) for p in use.params]) + ")"
    for metamethod in sorted(actions):
        impl, action = actions[metamethod]
        typed = " ".join([f"?r - {ROBOT}"] + [f"?{_n(impl.params[i][1])} - {_n(t)}"
                                               for i, t in sorted(impl.objects.items())])
        pre = [f"(can-{_n(metamethod)} ?r)"] + [atom(u) for u in action.pre]
        effects = [f"(not {atom(u)})" for u in action.delete] + [atom(u) for u in action.add]
        out += [f"  (:action {_n(metamethod)}", f"    :parameters ({typed})",
                f"    :precondition (and {' '.join(pre)})",
                f"    :effect (and {' '.join(effects)}))"]
    out.append(")")
    return "\n".join(out) + "\n"


def problem_text(members: Iterable[Member], objects: Mapping[str, str], state: State,
                 goal: State, name: str = "team-goal", domain_name: str = "team") -> str:
    by_type: dict[str, list[str]] = {}
    for obj, kind in objects.items():
        by_type.setdefault(kind, []).append(obj)
    out = [f"(define (problem {_n(name)}) (:domain {_n(domain_name)})", "  (:objects"]
    out += [f"    {' '.join(_n(n) for n in names)} - {_n(kind)}"
            for kind, names in by_type.items()]
    out[-1] += ")"
    init = sorted(state) + sorted((f"can-{n}", (m.robot,)) for m in members
                                  for n in m.domain.actions)
    out.append("  (:init")
    out += [f"    ({' '.join(_n(x) for x in (n, *a))})" for n, a in init]
    out[-1] += ")"
    goals = " ".join(f"({' '.join(_n(x) for x in (n, *a))})" for n, a in sorted(goal))
    out += [f"  (:goal (and {goals}))", ")"]
    return "\n".join(out) + "\n"


def plan_team(members: list[Member], objects: Mapping[str, str], state: State, goal: State,
              name: str = "team", seconds: float | None = None) -> TeamPlan | None:
    """The validated team plan from `state` to `goal`, split, with its hand-overs;
    None when no plan reaches the goal. Raises solve.Unreachable when that is
    proven before searching, engines.PlanTimeout after `seconds`."""
    from commonlang.planning import engines, reachability
    from commonlang.planning.solve import DEFAULT_TIMEOUT_S, Unreachable

    candidates = ground_team(members, objects)
    actions = [s.action for s in candidates]
    missing = reachability.unreachable(actions, state, goal)
    exclusive = [] if missing else reachability.exclusive_pairs(actions, state, goal)
    if missing or exclusive:
        raise Unreachable(missing, exclusive)
    found = engines.solve_pddl(domain_text(members, name),
                               problem_text(members, objects, state, goal, f"{name}-goal",
                                            name),
                               DEFAULT_TIMEOUT_S if seconds is None else seconds)
    if found == engines.UNSOLVABLE:
        return None
    assert isinstance(found, engines.Found)     # (UNSOLVABLE is the only text it returns)
    search = found.search
    if any(s.action.cost != 1 for s in candidates):
        # (its PDDL has no :action-costs yet: "optimal" counts steps)
        search += "; a team plans by steps, not by the actions' costs"
    by_name = {"(" + " ".join(_n(x) for x in (s.action.metamethod, s.robot, *s.action.args))
               + ")": s for s in candidates}
    unknown = [op for op in found.steps if op not in by_name]
    if unknown:
        raise AssertionError(f"the engine's team plan has steps colc did not ground: {unknown}")
    steps = canonical_order([by_name[op] for op in found.steps], [m.robot for m in members])
    end = state
    for step in steps:
        end = step.action.apply(end)
    plan = TeamPlan(members, steps, state, goal, end, search=search)
    problem = validate(plan)
    if problem:
        raise AssertionError(f"the engine's team plan does not validate: {problem}")
    plan.handovers = handovers(steps)
    problem = validate_split(plan)
    if problem:
        raise AssertionError(f"the team plan's split does not validate: {problem}")
    return plan


def canonical_order(steps, robots) -> list:
    """The same steps in one order that does not depend on how the search met
    them: each robot's steps keep their order, so does every pair of steps of two
    robots that interfere (the orders a split allows), and among the steps free to
    go next the first robot's goes first. pyperplan interleaves independent steps
    of two robots differently from one hash seed to the next, and the hand-overs
    are numbered in plan order."""
    after = {j: {i for i in range(j) if steps[i].robot == steps[j].robot
                 or _interference(steps[i], steps[j])} for j in range(len(steps))}
    rank = {robot: n for n, robot in enumerate(robots)}
    placed: set[int] = set()
    order: list[int] = []
    while len(order) < len(steps):
        ready = [j for j in range(len(steps)) if j not in placed and after[j] <= placed]
        first = min(ready, key=lambda j: (rank[steps[j].robot], j))
        placed.add(first)
        order.append(steps[first])
    return order


def validate(plan: TeamPlan) -> str | None:
    """The plan in its own order: every step's preconditions hold, then the goal."""
    return _run(plan.start, [plan.steps[i] for i in range(len(plan.steps))], plan.goal)


def _run(state, steps, goal):
    for number, step in enumerate(steps, 1):
        missing = step.action.pre - state
        if missing:
            return (f"step {number}, {step.text}, needs "
                    f"{', '.join(fact_text(f) for f in sorted(missing))}")
        state = step.action.apply(state)
    missing = goal - state
    if missing:
        return f"the goal's {', '.join(fact_text(f) for f in sorted(missing))} do not hold"
    return None


def _interference(first, second) -> set:
    a, b = first.action, second.action
    made = a.add | a.delete
    return (made & (b.pre | b.add | b.delete)) | (a.pre & (b.add | b.delete))


def handovers(steps: Sequence[Step]) -> list[HandOver]:
    """For each step, the latest interfering earlier step of each other robot (an
    earlier one is waited for through that robot's own order)."""
    found: list[HandOver] = []
    for j, step in enumerate(steps):
        latest: dict[str, int] = {}
        for i in range(j):
            if steps[i].robot != step.robot and _interference(steps[i], step):
                latest[steps[i].robot] = i
        for sender, i in sorted(latest.items(), key=lambda kv: kv[1]):
            shared = sorted(_interference(steps[i], step))
            found.append(HandOver(len(found) + 1, sender, i, step.robot, j,
                                  tuple(fact_text(f) for f in shared)))
    return found


def validate_split(plan: TeamPlan, limit: int = 20000) -> str | None:
    """Every order of the steps the split programs allow (each robot's own order,
    each hand-over before its waiting step) must run and reach the goal. Checks up
    to `limit` orders; None when all of them do."""
    n = len(plan.steps)
    before: dict[int, set[int]] = {j: set() for j in range(n)}
    for robot in {s.robot for s in plan.steps}:
        mine = plan.of(robot)
        for a, b in itertools.pairwise(mine):
            before[b].add(a)
    for h in plan.handovers:
        before[h.before].add(h.after)
    checked = 0

    def orders(done, order):
        nonlocal checked
        if checked >= limit:
            return None
        if len(order) == n:
            checked += 1
            problem = _run(plan.start, [plan.steps[i] for i in order], plan.goal)
            return (f"in the order {', '.join(plan.steps[i].text for i in order)}: {problem}"
                    if problem else None)
        for k in range(n):
            if k not in done and before[k] <= done:
                problem = orders(done | {k}, order + [k])
                if problem:
                    return problem
        return None
    return orders(frozenset(), [])
