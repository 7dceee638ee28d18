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
diff against the reference model. The exit status is 1 when anything diverged.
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
import multiprocessing
import os
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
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
                        shrink_seconds):
    """Generate up to `budget` programs; returns (class, shrunk Divergence) for the
    first program that shows a class no worker has met yet, or None."""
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


def worker(arguments):
    """One process: Hypothesis runs until its share of the programs is tried."""
    index, share, base_seed, avr_every, known, shrink_seconds, reduce_seconds = arguments
    start = time.monotonic()
    findings = Findings()
    backends = Backends()
    try:
        run = 0
        while findings.tried < share:
            run_seed = base_seed * 100_003 + index * 1009 + run
            run += 1
            findings.hypothesis_runs += 1
            found = _one_hypothesis_run(backends, run_seed, share - findings.tried,
                                        avr_every, known, findings, shrink_seconds)
            if found is not None:
                pair, divergence, program = found
                reduced = reduce_program(program, fails_the_same_way(backends, pair),
                                         reduce_seconds)
                findings.examples[pair] = check(backends, reduced, avr=True) or divergence
                findings.shrunk.add(pair)
                print(f"  [worker {index}] after {findings.tried} programs, a new "
                      f"divergence: {pair[0]}: {pair[1]}", flush=True)
    finally:
        backends.close()
    findings.seconds = time.monotonic() - start
    return findings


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
    context = multiprocessing.get_context("spawn")
    findings = Findings()
    with context.Manager() as manager:
        known = manager.dict()                  # classes some worker is shrinking
        jobs = [(i, share, args.seed, args.avr_every, known, args.shrink_seconds,
                 args.reduce_seconds)
                for i, share in enumerate(shares(args)) if share]
        print(f"differential: {args.programs} programs, seed {args.seed}, {len(jobs)} "
              f"workers, avr-simavr one in {args.avr_every or 'never'}, colc from "
              f"{os.environ.get('COLC_DIFFERENTIAL_CHECKOUT') or ROOT}", flush=True)
        if len(jobs) == 1:
            findings.merge(worker(jobs[0]))
        else:
            with context.Pool(len(jobs)) as pool:
                for result in pool.imap_unordered(worker, jobs):
                    findings.merge(result)
    wall = time.monotonic() - start
    text = report(findings, args, wall)
    print(text.split("\n## ")[0])
    if args.report:
        args.report.write_text(text)
        print(f"report written to {args.report}")
    return 1 if findings.classes else 0


if __name__ == "__main__":
    sys.exit(main())
