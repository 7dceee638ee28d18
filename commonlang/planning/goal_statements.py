"""Goal statements in a script's syntax tree: finding every `achieve` and `observe`,
putting what planning made of each in its place, and placing generated subtrees at
a position of the script, and the error of a goal whose planning ran out of time.
Shared by the planning of one robot (expand.py) and of a team (teamscript.py)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from commonlang.frontend import syntax as s

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter


def goal_statements(script: s.Script) -> list[s.Achieve | s.AchieveExpr | s.Observe]:
    """Every Achieve, AchieveExpr (achieve as a condition) and Observe of a script, in
    the order they stand in the file."""
    found = []
    stack: list[object] = [m.body for m in script.methods]     # nodes and lists of them
    while stack:
        node = stack.pop()
        if isinstance(node, list):
            stack.extend(node)
        elif isinstance(node, (s.Achieve, s.AchieveExpr, s.Observe)):
            found.append(node)
        elif isinstance(node, s.Node):
            stack.extend(value for value in vars(node).values()
                         if isinstance(value, (list, s.Node)))
    return sorted(found, key=lambda n: (n.line, n.col))


def place(node: s.Node, line: int, col: int) -> None:
    """Put a generated subtree at (line, col): where the script's world block is, the
    place a message about it can point at."""
    stack: list[object] = [node]       # nodes and lists of them
    while stack:
        item = stack.pop()
        if isinstance(item, list):
            stack.extend(item)
            continue
        if not isinstance(item, s.Node):
            continue
        for name, value in vars(item).items():
            if name.endswith("line") and isinstance(value, int):
                setattr(item, name, line)
            elif name.endswith("col") and isinstance(value, int):
                setattr(item, name, col)
            elif isinstance(value, (list, s.Node)):
                stack.append(value)


def replace_goals(script: s.Script, replacements: Mapping[s.Node, s.Node]) -> None:
    """Put each goal's replacement in its place; a goal statement without one
    (planning failed) is dropped, an `achieve` condition without one becomes
    `false`, its error already reported."""

    def expression(node):
        if isinstance(node, s.AchieveExpr):
            return replacements.get(node) or s.BoolLiteral(node.line, node.col, False)
        if isinstance(node, s.Node):
            inside(node)
        return node

    def inside(node):
        for name, value in vars(node).items():
            if isinstance(value, s.AchieveExpr):
                setattr(node, name, expression(value))
            elif isinstance(value, list):
                value[:] = [expression(v) for v in value]
            elif isinstance(value, s.Node) and not isinstance(value, s.Block):
                inside(value)
            elif isinstance(value, s.Block):
                block(value)

    def block(node):
        kept = []
        for statement in node.statements:
            if isinstance(statement, (s.Achieve, s.Observe)):
                if statement in replacements:
                    kept.append(replacements[statement])
                continue
            inside(statement)
            kept.append(statement)
        node.statements[:] = kept

    for method in script.methods:
        block(method.body)


def stopped_error(reporter: Reporter, file: str, statement: s.Node, seconds: float,
                  stopped: Exception) -> None:
    """The located error of a goal the planner gave no answer for: it hit
    --plan-timeout (engines.PlanTimeout), or failed (engines.EngineFailure)."""
    from commonlang.planning.engines import PlanTimeout

    if not isinstance(stopped, PlanTimeout):
        output = str(stopped).strip().splitlines()
        reporter.error("the planner stopped with an error of its own while planning this "
                       f"goal: {output[0] if output else 'no message'}", file, statement.line,
                       statement.col, len("achieve"),
                       notes=["its last words: " + " / ".join(output[-3:]) if output else
                              "it printed nothing", "colc wrote a PDDL the planner refused, or "
                              "the planner is broken: `colc plan FILE -o DIR` writes the PDDL "
                              "to try it with; please report it"], code="E0631")
        return
    tried = str(stopped)
    reporter.error(f"planning this goal took longer than {seconds:g} s, the planning time "
                   "limit", file, statement.line, statement.col, len("achieve"),
                   notes=[f"{tried}", "give it more time with --plan-timeout (e.g. "
                          f"--plan-timeout {max(2 * seconds, 30):g}s), or make the problem "
                          "smaller: fewer world objects, or a goal in steps (one `achieve` "
                          "for each part) (docs/language.md#planning-time-limit)"],
                   code="E0630")
