"""The studio's Simulate button: colc sim's plan() and run() (or the fleet's), and
what the page draws of them.

What the page gets, besides each robot's path and trace as `colc sim` makes them:
- the scenario's arena (walls, boxes) and each robot's start and body radius, so
  the floor is drawn as the simulator sees it;
- marks where something happened to a robot: a bump (a bumper input pressed, set
  by the scenario or by the arena), a contact with a wall, box or robot (fleet),
  a message sent or received (fleet), each at the pose the robot had then;
- the robots that cannot be simulated (a simulator refuses their kind: simavr runs
  no ESP8266), each with its reason, while the others run (left out of the plan,
  alone or as a fleet: what the refused robot would have sent never comes).
"""

from __future__ import annotations

import bisect
import tempfile
import threading
from dataclasses import replace
from pathlib import Path
from typing import Any

from commonlang.diagnostics import CompileError
from commonlang.studio.analysis import diagnostic_json
from commonlang.studio.stopping import Stopping

MAX_POSES = 1500           # points of a path sent to the page (the animation's frames)
MAX_EVENTS = 5000
BODY_SHARE_OF_TRACK = 0.7  # as the fleet's world makes a body without a radius
_HIDDEN_SOURCES = ("pin", "servo", "motor")      # the hardware's own lines


def _thinned(items, limit):
    if len(items) <= limit:
        return list(items)
    step = len(items) / limit
    picked = [items[int(i * step)] for i in range(limit)]
    return picked + [items[-1]]


def _pairs(copy: Path, only, config_paths):
    """The (script, kind, configuration) of every target pair `only` selects."""
    from commonlang.driver import _target_names, check_source
    from commonlang.frontend.source import read_source

    front = check_source(read_source(str(copy), "CommonLang file"), config_paths)
    return [(s.name, pair.kind, pair.config) for s in front.program.scripts
            for pair in s.targets if only is None or only in _target_names(s, pair)]


def _refused(copy: Path, only, config_paths):
    """([{script, kind, config, reason}] of the pairs `only` selects that a simulator
    refuses, the number of pairs it selects)."""
    from commonlang.sim.simulator import refusals

    if not refusals(copy, only, config_paths)[0]:
        return [], None
    pairs = _pairs(copy, only, config_paths)
    refused = []
    for script, kind, config in pairs:
        own = refusals(copy, f"{script}/{config}", config_paths)[0]
        if own:
            refused.append({"script": script, "kind": kind, "config": config,
                            "reason": own[0].message.split(": ", 1)[-1]})
    return refused, len(pairs)


def _own(diagnostics, copy, path):
    own = str(copy)
    return [diagnostic_json(replace(d, file=str(path)) if d.file == own else d, str(path))
            for d in diagnostics]


def simulate(path: Path, text: str, scenario: Path | None, target: str | None,
             duration_ms: float | None, fleet: bool = False, seed: int = 0,
             stopping: threading.Event | None = None) -> dict[str, Any]:
    """Simulate `text` as the file `path` (like `colc sim`, or `colc sim --fleet`:
    every robot in one virtual time, talking through the virtual broker); the runs
    as the page draws them, or the diagnostics that stopped it. `stopping` (a
    threading.Event) set: no further robot is started."""
    from commonlang.sim.fleet import plan_fleet, run_fleet
    from commonlang.sim.simulator import compile_script, plan, run

    paths = (path.parent,)
    with tempfile.TemporaryDirectory(prefix="colc-studio-sim-") as scratch:
        copy = Path(scratch) / path.name
        copy.write_text(text, encoding="utf-8")
        scenario_path = str(scenario) if scenario else None
        refused = []
        try:
            refused, selected = _refused(copy, target or None, paths)
            if refused and len(refused) == selected:
                return {"ok": False, "skipped": refused, "diagnostics": [],
                        "message": "no robot chosen can be simulated"}
            leave_out = frozenset(f"{r['script']}/{r['config']}" for r in refused)
            if stopping is not None and stopping.is_set():
                raise Stopping("the studio is stopping")
            script = compile_script(str(copy), target or None, paths, leave_out)
            if fleet:
                fleet_plan = plan_fleet(str(copy), scenario_path, target or None, duration_ms,
                                        paths, seed, ready=script)
                runs = run_fleet(fleet_plan).runs
                scene, warnings = fleet_plan.scenario, fleet_plan.warnings
                planned_ms = fleet_plan.duration_ms
            else:
                single = plan(str(copy), scenario_path, target or None, duration_ms, paths,
                              ready=script)
                runs = run(single)
                scene, warnings, planned_ms = single.scenario, single.warnings, single.duration_ms
        except CompileError as exc:
            return {"ok": False, "skipped": refused,
                    "diagnostics": _own(exc.diagnostics, copy, path)}
        return {"ok": True, "runs": [_run_json(r, scene, fleet, path) for r in runs],
                "skipped": refused, "arena": _arena_json(scene.arena),
                "warnings": _own(warnings, copy, path),
                "scenario": scenario.name if scenario else None, "fleet": fleet,
                "duration_ms": planned_ms}


def _arena_json(arena):
    if arena is None:
        return None
    return {"walls": [list(w) for w in arena.walls], "boxes": [list(b) for b in arena.boxes],
            "wall_names": list(arena.wall_names), "box_names": list(arena.box_names)}


def _bumper_inputs(robot) -> set:
    """The names of a robot's boolean inputs that are (or share the name) bumper."""
    return {i.name for i in robot.inputs if i.type == "boolean" and
            "bumper" in {i.name} | {s.name for s in i.shared}}


def _marks(sim_run, poses):
    """[t_ms, x_mm, y_mm, kind, text] where something happened to the robot."""
    times = [p.t_ms for p in poses]
    bumpers = _bumper_inputs(sim_run.robot)
    out = []
    for e in sim_run.events:
        if e.source == "input" and e.name in bumpers and e.detail.startswith("true"):
            kind, text = "bump", f"bump: {e.name}"
        elif e.source == "world" and e.name == "contact":
            kind, text = "contact", f"contact: {e.detail}"
        elif e.source in ("send", "receive"):
            kind, text = e.source, e.detail
        else:
            continue
        if out and out[-1][0] == e.t_ms and out[-1][3] == kind and kind == "bump":
            out[-1][4] += f", {e.name}"     # both whiskers at once: one bump
            continue
        at = poses[max(0, bisect.bisect_right(times, e.t_ms) - 1)] if poses else None
        out.append([e.t_ms, at.x_mm if at else 0.0, at.y_mm if at else 0.0, kind, text])
    return out


def _run_json(sim_run, scenario, fleet, path):
    poses = sim_run.path()
    output = sim_run.output
    radius = scenario.start_of(("", output.kind, output.config, output.script,
                                f"{output.script}/{output.config}"))[3]
    return {
        "label": f"{output.script}/{output.config}" if fleet else sim_run.label,
        "script": output.script, "kind": output.kind, "config": output.config,
        "duration_ms": sim_run.end.t_ms,
        "radius_mm": radius or BODY_SHARE_OF_TRACK * sim_run.robot.track_width_mm,
        "path": [[p.t_ms, p.x_mm, p.y_mm, p.heading_deg]
                 for p in _thinned(poses, MAX_POSES)],
        "events": [[e.t_ms, e.source, e.name, e.detail]
                   for e in _thinned(sim_run.events, MAX_EVENTS)
                   if e.source not in _HIDDEN_SOURCES],
        "marks": _marks(sim_run, poses),
        "end": [sim_run.end.t_ms, sim_run.end.name, sim_run.end.detail],
        "failure": [diagnostic_json(d, str(path)) for d in sim_run.failure]}
