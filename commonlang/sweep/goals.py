"""`goal = "placed(cup, office)"` properties: the call that reaches a goal.

A team script's goals are planned once, at compile time, over all its robots
(planning/teamscript.py), so the step that makes a goal true is fixed: the last
step of the goal's team plan, which the trace shows as that robot's metamethod
call with the world objects' numbers (`PutDown 3 2`). colc plans the script again
here, as `colc plan` does, to find it. A script that plans on board replans as
it goes and may reach a goal by any step: its goals are not resolved (declare the
call with `called`).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError, Reporter

if TYPE_CHECKING:
    from pathlib import Path

    from commonlang.sweep.properties import Property


def goal_calls(script: str, config_paths: Iterable[str | Path] = ()) -> dict[str, tuple[str, str]]:
    """{goal text without spaces: (robot configuration, "Metamethod n m")} of the
    team goals of `script`; {} when it has none (or does not plan)."""
    from commonlang.driver import check_source
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import read_source
    from commonlang.planning.expand import planned
    from commonlang.planning.teamscript import TeamPlans
    from commonlang.robots.files import search_path

    try:
        source = read_source(str(script), "CommonLang file")
        check_source(source, config_paths)
        reporter = Reporter()
        _, plans = planned(parse(source, reporter), search_path(source.path, config_paths),
                           reporter)
    except CompileError:
        return {}           # the compile said it; a script that compiled plans here too
    calls = {}
    for plans_of_script in plans.values():
        if not isinstance(plans_of_script, TeamPlans):
            continue
        for _, text, plan in plans_of_script.goals:
            if plan.steps:
                last = plan.steps[-1]
                call = " ".join([last.action.metamethod, *map(str, last.action.numbers)])
                calls[_key(text)] = (last.robot, call)
    return calls


def _key(text: str) -> str:
    return re.sub(r"\s+", "", text)


def resolve(properties: Iterable[Property], calls: Mapping[str, tuple[str, str]]
            ) -> tuple[Property, ...]:
    """The properties with each goal's call and robot filled in from `calls`
    (goal_calls of one script); a goal the script does not plan keeps no call,
    and so fails (at the run's last line)."""
    out = []
    for prop in properties:
        if prop.kind == "goal" and _key(prop.what) in calls:
            robot, call = calls[_key(prop.what)]
            out.append(replace(prop, call=call, robot=prop.robot or robot))
        else:
            out.append(prop)
    return tuple(out)
