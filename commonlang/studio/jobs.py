"""The studio's Simulate, Build and Flash buttons: the code of `colc sim`, `colc
build` and `colc flash`, run for the page.

Build and flash run the command itself (its own argument parser and run function)
with a Console whose lines go to the page as they come, so the page shows what the
terminal would. Simulate runs the simulator's plan() and run() like `colc sim` and
hands the page what it animates: each robot's path from the drive model and its
trace.
"""

from __future__ import annotations

import argparse
import importlib
import tempfile
from dataclasses import replace
from pathlib import Path

from commonlang.console import Console
from commonlang.diagnostics import CompileError
from commonlang.exit_status import EXIT_OK, EXIT_USAGE, ending
from commonlang.studio.analysis import diagnostic_json

MAX_POSES = 1500           # points of a path sent to the page (the animation's frames)
MAX_EVENTS = 5000


class _Lines:
    """A text stream that hands each complete line to `emit(stream, line)`."""

    def __init__(self, emit, stream):
        self.emit, self.stream, self.pending = emit, stream, ""

    def write(self, text):
        self.pending += text
        while "\n" in self.pending:
            line, self.pending = self.pending.split("\n", 1)
            self.emit(self.stream, line)
        return len(text)

    def flush(self):
        if self.pending:
            self.emit(self.stream, self.pending)
            self.pending = ""

    def isatty(self):
        return False


def run_command(argv: list, emit) -> int:
    """Run one colc command (`argv[0]` names its module in commonlang.cli) the way the
    `colc` entry point does; its output goes line by line to emit(stream, line).
    Returns the exit status."""
    out, err = _Lines(emit, "out"), _Lines(emit, "err")
    parser = argparse.ArgumentParser(prog="colc", exit_on_error=False)
    sub = parser.add_subparsers(dest="command")
    importlib.import_module(f"commonlang.cli.{argv[0]}").register(sub)
    try:
        args = parser.parse_args(argv)
    except (argparse.ArgumentError, SystemExit) as exc:
        emit("err", f"colc: error: {exc}")
        return EXIT_USAGE
    console = Console(out=out, err=err)
    console.colour = False
    try:
        status = int(args.func(args, console) or EXIT_OK)
    except Exception as exc:  # noqa: BLE001 -- exit_status.ending decides, as for colc
        end = ending(exc)
        if end is None:
            raise
        console.ended(end, getattr(args, "failed_note", None))
        status = end.status
    out.flush()
    err.flush()
    return status


def _thinned(items, limit):
    if len(items) <= limit:
        return list(items)
    step = len(items) / limit
    picked = [items[int(i * step)] for i in range(limit)]
    return picked + [items[-1]]


def simulate(path: Path, text: str, scenario: Path | None, target: str | None,
             duration_ms: float | None, fleet: bool = False, seed: int = 0) -> dict:
    """Simulate `text` as the file `path` (like `colc sim`, or `colc sim --fleet`:
    every robot in one virtual time, talking through the virtual broker); the runs
    as the page draws them, or the diagnostics that stopped it."""
    from commonlang.sim.fleet import plan_fleet, run_fleet
    from commonlang.sim.simulator import plan, run

    with tempfile.TemporaryDirectory(prefix="colc-studio-sim-") as scratch:
        copy = Path(scratch) / path.name
        copy.write_text(text, encoding="utf-8")
        scenario_path = str(scenario) if scenario else None
        try:
            if fleet:
                ready = plan_fleet(str(copy), scenario_path, target or None, duration_ms,
                                   (path.parent,), seed)
                runs = run_fleet(ready).runs
            else:
                ready = plan(str(copy), scenario_path, target or None, duration_ms,
                             (path.parent,))
                runs = run(ready)
        except CompileError as exc:
            own = str(copy)
            return {"ok": False, "diagnostics": [
                diagnostic_json(replace(d, file=str(path)) if d.file == own else d,
                                str(path)) for d in exc.diagnostics]}
    out = []
    for sim_run in runs:
        poses = sim_run.path()
        out.append({
            "label": f"{sim_run.output.script}/{sim_run.output.config}" if fleet
                     else sim_run.label, "script": sim_run.output.script,
            "kind": sim_run.output.kind, "config": sim_run.output.config,
            "duration_ms": sim_run.end.t_ms,
            "path": [[p.t_ms, p.x_mm, p.y_mm, p.heading_deg]
                     for p in _thinned(poses, MAX_POSES)],
            "events": [[e.t_ms, e.source, e.name, e.detail]
                       for e in _thinned(sim_run.events, MAX_EVENTS)
                       if e.source not in ("pin", "servo", "motor")],
            "end": [sim_run.end.t_ms, sim_run.end.name, sim_run.end.detail],
            "failure": [diagnostic_json(d, str(path)) for d in sim_run.failure]})
    return {"ok": True, "runs": out,
            "warnings": [diagnostic_json(d, str(copy)) for d in ready.warnings],
            "scenario": scenario.name if scenario else None, "fleet": fleet,
            "duration_ms": ready.duration_ms}
