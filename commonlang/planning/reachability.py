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
  families are those of one fact with some of its places fixed (`at(*)`,
  `placed(cup, *)`), checked on the grounded actions.
"""

from __future__ import annotations

import itertools


def reachable(actions, state) -> set:
    """Every fact the delete relaxation reaches from `state` (GroundActions'
    preconditions and add effects)."""
    reached = set(state)
    waiting = {}            # fact -> [action index], for the actions still short of it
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


def unreachable(actions, state, goal) -> list:
    """The goal facts the delete relaxation never reaches, sorted."""
    reached = reachable(actions, state)
    return sorted(f for f in goal if f not in reached)


def _family(fact, fixed):
    """The family `fact` is in when the places `fixed` are held: (name, fixed values)."""
    return fact[0], fixed, tuple(fact[1][i] for i in fixed)


def _keeps_at_most_one(actions, state, name, fixed) -> bool:
    """Whether at most one fact of each family (name, places `fixed`) holds in every
    state reachable from `state`: it does in `state`, and each action that makes one
    true needs, and makes false, one of the same family (or needs it already true)."""
    counts = {}
    for fact in state:
        if fact[0] == name:
            key = _family(fact, fixed)
            counts[key] = counts.get(key, 0) + 1
            if counts[key] > 1:
                return False
    for action in actions:
        added = {}
        for fact in action.add:
            if fact[0] == name and fact not in action.pre:
                added.setdefault(_family(fact, fixed), []).append(fact)
        for key, facts in added.items():
            if len(facts) > 1:
                return False
            swapped = any(f[0] == name and _family(f, fixed) == key and f in action.delete
                          and f not in action.add for f in action.pre)
            if not swapped:
                return False
    return True


def exclusive_pairs(actions, state, goal) -> list:
    """Pairs of goal facts that can never hold together (sorted), each pair found
    in a family that keeps at most one of its facts true."""
    names = sorted({f[0] for f in goal})
    found = []
    for name in names:
        mine = sorted(f for f in goal if f[0] == name)
        if len(mine) < 2:
            continue
        arity = len(mine[0][1])
        for size in range(arity):
            for fixed in itertools.combinations(range(arity), size):
                same = {}
                for fact in mine:
                    same.setdefault(_family(fact, fixed), []).append(fact)
                groups = [g for g in same.values() if len(g) > 1]
                if groups and _keeps_at_most_one(actions, state, name, fixed):
                    found += [(a, b) for g in groups for a, b in itertools.combinations(g, 2)]
    return sorted(set(found))
