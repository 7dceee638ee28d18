"""Differential testing of colc at scale: thousands of random programs, every
distinct divergence shrunk to a minimal reproducer.

    python bench/differential.py --programs 5000 --seed 1 --avr-every 20 \\
        --report report.md [--jobs 2] [--shrink-seconds 60] [--reduce-seconds 120]
        [--colc CHECKOUT]

The programs, back ends and comparison are those of tests/differential (see
test_differential.py). Each worker process runs Hypothesis again and again with
seeds derived from --seed. A program whose divergence is of a class already known
(a back end that disagrees with the reference model, and how) is counted; the first
program of a new class stops the run, and Hypothesis shrinks it while only that
class counts as failing (so the shrinker does not slip to another bug); then
tests/differential/reduction.py deletes what statements it can. The next run
starts with the next seed and what is left of the budget.

Prints the figures (programs tried, divergent programs, classes, time,
programs/s); --report writes them with each class's minimal reproducer and its
diff against the reference model. The report is written as the run goes — again
after every --report-every programs a worker tries and after every new divergence,
each time whole and atomically (a temporary file renamed over it) — so a run stopped
by a time limit (SIGTERM, SIGINT) or killed leaves the report of what it had done,
marked as stopped. The exit status is 1 when anything diverged (143 when stopped by
SIGTERM, 130 by SIGINT).
--colc tests the commonlang package of another checkout (an older commit unpacked
with `git archive`, say) with this checkout's tester.

    python bench/differential.py --run reproducer.commonlang [--avr-every 0]

runs one file (its script must target (HostKind, HostBot), (PyKind, PyBot), like
the generated ones, and its setup() end with Log("end")) on every back end and
prints what each printed: the way to check a reproducer by hand, or a fix. There
is no reference model for a file.
"""

from __future__ import annotations

import argparse
import copy
import multiprocessing
import os
import queue
import signal
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from multiprocessing.managers import SyncManager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHECKOUT = os.environ.get("COLC_DIFFERENTIAL_CHECKOUT") or str(ROOT)   # set by --colc
sys.path.insert(0, str(ROOT / "tests" / "differential"))
sys.path.insert(0, CHECKOUT)

from backends import AvrSample, Backends, ColcFailed, check, fails_the_same_way
from hypothesis import HealthCheck, Phase, given, seed, settings
from programs import programs
from reduction import reduce_program


class _NewClass(Exception):
    def __init__(self, divergence):
        super().__init__(divergence.summary())
        self.divergence = divergence


@dataclass
class Findings:
    """What one worker saw."""

    tried: int = 0                      # programs generated and run
    avr: int = 0                        # of those, also run on avr-simavr
    faults: int = 0                     # of those, ending in a fault (reference model)
    shrink_runs: int = 0
    divergent: int = 0
    classes: Counter = field(default_factory=Counter)     # (back end, kind) -> programs
    examples: dict = field(default_factory=dict)          # (back end, kind) -> Divergence
    shrunk: set = field(default_factory=set)              # classes whose example is shrunk
    hypothesis_runs: int = 0
    seconds: float = 0.0
    run_seconds: float = 0.0            # spent generating and running, not shrinking

    def merge(self, other):
        self.tried += other.tried
        self.avr += other.avr
        self.faults += other.faults
        self.shrink_runs += other.shrink_runs
        self.divergent += other.divergent
        self.classes.update(other.classes)
        self.hypothesis_runs += other.hypothesis_runs
        self.run_seconds += other.run_seconds
        for key, found in other.examples.items():
            mine = self.examples.get(key)
            better = (key in other.shrunk, -len(found.source)) > \
                (key in self.shrunk, -len(mine.source)) if mine else True
            if better:
                self.examples[key] = found
        self.shrunk |= other.shrunk


def _one_hypothesis_run(backends, run_seed, budget, avr_every, known, findings,
                        shrink_seconds, progress=None):
    """Generate up to `budget` programs; returns (class, shrunk Divergence) for the
    first program that shows a class no worker has met yet, or None. `progress()`
    is called after each program tried."""
    sample = AvrSample(avr_every)
    state = {"target": None, "shrink_started": None, "best": None}

    @settings(max_examples=budget, database=None, deadline=None, print_blob=False,
              suppress_health_check=list(HealthCheck), phases=(Phase.generate, Phase.shrink),
              report_multiple_bugs=False)
    @seed(run_seed)
    @given(program=programs())
    def probe(program):
        started = time.monotonic()
        try:
            _probe(program, started)
        finally:
            if state["target"] is None or state["shrink_started"] >= started:
                findings.run_seconds += time.monotonic() - started
                if progress is not None:
                    progress()

    def _probe(program, started):
        avr = sample.next()
        shrinking = state["target"] is not None
        if shrinking:
            findings.shrink_runs += 1
            if time.monotonic() - state["shrink_started"] > shrink_seconds:
                return      # out of shrinking time: the smallest so far is the result
        else:
            findings.tried += 1
            findings.avr += avr
            findings.faults += program.outcome.fault_line is not None
        # while shrinking, only the back end of the divergence being shrunk runs
        divergence = check(backends, program, avr, state["target"][0] if shrinking else None)
        if divergence is None:
            return
        if not shrinking:
            findings.divergent += 1
            findings.classes.update(divergence.pairs)
            new = sorted(pair for pair in divergence.pairs if pair not in known)
            if not new:
                return
            state["target"], state["shrink_started"] = new[0], started
            for pair in new:
                known[pair] = True        # the other workers need not shrink it
                # the others new here keep this program, unshrunk, until they are met again
                findings.examples.setdefault(pair, divergence)
            sample.failed(divergence)
        # while shrinking, only a program that still shows the target class fails:
        # the shrinker cannot slip from one bug to another
        if state["target"] in divergence.pairs:
            # the shrinker only accepts smaller ones: the last is the smallest
            state["best"], state["program"] = divergence, program
            raise _NewClass(divergence)

    try:
        probe()
    except Exception:          # _NewClass, or Flaky when the shrinking time ran out
        if state["best"] is None:
            raise
        return state["target"], state["best"], state["program"]
    return None


class _Sender:
    """A worker's side of the report written as the run goes: a copy of its
    findings to `sink` (a queue) after every `every` programs and every new class."""

    def __init__(self, index, findings, sink, every, start):
        self.index, self.findings, self.sink, self.every = index, findings, sink, every
        self.start = start
        self.sent = (0, 0)          # (programs, classes) of the last copy sent

    def __call__(self, force=False):
        now = (self.findings.tried, len(self.findings.classes))
        if self.sink is None or now == self.sent:
            return
        if not force and now[1] == self.sent[1] and now[0] - self.sent[0] < self.every:
            return
        self.sent = now
        self.findings.seconds = time.monotonic() - self.start
        self.sink.put((self.index, copy.deepcopy(self.findings)))


def worker(arguments):
    """One process: Hypothesis runs until its share of the programs is tried."""
    (index, share, base_seed, avr_every, known, shrink_seconds, reduce_seconds, sink,
     every) = arguments
    start = time.monotonic()
    findings = Findings()
    send = _Sender(index, findings, sink, every, start)
    backends = Backends()
    try:
        run = 0
        while findings.tried < share:
            run_seed = base_seed * 100_003 + index * 1009 + run
            run += 1
            findings.hypothesis_runs += 1
            found = _one_hypothesis_run(backends, run_seed, share - findings.tried,
                                        avr_every, known, findings, shrink_seconds, send)
            if found is not None:
                pair, divergence, program = found
                reduced = reduce_program(program, fails_the_same_way(backends, pair),
                                         reduce_seconds)
                findings.examples[pair] = check(backends, reduced, avr=True) or divergence
                findings.shrunk.add(pair)
                print(f"  [worker {index}] after {findings.tried} programs, a new "
                      f"divergence: {pair[0]}: {pair[1]}", flush=True)
                send(force=True)
    finally:
        backends.close()
    findings.seconds = time.monotonic() - start
    return findings


class _Stopped(Exception):
    """SIGTERM or SIGINT: the run ends with the report of what was done."""

    def __init__(self, signum):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


class _Lost(_Stopped):
    """The connection to the workers' manager broke (it was killed)."""

    def __init__(self, exc):
        Exception.__init__(self, f"a lost connection to the workers ({type(exc).__name__})")
        self.signum = signal.SIGTERM


def _ignore_stop_signals():
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class RunReport:
    """The main process's side: the latest findings of every worker (a finished
    worker's final ones), merged and written out whole, atomically, each time."""

    def __init__(self, args, start):
        self.args, self.start = args, start
        self.latest = {}            # worker index -> Findings

    def update(self, index, findings):
        self.latest[index] = findings
        self.write()
        merged = self.merged()
        print(f"  [report] {merged.tried} of {self.args.programs} programs, "
              f"{len(merged.classes)} distinct divergences", flush=True)

    def merged(self) -> Findings:
        findings = Findings()
        for index in sorted(self.latest):
            findings.merge(self.latest[index])
        return findings

    def text(self, stopped=None) -> str:
        wall = max(time.monotonic() - self.start, 1e-9)
        findings = self.merged()
        text = report(findings, self.args, wall)
        if stopped is not None:
            text = text.replace("\n\n", f"\n\n- stopped by {stopped} after {wall:.1f} s: "
                                f"{findings.tried} of {self.args.programs} programs tried; "
                                "this is what was found until then\n", 1)
        elif len(self.latest) < len(shares(self.args)) or \
                findings.tried < self.args.programs:
            text = text.replace("\n\n", f"\n\n- still running: {findings.tried} of "
                                f"{self.args.programs} programs tried so far\n", 1)
        return text

    def write(self, stopped=None) -> str:
        text = self.text(stopped)
        path = self.args.report
        if path is not None:
            temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
            temporary.write_text(text)
            os.replace(temporary, path)
        return text


def report(findings, args, wall) -> str:
    out = ["# colc differential testing", "",
           (f"- programs tried: {findings.tried} (seed {args.seed}, {args.jobs} workers, "
            f"{findings.hypothesis_runs} Hypothesis runs)"),
           f"- also run on avr-simavr: {findings.avr} (one in {args.avr_every})"
           if args.avr_every else "- avr-simavr: not run",
           f"- ending in a division-by-zero fault (reference model): {findings.faults}",
           f"- divergent programs: {findings.divergent}",
           f"- distinct divergences: {len(findings.classes)}",
           f"- programs run while shrinking: {findings.shrink_runs}",
           (f"- wall time: {wall:.1f} s, {findings.tried / wall:.2f} programs/s with "
            f"shrinking, {findings.tried * len(shares(args)) / max(findings.run_seconds, 1e-9):.2f}"
            f" programs/s without"), ""]
    if not findings.classes:
        out.append("Every back end printed what the reference model printed.")
        return "\n".join(out) + "\n"
    out += [("Each class is one back end disagreeing with the reference model in one way; "
            "a program may show several."), "",
            "| programs | back end | how it differs from the reference model |",
            "|---:|---|---|"]
    ordered = sorted(findings.classes.items(), key=lambda item: (-item[1], item[0]))
    for (backend, kind), count in ordered:
        out.append(f"| {count} | {backend} | {kind} |")
    for n, (pair, count) in enumerate(ordered, 1):
        example = findings.examples.get(pair)
        out += ["", f"## {n}. {pair[0]}: {pair[1]}", "", f"{count} programs.", ""]
        if example is None:
            out.append("(no reproducer)")
            continue
        out += ["Minimal reproducer (shrunk by Hypothesis for this class, then reduced):"
                if pair in findings.shrunk else
                "Reproducer (not shrunk: found in a program shrunk for another class):",
                "", "```",
                example.source.rstrip(), "```", "",
                f"It shows: {example.summary()}. Agreeing: "
                + " | ".join("=".join(g) for g in example.groups) + ".", "",
                "```diff", *_diffs(example), "```"]
    return "\n".join(out) + "\n"


def _diffs(divergence):
    text = divergence.describe()
    body = text.split("\n")
    start = next((i for i, line in enumerate(body) if line.startswith("--- ")), len(body))
    return body[start:]


def run_file(path: Path, avr: bool) -> int:
    """Print each back end's console for one .commonlang file; 1 if they differ."""
    from divergence import compare

    backends = Backends()
    try:
        runs = backends.run(path.read_text(), avr=avr, expected_bytes=20000)
    except ColcFailed as exc:
        print(exc)
        return 1
    finally:
        backends.close()
    for name, run in runs.items():
        print(f"--- {name} ({run.seconds:.2f} s)")
        print("\n".join(run.observed()))
    divergence = compare({name: run.observed() for name, run in runs.items()})
    if divergence is None:
        print("--- every back end printed the same")
        return 0
    print("--- they differ: " + " | ".join("=".join(g) for g in divergence.groups))
    return 1


def shares(args) -> list:
    """How many programs each worker tries."""
    jobs = max(1, min(args.jobs, args.programs))
    return [args.programs // jobs + (i < args.programs % jobs) for i in range(jobs)]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--programs", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--avr-every", type=int, default=20,
                        help="run one program in N on avr-gcc + simavr too (0: never)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--shrink-seconds", type=float, default=60,
                        help="stop shrinking one divergence after this long")
    parser.add_argument("--reduce-seconds", type=float, default=120,
                        help="then reduce it by deleting statements for this long")
    parser.add_argument("--report", type=Path)
    parser.add_argument("--report-every", type=int, default=20, metavar="N",
                        help="write the report again after every N programs a worker "
                             "tries (and after every new divergence)")
    parser.add_argument("--colc", type=Path, help="test the colc of this checkout")
    parser.add_argument("--run", type=Path, metavar="FILE",
                        help="run one .commonlang file on every back end and stop")
    args = parser.parse_args(argv)
    if args.colc:
        # the spawned workers read it when they import this module
        os.environ["COLC_DIFFERENTIAL_CHECKOUT"] = str(args.colc.resolve())
        sys.path.insert(0, str(args.colc.resolve()))
    if args.run:
        return run_file(args.run, avr=args.avr_every != 0)
    start = time.monotonic()
    progress = RunReport(args, start)
    context = multiprocessing.get_context("spawn")

    def stop(signum, _frame):
        raise _Stopped(signum)

    previous = {sig: signal.signal(sig, stop) for sig in (signal.SIGTERM, signal.SIGINT)}
    stopped = None
    try:
        manager = SyncManager(ctx=context)
        # the manager outlives a signal to the whole process group (a time limit's):
        # the findings the workers sent come through it
        manager.start(_ignore_stop_signals)
        with manager:
            known = manager.dict()                  # classes some worker is shrinking
            sink = manager.Queue()                  # (worker, Findings) as they go
            jobs = [(i, share, args.seed, args.avr_every, known, args.shrink_seconds,
                     args.reduce_seconds, sink, args.report_every)
                    for i, share in enumerate(shares(args)) if share]
            print(f"differential: {args.programs} programs, seed {args.seed}, {len(jobs)} "
                  f"workers, avr-simavr one in {args.avr_every or 'never'}, colc from "
                  f"{os.environ.get('COLC_DIFFERENTIAL_CHECKOUT') or ROOT}", flush=True)
            progress.write()
            try:
                _run_workers(context, jobs, sink, progress)
            except _Stopped as exc:
                stopped = exc
    except _Stopped as exc:          # while the manager shut down
        stopped = stopped or exc
    except (EOFError, ConnectionError) as exc:
        stopped = stopped or _Lost(exc)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    text = progress.write(stopped.args[0] if stopped else None)
    print(text.split("\n## ")[0])
    if args.report:
        print(f"report written to {args.report}")
    if stopped is not None:
        return 128 + stopped.signum
    return 1 if progress.merged().classes else 0


def _run_workers(context, jobs, sink, progress):
    """Run the jobs in worker processes, writing the report whenever one of them
    sends its findings, until all have finished."""
    with context.Pool(len(jobs)) as pool:
        pending = {job[0]: pool.apply_async(worker, (job,)) for job in jobs}
        while pending:
            try:
                index, findings = sink.get(timeout=0.2)
                if index in pending:
                    progress.update(index, findings)
                continue
            except queue.Empty:
                pass
            for index, result in list(pending.items()):
                if result.ready():
                    progress.update(index, result.get())
                    del pending[index]


if __name__ == "__main__":
    sys.exit(main())
