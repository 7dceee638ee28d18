"""Before any search: can the goal be reached at all? Two cheap tests, each a
proof when it fails, so that a goal out of reach is an error in milliseconds
instead of a search through every state there is (which took minutes on a
20-item errand).

- The delete relaxation: the facts reachable if no action ever made anything
  false. A goal fact outside it can never hold (`no action can make ... true`).
  One pass per action through an index from each fact to the actions needing
  it, so the fixpoint is linear in the grounded actions.
- Facts that can never hold together: a fact family of which at most one holds
  in the start state and every action keeps it so (it makes one true only while
  making one it needs false, as `GoTo` moves `at` from room to room). Two goal
  facts of one such family exclude each other, each reachable alone. The
  families are one fact, or two, with some of their places fixed (`at(*)`;
  `free()` and `carrying(*)`; `placed(cup, *)` and `carrying(cup)`), checked on
  the grounded actions: a few dozen candidates, each one pass over the actions.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

from commonlang.frontend.syntax import GroundFact

if TYPE_CHECKING:
    from commonlang.planning.domain import GroundAction

# a fact name and the places of it held fixed
Spec = tuple[str, tuple[int, ...]]


def reachable(actions: Sequence[GroundAction], state: Iterable[GroundFact]) -> set[GroundFact]:
    """Every fact the delete relaxation reaches from `state` (GroundActions'
    preconditions and add effects)."""
    reached = set(state)
    waiting: dict[GroundFact, list[int]] = {}   # fact -> the actions still short of it
    missing = []            # action index -> how many of its preconditions are not reached
    ready = []
    for i, action in enumerate(actions):
        short = [f for f in action.pre if f not in reached]
        missing.append(len(short))
        for fact in short:
            waiting.setdefault(fact, []).append(i)
        if not short:
            ready.append(i)
    while ready:
        action = actions[ready.pop()]
        for fact in action.add:
            if fact in reached:
                continue
            reached.add(fact)
            for j in waiting.pop(fact, ()):
                missing[j] -= 1
                if missing[j] == 0:
                    ready.append(j)
    return reached


def unreachable(actions: Sequence[GroundAction], state: Iterable[GroundFact],
                goal: Iterable[GroundFact]) -> list[GroundFact]:
    """The goal facts the delete relaxation never reaches, sorted."""
    reached = reachable(actions, state)
    return sorted(f for f in goal if f not in reached)


def _specs(facts) -> list:
    """Every (fact name, places held fixed) the facts allow: `at` with none fixed,
    `placed` with its item fixed, ..."""
    arity: dict[str, int] = {}
    for fact in facts:
        arity.setdefault(fact[0], len(fact[1]))
    return [(name, fixed) for name in sorted(arity)
            for size in range(arity[name] + 1)
            for fixed in itertools.combinations(range(arity[name]), size)]


def _families(specs) -> list:
    """Candidate families: one spec, or two of different facts holding as many
    places fixed (`free()` with `carrying(*)`, `placed(item, *)` with
    `carrying(item)`)."""
    found: list[tuple[Spec, ...]] = [(spec,) for spec in specs]
    found += [(a, b) for a, b in itertools.combinations(specs, 2)
              if a[0] != b[0] and len(a[1]) == len(b[1])]
    return found


def _key(family, fact):
    """Which instance of `family` the fact is in (the values of its fixed places),
    or None when it is not in the family."""
    for name, fixed in family:
        if fact[0] == name:
            return tuple(fact[1][i] for i in fixed)
    return None


def _keeps_at_most_one(actions, state, family) -> bool:
    """Whether at most one fact of each instance of `family` holds in every state
    reachable from `state`: it does in `state`, and each action that makes one
    true needs, and makes false, one of the same instance."""
    counts: dict[tuple[str, ...], int] = {}     # an instance's key -> its facts that hold
    for fact in state:
        key = _key(family, fact)
        if key is not None:
            counts[key] = counts.get(key, 0) + 1
            if counts[key] > 1:
                return False
    for action in actions:
        added: dict[tuple[str, ...], int] = {}
        for fact in action.add:
            key = _key(family, fact)
            if key is not None and fact not in action.pre:
                added[key] = added.get(key, 0) + 1
        for key, count in added.items():
            if count > 1:
                return False
            if not any(_key(family, f) == key and f in action.delete and f not in action.add
                       for f in action.pre):
                return False
    return True


def exclusive_pairs(actions: Sequence[GroundAction], state: Iterable[GroundFact],
                    goal: Iterable[GroundFact]) -> list[tuple[GroundFact, GroundFact]]:
    """Pairs of goal facts that can never hold together (sorted): both in one
    instance of a family that keeps at most one of its facts true."""
    facts = set(state) | set(goal)
    for action in actions:
        facts |= action.pre | action.add | action.delete
    found: set[tuple[GroundFact, GroundFact]] = set()
    for family in _families(_specs(facts)):
        same: dict[tuple[str, ...], list[GroundFact]] = {}
        for fact in goal:
            key = _key(family, fact)
            if key is not None:
                same.setdefault(key, []).append(fact)
        groups = [sorted(g) for g in same.values() if len(g) > 1]
        if groups and _keeps_at_most_one(actions, state, family):
            found.update(pair for g in groups for pair in itertools.combinations(g, 2))
    return sorted(found)
