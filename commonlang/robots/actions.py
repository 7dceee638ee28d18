"""Metamethods as planning actions: reading a metamethod's <action> and checking it
against the facts its robot kind declares in <world> (docs/robots.md, "Actions for
planning").

A fact in an action is written over the metamethod's parameter names,
`placed(item, room)`; each of those parameters names a world object (its
`object="TYPE"`), so a plan's step is an ordinary call with the objects' numbers.
Every problem is an error at its line of the robot file.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from commonlang.diagnostics import Diagnostic, Severity
from commonlang.robots.model import ActionDecl, FactUse, RobotFileError

if TYPE_CHECKING:
    from pathlib import Path

    from lxml.etree import _Element

    from commonlang.robots.model import MetamethodImpl, RobotKind

_ATOM = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*\((.*)\)\s*\Z", re.S)


def _fact_use(element) -> FactUse:
    """`name(a, b)` -> FactUse (the schema has checked the shape)."""
    found = _ATOM.match(element.text or "")
    assert found is not None            # (the schema's pattern is the same)
    args = tuple(a.strip() for a in found.group(2).split(",") if a.strip())
    return FactUse(found.group(1), args)


_UNIT_MS = {"ms": 1, "s": 1000, "min": 60000}


def _milliseconds(text) -> int:
    """A forget-after duration (the schema has checked its shape) in ms; 0 without."""
    if not text:
        return 0
    found = re.fullmatch(r"(\d+)(ms|s|min)", text)
    assert found is not None            # (the schema's pattern is the same)
    return int(found.group(1)) * _UNIT_MS[found.group(2)]


def read_action(element: _Element, impl: MetamethodImpl, path: Path) -> ActionDecl:
    """The <action> of a <metamethod> element."""
    action = element.find("action")
    uses: dict[str, list[tuple[FactUse, int]]] = {"pre": [], "add": [], "del": []}
    for child in action:
        if child.tag in uses:
            uses[child.tag].append((_fact_use(child), child.sourceline))
    failure = action.find("on-failure")
    fail: dict[str, list[tuple[FactUse, int]]] = {"add": [], "del": []}
    if failure is not None:
        for child in failure:
            if child.tag in fail:
                fail[child.tag].append((_fact_use(child), child.sourceline))
    decl = ActionDecl(tuple(u for u, _ in uses["pre"]), tuple(u for u, _ in uses["add"]),
                      tuple(u for u, _ in uses["del"]), tuple(u for u, _ in fail["add"]),
                      tuple(u for u, _ in fail["del"]), int(action.get("cost", "1")),
                      action.get("can-fail", "false") in ("true", "1"), str(path),
                      action.sourceline,
                      _milliseconds(failure.get("forget-after")) if failure is not None else 0)
    # where each fact is written, for the checks
    object.__setattr__(decl, "_lines", {id(u): line for group in (uses, fail)
                                        for pairs in group.values() for u, line in pairs})
    return decl


def check_actions(kind: RobotKind) -> None:
    """Every action's facts are declared, over object parameters of the right types;
    only a boolean metamethod can fail. Raises RobotFileError with every problem."""
    problems = []

    def error(message, line) -> None:
        problems.append(Diagnostic(Severity.ERROR, message, kind.file, line, code="E0404"))

    for impl in kind.metamethods.values():
        action = impl.action
        if action is None:
            continue
        for index, kind_name in impl.objects.items():
            if impl.params[index][0] != "int":
                error(f"parameter '{impl.params[index][1]}' of metamethod '{impl.name}' "
                      f"names a world object ({kind_name}), so its type must be int",
                      impl.line)
        if action.can_fail and impl.return_type != "boolean":
            error(f"metamethod '{impl.name}' returns {impl.return_type}: only a boolean "
                  "metamethod can fail (it returns false when it did)", action.line)
        if (action.fail_add or action.fail_delete) and not action.can_fail:
            error(f"metamethod '{impl.name}' says what holds on failure but not "
                  "can-fail=\"true\"", action.line)
        types = {impl.params[i][1]: t for i, t in impl.objects.items()}
        lines = getattr(action, "_lines", {})
        for use in action.pre + action.add + action.delete + action.fail_add + \
                action.fail_delete:
            line = lines.get(id(use), action.line)
            fact = kind.facts.get(use.name)
            if fact is None:
                known = ", ".join(sorted(kind.facts)) or "none"
                error(f"action '{impl.name}' uses fact '{use.name}', which the kind's "
                      f"<world> does not declare (facts: {known})", line)
                continue
            if len(use.params) != len(fact.types):
                error(f"fact '{use.name}' takes {len(fact.types)} object(s) "
                      f"({' '.join(fact.types) or 'none'}), not {len(use.params)}, in "
                      f"action '{impl.name}'", line)
                continue
            for param, wanted in zip(use.params, fact.types):
                if param not in types:
                    error(f"'{param}' in {use} is not a parameter of '{impl.name}' that "
                          "names a world object (object=\"TYPE\")", line)
                elif types[param] != wanted:
                    error(f"'{param}' names {types[param]} objects, but fact '{use.name}' "
                          f"wants {wanted} there, in action '{impl.name}'", line)
    if problems:
        raise RobotFileError(problems)
