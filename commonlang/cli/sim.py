"""`colc sim`: run a script's real generated programs against a scenario.

    colc sim X.commonlang --target ShieldBot1 --scenario whisker.toml --duration 10s
    colc sim X.commonlang --target EV3_1 --scenario whisker.toml --trace out.trace
    colc sim X.commonlang --compare --scenario whisker.toml
    colc sim X.commonlang --target ShieldBot1 --scenario whisker.toml --plot path.png
    colc sim X.commonlang --fleet --scenario fleet.toml --seed 7

Exit status: 0 simulated (and, with --compare, every target agrees, or differs only
where docs/language.md#missing-metamethods lets it: after a default for a metamethod
a robot lacks); 1 errors in the input or the targets differ; 2 wrong usage. A fault
(division by zero) is the program's own behaviour: it ends that run, and is compared like
a call. docs/simulator.md describes it all.
"""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.main import UsageError
from commonlang.cli.options import (
    add_config_path_option,
    add_duration_option,
    add_plan_timeout_option,
    add_target_option,
    plan_timeout_s,
)

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands

# what a run prints to stdout; --trace FILE gets every source
_SHOWN = ("input", "meta", "absent", "out", "fault", "end")
# and in a fleet's merged trace (`world`: contacts in an arena; `team`: what a
# team's hand-over messages mean, sim/handover_trace.py; `net`, the connections,
# with --show-protocol)
_FLEET_SHOWN = ("send", "receive", "lost", "world", "team")


def register(sub: Subcommands) -> None:
    p = sub.add_parser(
        "sim", help="simulate a script's programs (simavr, python-ev3dev2) on a scenario",
        description="Compile the script with metamethod tracing, run each target's real "
                    "program (Arduino firmware in simavr, EV3 Python on python-ev3dev2 "
                    "with a virtual clock) against a scenario, and report what it did.")
    p.add_argument("script", help="the .commonlang file")
    add_target_option(p, "; default: every target")
    p.add_argument("--scenario", metavar="FILE",
                   help="scenario file (TOML): inputs over time (default: none, 10 s)")
    add_duration_option(p, "simulated time", "the scenario's, else 10s")
    p.add_argument("--trace", metavar="FILE",
                   help="write every event (`t_ms source name detail`, pins and motor "
                        "writes included) to FILE")
    p.add_argument("--compare", action="store_true",
                   help="run every target and compare their metamethod calls; exit 1 at "
                        "the first difference")
    p.add_argument("--plot", metavar="PNG",
                   help="draw the robots' paths with the scenario's events (needs "
                        "matplotlib: pip install 'colc[sim]')")
    add_config_path_option(p)
    add_plan_timeout_option(p)
    p.add_argument("-q", "--quiet", action="store_true",
                   help="print only the summary lines, not the events")
    p.add_argument("--show-protocol", action="store_true",
                   help="also print the lines a robot sends to colc bridge (mqtt events: "
                        "the Shield-Bot's polls, subscriptions and publications)")
    p.add_argument("--fleet", action="store_true",
                   help="run every target pair of every script together in one virtual "
                        "time, talking through a virtual MQTT broker; one merged trace")
    p.add_argument("--against", metavar="SCENARIO",
                   help="with --fleet --compare: compare the fleet under --scenario with "
                        "the same fleet under SCENARIO (another network, arena, inputs)")
    p.add_argument("--sequence", metavar="SVG|PNG",
                   help="with --fleet: draw a message sequence chart (who sent what to "
                        "whom, when) to FILE.svg or FILE.png (needs matplotlib)")
    p.add_argument("--seed", type=int, default=0, metavar="N",
                   help="with --fleet: the seed of the network's loss and jitter "
                        "(default 0); the same seed gives the same run")
    p.add_argument("--broker", metavar="URL",
                   help="with --fleet: connect the simulated robots to this real MQTT "
                        "broker (mqtt://[user@]host[:port]) instead of the virtual one, "
                        "paced to the wall clock, so real robots can join in; "
                        "mqtts://... for TLS (port 8883 unless given)")
    tls = p.add_argument_group("TLS of --broker mqtts:// (docs/mqtt.md)")
    tls.add_argument("--ca-file", metavar="PEM",
                     help="the certificate authorities to trust (default: the system's)")
    tls.add_argument("--cert-file", metavar="PEM", help="a client certificate")
    tls.add_argument("--key-file", metavar="PEM", help="the client certificate's key")
    tls.add_argument("--insecure", action="store_true",
                     help="do not check the broker's certificate (self-signed test brokers only)")
    p.add_argument("--timing-tolerance", metavar="MS",
                   help="with --compare: how far the times may differ, e.g. 5 or 5ms "
                        "(steps between calls within MS + 5 %%, times within 2 MS + 2 %%; "
                        "default 5); calls and values must agree whatever it is")
    p.add_argument("-v", "--verbose", action="store_true",
                   help="say which robot files are used")
    p.set_defaults(func=run_sim)


def _tolerance(args):
    """The --timing-tolerance, as a compare.Tolerance."""
    from commonlang.sim.compare import DEFAULT_TOLERANCE, Tolerance
    from commonlang.sim.scenario import parse_time

    text = getattr(args, "timing_tolerance", None)
    if text is None:
        return DEFAULT_TOLERANCE
    if not args.compare:
        raise UsageError("--timing-tolerance goes with --compare")
    try:
        ms = parse_time(text if not text.replace(".", "", 1).isdigit() else f"{text}ms")
    except ValueError as exc:
        raise UsageError(f"--timing-tolerance: {exc}")
    if ms < 0:
        raise UsageError("--timing-tolerance: must not be negative")
    return Tolerance(ms)


def _compiled(args, only):
    """The traced compile of the pairs `only` selects, planned within --plan-timeout."""
    from commonlang.sim.simulator import compile_script

    return compile_script(args.script, only, tuple(args.config_path),
                          plan_timeout_s=plan_timeout_s(args))


def run_sim(args: argparse.Namespace, console: Console) -> int:
    from commonlang.diagnostics import CompileError
    from commonlang.sim.scenario import parse_duration
    from commonlang.sim.simulator import plan, run

    if args.compare and args.target:
        raise UsageError("--compare runs every target of the script; leave out --target")
    if (args.ca_file or args.cert_file or args.key_file or args.insecure) and not args.broker:
        raise UsageError("--ca-file, --cert-file, --key-file and --insecure go with "
                         "--broker mqtts://...")
    if args.timing_tolerance is not None and not args.compare:
        raise UsageError("--timing-tolerance goes with --compare")
    duration_ms = None
    if args.duration is not None:
        try:
            duration_ms = parse_duration(args.duration)      # (at most an hour)
        except ValueError as exc:
            raise UsageError(f"--duration: {exc}")
    if args.sequence and not args.fleet:
        raise UsageError("--sequence draws the messages of a fleet: add --fleet")
    if args.against and not (args.fleet and args.compare):
        raise UsageError("--against SCENARIO goes with --fleet --compare")
    if args.fleet:
        return _run_fleet(args, console, duration_ms)
    if args.broker:
        raise UsageError("--broker connects a fleet to a real broker: give --fleet too")
    if args.plot:
        from commonlang.sim.plot import require_matplotlib

        require_matplotlib()               # before minutes of simulation, not after
    ready = plan(args.script, args.scenario, args.target, duration_ms, args.config_path,
                 _compiled(args, args.target))
    for what, name, path in ready.robot_files:
        console.detail(f"colc: {what} '{name}': {path}")
    console.diagnostics(ready.warnings)
    if args.compare:
        per_script = Counter(output.script for output, *_ in ready.targets)
        if max(per_script.values(), default=0) < 2:
            raise UsageError(f"--compare needs a script with at least two targets; "
                             f"{args.script} has none")
    runs = run(ready)
    for sim_run in runs:
        console.info(f"colc sim: {sim_run.label}: {sim_run.end.t_ms / 1000:.3f} s simulated in "
                     f"{sim_run.wall_s:.2f} s ({sim_run.realtime_factor():.1f}x real time), "
                     f"{len(sim_run.calls)} metamethod calls, ended by {sim_run.end.name}")
        if not (args.quiet or args.compare):
            shown = _SHOWN + ("mqtt",) if args.show_protocol else _SHOWN
            for event in sim_run.events:
                if event.source in shown:
                    console.info("  " + event.line(unit=True))
    if args.trace:
        from commonlang.emit import write_files
        from commonlang.sim.simulator import trace_text

        write_files({Path(args.trace): trace_text(ready, runs)})
        console.info(f"colc sim: wrote {args.trace}")
    if args.plot:
        from commonlang.sim.plot import plot_runs

        title = f"{Path(args.script).name}" + (f" — {Path(args.scenario).name}"
                                                if args.scenario else "")
        plot_runs(runs, args.plot, title)
        console.info(f"colc sim: wrote {args.plot}")
    status = _compare(runs, console, args) if args.compare else 0
    failures = [d for sim_run in runs for d in sim_run.failure]
    if failures:           # a program that failed: after its trace, plot and comparison
        raise CompileError(failures)
    return status


def _run_fleet(args, console, duration_ms):
    """--fleet: every robot together, one merged trace."""
    from commonlang.diagnostics import CompileError
    from commonlang.sim.fleet import plan_fleet, run_fleet

    if args.plot or args.sequence:
        from commonlang.sim.plot import require_matplotlib

        require_matplotlib("--plot" if args.plot else "--sequence")  # before, not after
    if args.sequence:
        from commonlang.sim.sequence import chart_format

        chart_format(args.sequence)
    if args.compare:
        return _compare_fleets(args, console, duration_ms)
    ready = plan_fleet(args.script, args.scenario, args.target, duration_ms,
                       args.config_path, args.seed, _compiled(args, args.target))
    for what, name, path in ready.robot_files:
        console.detail(f"colc: {what} '{name}': {path}")
    console.diagnostics(ready.warnings)
    if args.broker:
        from commonlang.sim.real_broker import run_on_real_broker

        fleet = run_on_real_broker(ready, args.broker, console.info,
                                   (args.ca_file or "", args.cert_file or "",
                                    args.key_file or "", args.insecure))
    else:
        fleet = run_fleet(ready)
    simulated = max(sim_run.end.t_ms for sim_run in fleet.runs) / 1000
    plural = "s" if len(fleet.runs) != 1 else ""
    console.info(f"colc sim: fleet of {len(fleet.runs)} robot{plural}, seed {fleet.seed}: "
                 f"{simulated:.3f} s simulated in {fleet.wall_s:.2f} s "
                 f"({simulated / fleet.wall_s if fleet.wall_s else 0:.1f}x real time), "
                 f"lockstep {fleet.step_ms:g} ms")
    for name, sim_run in zip(fleet.names, fleet.runs):
        sent = sum(1 for e in sim_run.events if e.source == "send")
        received = sum(1 for e in sim_run.events if e.source == "receive")
        console.info(f"colc sim: {name} ({sim_run.robot.kind}): {len(sim_run.calls)} "
                     f"metamethod calls, {sent} sent, {received} received, "
                     f"ended by {sim_run.end.name}")
    if not args.quiet:
        shown = _SHOWN + _FLEET_SHOWN + (("net", "mqtt") if args.show_protocol else ())
        for line in fleet.lines(shown, unit=True):
            console.info("  " + line)
    if args.trace:
        from commonlang.emit import write_files
        from commonlang.sim.fleet import trace_text

        write_files({Path(args.trace): trace_text(ready, fleet)})
        console.info(f"colc sim: wrote {args.trace}")
    _fleet_pictures(args, console, ready, fleet)
    failures = [d for sim_run in fleet.runs for d in sim_run.failure]
    if failures:
        raise CompileError(failures)
    return 0


def _fleet_pictures(args, console, ready, fleet) -> None:
    """--plot (every robot's path, on the arena) and --sequence (the messages)."""
    title = f"{Path(args.script).name}" + (f" — {Path(args.scenario).name}"
                                            if args.scenario else "")
    if args.plot:
        from commonlang.sim.fleet_world import body_radius
        from commonlang.sim.plot import plot_runs

        arena = ready.scenario.arena
        plot_runs(fleet.runs, args.plot, f"{title}, seed {fleet.seed}", arena,
                  [body_radius(r) for r in ready.robots] if arena is not None else None)
        console.info(f"colc sim: wrote {args.plot}")
    if args.sequence:
        from commonlang.sim.sequence import draw_sequence

        draw_sequence(fleet, args.sequence, f"{title}, seed {fleet.seed}")
        console.info(f"colc sim: wrote {args.sequence}")


def _compare(runs, console, args):
    """Print how each run compares with its script's first; the exit status."""
    from commonlang.sim.compare import compare_runs

    tolerance = _tolerance(args)
    return _report(compare_runs(runs, tolerance), console, tolerance)


def _compare_fleets(args, console, duration_ms):
    """--fleet --compare: the file's fleet in each of its set-ups (set-up N gives
    every script its N-th target pair), every script's robot compared with its
    robot in the first set-up; with --against SCENARIO, the same fleet under
    --scenario and under SCENARIO, every robot compared with itself."""
    from dataclasses import replace

    from commonlang.sim.compare import compare_pair, compared_metamethods
    from commonlang.sim.fleet import plan_fleet, plan_setups, run_fleet

    if args.target and not args.against:
        raise UsageError("--fleet --compare runs the file's set-ups; leave out --target "
                         "(or compare two scenarios with --against)")
    for option, given in (("--trace", args.trace), ("--plot", args.plot),
                          ("--sequence", args.sequence)):
        if given:
            raise UsageError(f"{option} draws one fleet run, and --fleet --compare makes "
                             f"several: run the fleet without --compare for them")
    if args.against:
        compiled = _compiled(args, args.target)
        setups = [plan_fleet(args.script, scenario, args.target, duration_ms,
                             args.config_path, args.seed, compiled)
                  for scenario in (args.scenario, args.against)]
        scenarios = [f" under {Path(args.scenario).name if args.scenario else 'no scenario'}",
                     f" under {Path(args.against).name}"]
    else:
        setups = plan_setups(args.script, args.scenario, duration_ms, args.config_path,
                             args.seed, _compiled(args, None))
        scenarios = [""] * len(setups)
    fleets = []
    for number, ready in enumerate(setups, start=1):
        console.diagnostics(ready.warnings if number == 1 else
                            [d for d in ready.warnings if d not in setups[0].warnings])
        fleet = run_fleet(ready)
        fleets.append(fleet)
        console.info(f"colc sim: set-up {number}: {', '.join(fleet.names)}"
                     f"{scenarios[number - 1]} ({fleet.wall_s:.2f} s)")
    outcomes = []
    first = fleets[0]
    for number, fleet in enumerate(fleets[1:], start=2):
        for index, reference in enumerate(first.runs):
            # with --against the same robot, else the same script's robot
            other = fleet.runs[fleet.names.index(first.names[index])] if args.against else \
                next(r for r in fleet.runs if r.output.script == reference.output.script)
            if (other.output.kind, other.output.config) == \
                    (reference.output.kind, reference.output.config) and number > 2:
                continue              # the same robot again: compared in set-up 2
            outcome = compare_pair(reference, other,
                                   compared_metamethods((reference, other)), _tolerance(args))
            outcomes.append(replace(outcome, reference=f"{reference.label} in set-up 1",
                                    other=f"{other.label} in set-up {number}"))
    status = _report(outcomes, console, _tolerance(args))
    failures = [d for fleet in fleets for sim_run in fleet.runs for d in sim_run.failure]
    if failures:
        from commonlang.diagnostics import CompileError

        raise CompileError(failures)
    return status


def _report(outcomes, console, tolerance=None):
    """Print each comparison's outcome; the exit status (1: a divergence, of the
    values or, beyond the tolerance, of the times)."""
    from commonlang.sim.compare import (
        DEFAULT_TOLERANCE,
        Divergence,
        ExpectedDivergence,
        TimingDifference,
    )

    tolerance = tolerance or DEFAULT_TOLERANCE

    status = 0
    for outcome in outcomes:
        if isinstance(outcome, ExpectedDivergence):
            console.info(f"colc sim: {outcome.reference} and {outcome.other} differ as "
                         f"expected (docs/language.md#missing-metamethods): {outcome.summary}")
        elif isinstance(outcome, TimingDifference):
            status = 1
            console.info(f"colc sim: {outcome.reference} and {outcome.other} make the same "
                         f"calls with the same values, but their timing differs by "
                         f"{outcome.size_ms:.1f} ms (allowed {outcome.allowed_ms:.1f} ms) at "
                         f"{outcome.summary}; likely cause: {outcome.cause} "
                         "(--timing-tolerance MS allows more)")
            console.info(outcome.diff())
        elif isinstance(outcome, Divergence):
            status = 1
            console.info(f"colc sim: {outcome.reference} and {outcome.other} differ at "
                         f"{outcome.summary}")
            console.info(outcome.diff())
        else:
            console.info(f"colc sim: {outcome.reference} and {outcome.other} agree: "
                         f"{outcome.calls} metamethod calls"
                         f"{' and the fault' if outcome.fault else ''}, times at most "
                         f"{outcome.largest_gap_ms:.1f} ms apart ({tolerance.describe()})")
    return status

