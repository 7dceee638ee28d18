"""Reducing a failing program further than Hypothesis gets in the time it has.

Hypothesis shrinks the choices a program was drawn from; on a program of a hundred
lines it needs thousands of runs, a few hundred of which fit in a minute. This
pass works on the syntax tree instead, the way C-Reduce does: delete chunks of
statements (halves, then quarters, ..., then single ones, outermost lists first),
replace an `if` by one of its branches, drop a global nobody reads, and keep each
change after which the program still fails the same way (`still_fails`). A change
that leaves the program ill-typed is simply refused by colc, so it fails that test
and is undone. Methods setup() no longer calls disappear with it.
"""

from __future__ import annotations

import copy
import time

from program_tree import Binary, Block, For, If, Lit, Log, Var, While
from reference_model import Limits, TooBig, run_model


def reduce_program(program, still_fails, seconds: float, limits=None):
    """The smallest program the passes find within `seconds` that still fails."""
    limits = limits or Limits()
    deadline = time.monotonic() + seconds
    current = program
    progress = True
    while progress and time.monotonic() < deadline:
        progress = False
        k = 0
        while k < len(statement_lists(current)):
            size = len(statement_lists(current)[k])
            while size >= 1:
                start = 0
                while start < len(statement_lists(current)[k]):
                    smaller = _attempt(current, _delete(k, start, size), still_fails,
                                       limits, deadline)
                    if smaller is None:
                        start += size
                    else:                       # the next chunk moved to `start`
                        current, progress = smaller, True
                        if k >= len(statement_lists(current)):
                            break
                if k >= len(statement_lists(current)):
                    break
                size //= 2
            k += 1
        for edit in [*_branches(current), *_globals(current)]:
            smaller = _attempt(current, edit, still_fails, limits, deadline)
            if smaller is not None:
                current, progress = smaller, True
    return current


def _attempt(program, edit, still_fails, limits, deadline):
    """The edited copy of program when it still fails, else None."""
    from programs import called_methods

    if time.monotonic() > deadline:
        return None
    candidate = copy.deepcopy(program)
    if not edit(candidate):
        return None
    setup, loop = candidate.method("setup"), candidate.method("loop")
    helpers = [m for m in candidate.methods if m.role not in ("setup", "loop")]
    candidate.methods = [*called_methods(helpers, setup), setup, loop]
    candidate._source = None
    candidate.number_lines()
    try:
        candidate.outcome = run_model(candidate, limits)
    except TooBig:
        return None
    except (KeyError, TypeError, RecursionError):
        return None         # a declaration went (ill-typed: colc would say so), or a base case
    return candidate if still_fails(candidate) else None


def statement_lists(program):
    """Every statement list, setup() first, outer lists before inner ones."""
    methods = sorted(program.methods, key=lambda m: m.role != "setup")
    found = []
    for method in methods:
        _collect(method.body, found)
    return found


def _collect(body, found):
    found.append(body)
    for s in body:
        if isinstance(s, If):
            branch = s
            while True:
                _collect(branch.then, found)
                if isinstance(branch.orelse, If):
                    branch = branch.orelse
                    continue
                if branch.orelse is not None:
                    _collect(branch.orelse, found)
                break
        elif isinstance(s, (For, While, Block)):
            _collect(s.body, found)


def _delete(k, start, size):
    def edit(candidate):
        lists = statement_lists(candidate)
        if k >= len(lists) or start >= len(lists[k]):
            return False
        del lists[k][start:start + size]
        return True
    return edit


def _branches(program):
    """Edits replacing an `if` by its then-branch, by its else-branch, or dropping
    its else."""
    for k, body in enumerate(statement_lists(program)):
        for i, s in enumerate(body):
            if isinstance(s, If):
                yield _replace_if(k, i, "then")
                if s.orelse is not None:
                    yield _replace_if(k, i, "else")
                    yield _replace_if(k, i, "no else")


def _replace_if(k, i, how):
    def edit(candidate):
        lists = statement_lists(candidate)
        if k >= len(lists) or i >= len(lists[k]) or not isinstance(lists[k][i], If):
            return False
        body = lists[k]
        s = body[i]
        if how != "then" and s.orelse is None:
            return False
        if how == "then":
            body[i:i + 1] = s.then
        elif how == "no else":
            s.orelse = None
        elif isinstance(s.orelse, If):
            body[i] = s.orelse
        else:
            body[i:i + 1] = s.orelse
        return True
    return edit


def _globals(program):
    """Edits dropping a global with the line setup() logs it on."""
    for type_, name, _ in program.globals:
        if name != "calls":
            yield _drop_global(name)


def _drop_global(name):
    def edit(candidate):
        if all(g[1] != name for g in candidate.globals):
            return False
        candidate.globals = [g for g in candidate.globals if g[1] != name]
        setup = candidate.method("setup")
        setup.body = [s for s in setup.body if not _logs_global(s, name)]
        return True
    return edit


def _logs_global(s, name) -> bool:
    if not isinstance(s, Log) or not isinstance(s.text, Binary):
        return False
    left, right = s.text.left, s.text.right
    shown = right.args[0] if getattr(right, "name", None) == "show" else right
    return isinstance(left, Lit) and left.value == f"{name} " and \
        isinstance(shown, Var) and shown.name == name
