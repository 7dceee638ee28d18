"""Names robot files put into generated programs, checked against the target.

A robot kind's metamethods, their parameters, helpers, build parameters and import
aliases, and a configuration's constants, are written into the program as they are
(the script's own names are renamed around them instead). The schema only says each
is an identifier; here each is checked against the reserved names of the kind's
target (its keywords, the builtins and library names the program sees, and the names
colc's own generated code defines: `setup`, `loop`, `main`, the runtime helpers; a
metamethod's parameter only against keywords and generated names) and against the
other top-level names of the same robot, so that `<assign name="class">`
is an error at its line of the robot file instead of a program that does not compile.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from commonlang import targets

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.robots.model import Robot


def robot_names(robot: Robot) -> list[tuple[str, str, str, int, bool]]:
    """(what, name, file, line, top-level) of every name a robot puts into a program;
    `what` names it for a message, e.g. "parameter 'lambda' of metamethod 'Wait'"."""
    kind, config = robot.kind, robot.config
    names = []
    for meta in kind.metamethods.values():
        names.append((f"metamethod '{meta.name}'", meta.name, meta.file, meta.line, True))
        for _type, param in meta.params:
            names.append((f"parameter '{param}' of metamethod '{meta.name}'", param,
                          meta.file, meta.line, False))
    for helper in kind.helpers:
        names.append((f"helper '{helper.name}'", helper.name, kind.file, helper.line, True))
    for parameter in kind.parameters:
        names.append((f"build parameter '{parameter.name}'", parameter.name, parameter.file,
                      parameter.line, True))
    for imp in kind.imports:
        if imp.alias:
            names.append((f"import alias '{imp.alias}'", imp.alias, kind.file, imp.line, True))
    for constant in config.constants:
        names.append((f"constant '{constant.name}'", constant.name, constant.file, constant.line,
                      True))
    for helper in config.helpers:
        names.append((f"helper '{helper.name}'", helper.name, config.file, helper.line, True))
    return names


def check_robot_names(robots: Mapping[tuple[str, str], Robot], reporter: Reporter) -> None:
    """Report each robot-file name the target reserves or another top-level name of
    the same robot already takes; each file's problem once, however many pairs use it."""
    reported = set()
    for robot in robots.values():
        try:
            target = targets.load(robot.kind.target)
        except targets.TargetError:
            continue            # the build reports it, at the robot kind
        first: dict[str, tuple[str, str, int]] = {}    # name -> (what, file, line)
        for meta in robot.kind.metamethods.values():
            names = [param for _type, param in meta.params]
            for param in sorted({n for n in names if names.count(n) > 1}):
                if (meta.file, meta.line, param) not in reported:
                    reported.add((meta.file, meta.line, param))
                    reporter.error(f"metamethod '{meta.name}' has two parameters named "
                                   f"'{param}'", meta.file, meta.line, 0, code="E0416")
        for what, name, file, line, top in robot_names(robot):
            problem = None
            # a parameter is local to its metamethod: it may shadow a library name,
            # not be a keyword or a name colc's code inside the body uses
            if name in (target.reserved if top else target.keywords | target.generated):
                problem = (f"{what} is a reserved name of target {target.name} "
                           f"({_why(name, target)}), so the program would not compile")
            elif top and name in first:
                other, other_file, other_line = first[name]
                problem = (f"{what} has the name of the {other} at {other_file}:"
                           f"{other_line}; both would be defined in the program")
            if top:
                first.setdefault(name, (what, file, line))
            if problem and (file, line, name) not in reported:
                reported.add((file, line, name))
                reporter.error(problem, file, line, 0,
                               notes=[f"rename it in {file}"], code="E0417")


def _why(name, target) -> str:
    if name in target.keywords:
        # (a C++ target's keywords include the macros without parameters: NULL, HIGH)
        return target.backend_plugin().keyword_meaning
    if name in target.generated:
        return "colc's generated code defines it"
    return "a name the program's language or libraries define"
