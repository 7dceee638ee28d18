"""`colc sweep`: scripts against a family of scenarios, on Dask.

    colc sweep examples/Relay.commonlang examples/sweeps/relay-loss.toml -o out/
    colc sweep class/ grading.toml --workers 2
    colc sweep X.commonlang S.toml --scheduler tcp://127.0.0.1:8786

Every run is an ordinary `colc sim` (or `colc sim --fleet`) of one script against
one run's scenario (written to DIR/scenarios/), checked against the sweep's
properties; DIR gets results.csv, results.json and report.html (docs/sweeps.md).
Exit status: 0 swept (whatever the properties say), 1 errors in the input (the
sweep file, or no script compiles), 2 wrong usage.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.main import UsageError

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands

WORST = 3


def register(sub: Subcommands) -> None:
    p = sub.add_parser(
        "sweep", help="run scripts against many scenarios (on Dask) and tabulate "
                      "properties of each run",
        description="Run each script against every scenario a sweep file declares (a "
                    "base scenario and parameters over grids and seeded random ranges), "
                    "check the sweep's properties on every run's trace, and write the "
                    "results as CSV, JSON and a static HTML report.")
    p.add_argument("files", nargs="+", metavar="SCRIPT... SWEEP.toml",
                   help="the .commonlang scripts (or folders of them), then the sweep file")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="where the results go (default: build/sweep-SWEEPNAME)")
    how = p.add_mutually_exclusive_group()
    how.add_argument("--workers", type=int, metavar="N",
                     help="a LocalCluster of N worker processes (default: this "
                          "machine's cores)")
    how.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                     help="run on the Dask cluster of this scheduler instead")
    how.add_argument("--serial", action="store_true",
                     help="no Dask: one run after the other in this process")
    p.add_argument("--worst", type=int, default=WORST, metavar="N",
                   help=f"how many of the worst runs the report shows with their trace "
                        f"and picture (default {WORST})")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="no line per finished run, only the summary")
    p.set_defaults(func=run_sweep, failed_note="")


def _scripts(words):
    scripts = []
    for word in words:
        path = Path(word)
        if path.is_dir():
            found = sorted(str(p) for p in path.glob("*.commonlang"))
            if not found:
                raise UsageError(f"{word} holds no .commonlang script")
            scripts += found
        else:
            scripts.append(word)
    return list(dict.fromkeys(scripts))


def run_sweep(args: argparse.Namespace, console: Console) -> int:
    from commonlang.sweep.sweep_file import load_sweep

    if len(args.files) < 2 or not args.files[-1].endswith(".toml"):
        raise UsageError("give the scripts, then the sweep file: colc sweep SCRIPT... "
                         "SWEEP.toml")
    if args.workers is not None and args.workers < 1:
        raise UsageError("--workers N needs N of 1 or more")
    if args.worst < 0:
        raise UsageError("--worst N needs N of 0 or more")
    scripts = _scripts(args.files[:-1])
    sweep = load_sweep(args.files[-1])
    folder = Path(args.output or Path("build") / f"sweep-{Path(sweep.file).stem}")
    from commonlang.sim.plot import require_matplotlib

    require_matplotlib()                # the report's plots: say so before the runs
    compiled = _compile(scripts, sweep, console)
    return _sweep(args, console, sweep, folder, compiled)


def _compile(scripts, sweep, console):
    """{script: CompiledScript} of the scripts that compile; the others' diagnostics
    printed (a class's broken script is graded as not compiling, not an abort)."""
    from commonlang.diagnostics import CompileError
    from commonlang.sim.simulator import compile_script

    compiled, broken = {}, []
    for script in scripts:
        try:
            compiled[script] = compile_script(script, sweep.target, sweep.config_paths)
        except CompileError as exc:
            console.diagnostics(exc.diagnostics, failed_note=None)
            broken.append(script)
    for script in broken:
        console.info(f"colc sweep: {script} does not compile; it is left out of the sweep")
    if not compiled:
        from commonlang.diagnostics import Diagnostic, Severity

        raise CompileError([Diagnostic(Severity.ERROR, "no script compiles, "
                                       "so nothing was swept", code="E1105")])
    return compiled


def _sweep(args, console, sweep, folder, compiled) -> int:
    """Write the runs' scenarios, run them, write the tables and the report."""
    from commonlang.emit import write_files
    from commonlang.sweep import results
    from commonlang.sweep.report import replay_worst, report_html
    from commonlang.sweep.runs import check_scenarios, make_runs, scenario_files

    scenarios = scenario_files(sweep, folder)
    write_files({Path(path): text for _, _, _, path, text in scenarios})
    check_scenarios(scenarios)
    _check_plans(sweep, compiled, scenarios[0], console)
    properties = _resolved(sweep, compiled)
    specs = make_runs(sweep, list(compiled), scenarios)
    total = len(specs)

    def finished(result, done, total) -> None:
        if not args.quiet:
            failed = [f"{p.name} failed at {o.t_ms:.0f} ms" for p, o in
                      zip(sweep.properties, result.outcomes) if not o.passed]
            console.info(f"colc sweep: [{done}/{total}] {Path(result.script).name} run "
                         f"{result.number}: "
                         f"{len(result.outcomes) - result.failed}/{len(result.outcomes)} "
                         f"passed" + (f" ({'; '.join(failed)})" if failed else "") +
                         (f", the program failed: {result.failure}" if result.failure
                          else ""))

    if args.serial:
        from commonlang.sweep.dask_runner import run_serial

        cluster = "this process, one run after the other (--serial)"
        console.info(f"colc sweep: {total} runs in {cluster}")
        done = run_serial(specs, compiled, properties, finished)
    else:
        from commonlang.sweep.dask_runner import run_on_dask

        workers = args.workers or os.cpu_count() or 1
        described = []

        def on_cluster(text) -> None:
            described.append(text)
            console.info(f"colc sweep: {total} runs on {text}")
        done = run_on_dask(specs, compiled, properties,
                           None if args.scheduler else workers, args.scheduler,
                           finished, on_cluster)
        cluster = described[0] if described else "Dask"
    table = results.rows(specs, done)
    keys = [p.key for p in sweep.parameters]
    worst, files = replay_worst(results.worst(table, args.worst), compiled, properties,
                                folder)
    command = "colc sweep " + " ".join(args.files) + \
        (f" -o {args.output}" if args.output else "")
    files[folder / "results.csv"] = results.csv_text(table, keys, sweep.properties)
    files[folder / "results.json"] = results.json_text(sweep, table, sweep.properties)
    files[folder / "report.html"] = report_html(sweep, table, sweep.properties,
                                                list(compiled), worst, command, cluster)
    write_files(files)
    _summary(console, sweep, table, compiled, worst)
    console.info(f"colc sweep: wrote {folder / 'results.csv'}, {folder / 'results.json'} "
                 f"and {folder / 'report.html'}")
    return 0


def _resolved(sweep, compiled) -> dict:
    """{script: its properties}, a `goal` resolved to the call that reaches it in
    that script's team plan; a goal no script plans is an error at its property."""
    from commonlang.diagnostics import CompileError, Diagnostic, Severity
    from commonlang.sweep.goals import goal_calls, resolve

    if not any(p.kind == "goal" for p in sweep.properties):
        return dict.fromkeys(compiled, sweep.properties)
    resolved = {script: resolve(sweep.properties, goal_calls(script, sweep.config_paths))
                for script in compiled}
    problems = []
    for index, prop in enumerate(sweep.properties):
        if prop.kind == "goal" and not any(r[index].call for r in resolved.values()):
            problems.append(Diagnostic(
                Severity.ERROR, f"property '{prop.name}': no team script of the sweep plans "
                f"the goal {prop.what}", sweep.file, prop.line,
                notes=("a team script's goals are planned when it compiles (colc plan shows "
                       "them); a script that replans on board may reach a goal by any "
                       "step: declare the call that reaches it with `called`",),
                code="E1104"))
    if problems:
        raise CompileError(problems)
    return resolved


def _check_plans(sweep, compiled, first, console):
    """Plan (run nothing) each script against the first run's scenario: its
    problems and warnings once, here, not once per run on the workers."""
    from commonlang.diagnostics import CompileError
    from commonlang.sim.scenario import load_scenario

    _, seed, _, path, text = first
    scenario = load_scenario(path, text)
    problems, warnings = [], []
    for script, ready in compiled.items():
        try:
            if sweep.fleet:
                from commonlang.sim.fleet import plan_fleet

                planned = plan_fleet(script, path, sweep.target, None, sweep.config_paths,
                                     seed, ready=ready, scenario=scenario)
            else:
                from commonlang.sim.simulator import plan

                planned = plan(script, path, sweep.target, None, sweep.config_paths,
                               ready=ready, scenario=scenario)
        except CompileError as exc:
            problems += [d for d in exc.diagnostics if d not in problems]
            continue
        warnings += [d for d in planned.warnings if d not in warnings]
    console.diagnostics(warnings, failed_note=None)
    _check_robots(sweep, compiled, problems)
    if problems:
        raise CompileError(problems)


def _check_robots(sweep, compiled, problems) -> None:
    """A property's `robot` must name a robot of some script."""
    from commonlang.diagnostics import Diagnostic, Severity

    names = set().union(*(ready.names for ready in compiled.values()))
    for prop in sweep.properties:
        if prop.robot is not None and prop.robot not in names:
            line, col, length = prop.robot_at
            problems.append(Diagnostic(
                Severity.ERROR, f"property '{prop.name}': robot '{prop.robot}' is no robot "
                f"of the scripts (their names: {', '.join(sorted(names))})", sweep.file,
                line, col, length, code="E1104"))


def _summary(console, sweep, table, compiled, worst) -> None:
    from commonlang.sweep.results import pass_rates

    per_script = pass_rates(table, sweep.properties, lambda row: row.spec.script)
    for script in compiled:
        rates = ", ".join(f"{p.name} {per_script[script, p.name][0]}/"
                          f"{per_script[script, p.name][1]}" for p in sweep.properties)
        console.info(f"colc sweep: {script}: {rates}")
    unsimulated = [row for row in table if row.result.failure.startswith("not simulated")]
    if unsimulated:
        first = unsimulated[0]
        console.info(f"colc sweep: warning: {len(unsimulated)} run"
                     f"{'s' if len(unsimulated) != 1 else ''} could not be simulated, "
                     f"their properties counted as failed (the first: run "
                     f"{first.spec.number} of {first.spec.script}: {first.result.failure})")
    for item in worst:
        if not item.reproduced:
            console.info(f"colc sweep: warning: run {item.row.spec.number} of "
                         f"{item.row.spec.script} decided its properties differently when "
                         f"run again: it is not reproducible from its seed")
