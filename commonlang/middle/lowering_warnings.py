"""The warnings lowering gives ("metamethod ... is not implemented by robot kind
..."), for some methods only.

Two users need them without a whole, error-free lowering: `colc check`/`build`
keep showing the warnings of the methods that have no error while other methods
do, and the language server lowers again only the methods an edit touched. Both
lower a copy of the script in which every other method is a stub with an empty
body: lowering reads only the bodies it lowers, so the stubs cost nothing and
cannot trip over a method the checker rejected.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Collection, Iterable, Mapping, Sequence
from typing import TYPE_CHECKING

from commonlang import targets
from commonlang.diagnostics import Reporter
from commonlang.frontend import syntax as s
from commonlang.frontend.checker import CheckedScript
from commonlang.middle.lower import lower

if TYPE_CHECKING:
    from commonlang.diagnostics import Diagnostic
    from commonlang.frontend.checker import CheckedProgram
    from commonlang.robots.model import Robot


def _stub(method):
    body = s.Block(method.body.line, method.body.col, [], method.body.end_line,
                   method.body.end_col)
    return s.Method(method.line, method.col, method.return_type, method.name, [], body,
                    method.name_col)


def lower_some(checked: CheckedProgram, checked_script: CheckedScript, robot: Robot,
               keep: Collection[s.Method], source_file: str) -> list[Diagnostic]:
    """Every diagnostic of lowering `checked_script` for `robot` with only the
    methods in `keep` (a set of syntax.Method) lowered; the others are stubs."""
    script = checked_script.script
    stubs = {}
    methods = []
    for method in script.methods:
        stub = method if method in keep else _stub(method)
        stubs[id(method)] = stub
        methods.append(stub)
    names = {name: stubs[id(method)] for name, method in checked_script.methods.items()}
    if "loop" not in names:
        # the checker reported it; lowering needs a loop to put somewhere
        loop = s.Method(script.line, script.col, s.VOID, "loop", [],
                        s.Block(script.line, script.col, []), script.name_col)
        methods.append(loop)
        names["loop"] = loop
    reduced = CheckedScript(dataclasses.replace(script, methods=methods), names,
                            checked_script.globals)
    try:
        target = targets.load(robot.kind.target)
    except targets.TargetError:
        return []                  # a build reports it, at the robot kind
    reporter = Reporter()
    lower(checked, reduced, robot, target, reporter, source_file)
    return reporter.diagnostics


def methods_without_errors(script: s.Script, diagnostics: Iterable[Diagnostic], path: str
                           ) -> set[s.Method]:
    """The methods of `script` no error of `path` points into."""
    lines = [d.line for d in diagnostics
             if d.severity.value == "error" and d.file == path and d.line]
    return {m for m in script.methods
            if not any(m.line <= line <= m.body.end_line for line in lines)}


def warnings_despite_errors(checked: CheckedProgram, robots: Mapping[tuple[str, str], Robot],
                            diagnostics: Sequence[Diagnostic], path: str, source_file: str
                            ) -> list[Diagnostic]:
    """The lowering warnings of every method without an error, for a program the
    checker found errors in (best effort: a method's error may hide its warnings)."""
    out = []
    for checked_script in checked.scripts:
        script = checked_script.script
        if any(d.severity.value == "error" and d.file == path and d.line and
               any(g.line == d.line for g in script.globals) for d in diagnostics):
            continue   # a broken global initialiser: lowering it could fail
        keep = methods_without_errors(script, diagnostics, path)
        for pair in script.targets:
            robot = robots.get((pair.kind, pair.config))
            if robot is None or not keep:
                continue
            out += [d for d in lower_some(checked, checked_script, robot, keep, source_file)
                    if d.severity.value == "warning"]
    return out
