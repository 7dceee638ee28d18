"""The sweep's static HTML report: one self-contained file, no server.

Pass rates per property and per script, a plot of pass rate against each
parameter, every run with its replay command, and the worst runs run once more
here (colc sim's own functions, the same spec) for their trace and their path
picture (sim/plot.py's plot_runs, the picture `colc sim --plot` draws). A worst run
whose replay does not decide its properties as the sweep's run did is flagged:
that would be a run that is not reproducible from its seed.
"""

from __future__ import annotations

import base64
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from jinja2 import Environment, FileSystemLoader, StrictUndefined

from commonlang.diagnostics import CompileError
from commonlang.sweep import plots
from commonlang.sweep.results import Row, pass_rates
from commonlang.sweep.runs import outcome_of, sim_runs, simulate

if TYPE_CHECKING:
    from commonlang.sim.fleet import FleetPlan, FleetRun
    from commonlang.sim.simulator import CompiledScript, Plan, SimRun
    from commonlang.sweep.properties import Property
    from commonlang.sweep.sweep_file import Sweep

TEMPLATES = Path(__file__).parent
CONTEXT_LINES = 3           # trace lines shown around each deciding line


@dataclass
class WorstRun:
    row: Row
    trace_file: str         # written next to the report
    picture: str            # a data: URL of the path picture, "" when none
    # (line number, text, deciding); (None, "", False) where lines are left out
    excerpt: list[tuple[int | None, str, bool]]
    reproduced: bool


def environment() -> Environment:
    """The report's Jinja environment (autoescape on: it is HTML)."""
    env = Environment(loader=FileSystemLoader(str(TEMPLATES)), undefined=StrictUndefined,
                      autoescape=True, keep_trailing_newline=True, trim_blocks=True,
                      lstrip_blocks=True)
    env.globals.update(zip=zip, dict=dict)
    return env


def replay_worst(rows: Iterable[Row], compiled: Mapping[str, CompiledScript],
                 properties: Mapping[str, Sequence[Property]], folder: Path
                 ) -> tuple[list[WorstRun], dict[Path, str]]:
    """([WorstRun], {path: text} to write): each row run again, its trace and its
    picture (the PNG is written by plot_runs itself, atomically). `properties`
    is {script: its properties}."""
    worst, files = [], {}
    for row in rows:
        spec = row.spec
        try:
            text, ready, ran = simulate(spec, compiled[spec.script])
        except CompileError as exc:          # not simulated here either
            failed: list[tuple[int | None, str, bool]] = [(None, d.message, True)
                                                          for d in exc.diagnostics]
            worst.append(WorstRun(row, "", "", failed, not row.result.simulated_ms))
            continue
        again = outcome_of(spec, text, ran, properties[spec.script], 0.0)
        stem = f"{Path(spec.script).stem}-run-{spec.number:04d}"
        trace_path = Path(folder) / "worst" / f"{stem}.trace"
        files[trace_path] = text
        picture = _picture(ready, ran, Path(folder) / "worst" / f"{stem}.png",
                           f"{Path(spec.script).name}, run {spec.number}, seed {spec.seed}")
        deciding = {o.line for o in row.result.outcomes if not o.passed}
        lines = text.rstrip("\n").split("\n")
        shown = sorted({n for d in deciding for n in
                        range(max(1, d - CONTEXT_LINES), min(len(lines), d + CONTEXT_LINES) + 1)})
        excerpt: list[tuple[int | None, str, bool]] = []
        for n in shown:
            if excerpt and excerpt[-1][0] != n - 1:
                excerpt.append((None, "", False))      # lines left out
            excerpt.append((n, lines[n - 1], n in deciding))
        worst.append(WorstRun(row, f"worst/{stem}.trace", picture, excerpt,
                              again.outcomes == row.result.outcomes))
    return worst, files


def _picture(ready: Plan | FleetPlan, ran: list[SimRun] | FleetRun, path: Path, title: str
             ) -> str:
    from commonlang.sim.plot import plot_runs

    runs = sim_runs(ran)
    arena = getattr(ready.scenario, "arena", None) if hasattr(ran, "runs") else None
    radii = None
    if arena is not None:
        from commonlang.sim.fleet import FleetPlan
        from commonlang.sim.fleet_world import body_radius

        assert isinstance(ready, FleetPlan)     # (only a fleet's scenario has an arena)

        radii = [body_radius(r) for r in ready.robots]
    plot_runs(runs, path, title, arena, radii)
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def report_html(sweep: Sweep, table: Sequence[Row], properties: Sequence[Property],
                scripts: Sequence[str], worst: Sequence[WorstRun], command: str, cluster: str
                ) -> str:
    """The report's text."""
    overall = pass_rates(table, properties, lambda row: "")
    per_script = pass_rates(table, properties, lambda row: row.spec.script)
    charts = [(p, plots.parameter_chart(p, table, properties)) for p in sweep.parameters]
    return environment().get_template("report.html.jinja").render(
        sweep=sweep, table=table, properties=properties, scripts=scripts, worst=worst,
        command=command, cluster=cluster, overall=overall, per_script=per_script,
        scripts_chart=plots.scripts_chart(table, properties, scripts), charts=charts,
        parameter_keys=[p.key for p in sweep.parameters], percent=_percent)


def _percent(counts: tuple[int, int]) -> str:
    passed, total = counts
    return f"{100.0 * passed / total:.1f} % ({passed}/{total})" if total else "-"
