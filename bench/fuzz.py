"""Long fuzz runs on demand: the CI slice's mutations and oracle (tests/fuzz/) with a big
budget, printing inputs/s and the findings.

    python bench/fuzz.py [--engine atheris|seeded] [--inputs 100000] [--seconds S]
                         [--robots-every 2] [--avr-every 50] [--findings DIR]
    python bench/fuzz.py --replay N [--robots]     one seeded input, shown and judged

Engines:
- atheris (pip install 'colc[fuzz]'): libFuzzer chooses the mutations' choices,
  guided by the coverage of colc's own modules (instrumented at import);
- seeded: input N is the mutations driven by random.Random(N), N = 0, 1, 2, ...,
  so any input can be replayed by its number; no coverage guidance.

Every input is judged as in CI: a located diagnostic, or programs that compile
(Python by compile(), C++ by avr-g++ -fsyntax-only or the host g++ stand-in, one in
--avr-every through the whole avr-gcc build). A finding is grouped by its kind; the
first input of each kind is written to --findings. Every 1,000 inputs a line says how
far the run is; the last line gives the totals, the rate, and every kind found.
"""

from __future__ import annotations

import argparse
import atexit
import collections
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "fuzz"))


class Run:
    """Counts and findings of one run; prints its progress."""

    def __init__(self, oracle, findings: Path, robots_every: int):
        self.oracle = oracle
        self.findings_dir = findings
        self.robots_every = robots_every
        self.inputs = 0
        self.kinds = collections.Counter()
        self.start = time.perf_counter()

    def one(self, pick, number=None):
        from fuzz_oracle import judge_input

        robots = self.robots_every and self.inputs % self.robots_every == 1
        text, files, verdict = judge_input(pick, self.oracle, robots=bool(robots))
        self.inputs += 1
        if verdict.found:
            self.kinds[verdict.kind] += 1
            if self.kinds[verdict.kind] == 1:
                self._save(text, files, verdict, number)
        if self.inputs % 1000 == 0:
            self.progress()

    def _save(self, text, files, verdict, number):
        self.findings_dir.mkdir(parents=True, exist_ok=True)
        name = f"finding-{len(self.kinds):03d}"
        robots = "".join(f"\n--- {n}.xml\n{xml}" for n, xml in files.items())
        (self.findings_dir / f"{name}.txt").write_text(
            f"{verdict.kind}\n(input {number if number is not None else self.inputs})\n"
            f"{verdict.detail}\n--- the script\n{text}{robots}", encoding="utf-8",
            errors="surrogatepass")
        print(f"fuzz: NEW {verdict.kind} -> {self.findings_dir / name}.txt", flush=True)

    def progress(self, final=False):
        seconds = time.perf_counter() - self.start
        counts = self.oracle.counts
        print(f"fuzz: {'done ' if final else ''}{self.inputs} inputs in {seconds:.0f} s, "
              f"{self.inputs / max(seconds, 1e-9):.1f} inputs/s; {counts['rejected']} "
              f"rejected, {counts['compiled']} compiled ({counts['c++ checked']} by avr-g++, "
              f"{counts['host g++']} by host g++, {counts['avr-gcc builds']} whole avr-gcc "
              f"builds); findings: {sum(self.kinds.values())} in {len(self.kinds)} kinds",
              flush=True)
        if final:
            for kind, count in self.kinds.most_common():
                print(f"fuzz:   {count:6d}  {kind}")


def seeded(run: Run, inputs: int, seconds: float | None, first: int):
    from fuzz_mutations import Seeded

    deadline = time.perf_counter() + seconds if seconds else None
    for number in range(first, first + inputs):
        if deadline and time.perf_counter() > deadline:
            break
        run.one(Seeded(number), number)


def atheris_engine(run: Run, inputs: int, seconds: float | None):
    import atheris

    with atheris.instrument_imports(include=["commonlang"]):
        import commonlang.driver  # noqa: F401 -- instrumented for coverage guidance
        from commonlang.backends.cpp import writer  # noqa: F401
        from commonlang.backends.python import writer as _py  # noqa: F401

    class Pick:
        def __init__(self, data):
            self.fdp = atheris.FuzzedDataProvider(data)

        def below(self, n):
            return self.fdp.ConsumeIntInRange(0, n - 1) if n > 1 else 0

    deadline = time.perf_counter() + seconds if seconds else None

    def one_input(data):
        run.one(Pick(data))
        # libFuzzer leaves with exit(), past Python's atexit: the run ends itself
        if run.inputs >= inputs or (deadline and time.perf_counter() > deadline):
            run.progress(final=True)
            sys.stdout.flush()
            os._exit(1 if run.kinds else 0)

    # -len_control=0: inputs up to max_len from the start (the mutations need the bytes)
    atheris.Setup([sys.argv[0], "-max_len=512", "-len_control=0", "-timeout=60",
                   "-rss_limit_mb=4096"],
                  one_input)
    atheris.Fuzz()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--engine", choices=("atheris", "seeded"))
    parser.add_argument("--inputs", type=int, default=100_000)
    parser.add_argument("--seconds", type=float, help="stop after this long")
    parser.add_argument("--first", type=int, default=0, help="seeded: the first input number")
    parser.add_argument("--robots-every", type=int, default=2,
                        help="every Nth input mutates robot files instead of the script")
    parser.add_argument("--avr-every", type=int, default=50,
                        help="every Nth checked sketch goes through the whole avr-gcc build")
    parser.add_argument("--findings", type=Path, default=Path("fuzz-findings"))
    parser.add_argument("--replay", type=int, metavar="N", help="show and judge seeded input N")
    parser.add_argument("--robots", action="store_true", help="--replay: a robot-file input")
    args = parser.parse_args(argv)

    from fuzz_oracle import Oracle

    oracle = Oracle(avr_every=args.avr_every)
    atexit.register(oracle.close)
    if args.replay is not None:
        from fuzz_mutations import Seeded
        from fuzz_oracle import judge_input

        text, files, verdict = judge_input(Seeded(args.replay), oracle, robots=args.robots)
        print(text)
        for name, xml in files.items():
            print(f"--- {name}.xml\n{xml}")
        print(f"--- {verdict.outcome} {verdict.kind}\n{verdict.detail}")
        return 1 if verdict.found else 0
    engine = args.engine
    if engine is None:
        try:
            import atheris  # noqa: F401
            engine = "atheris"
        except ImportError:
            engine = "seeded"
    run = Run(oracle, args.findings, args.robots_every)
    atexit.register(run.progress, True)
    print(f"fuzz: engine {engine}, up to {args.inputs} inputs"
          + (f" or {args.seconds:.0f} s" if args.seconds else ""), flush=True)
    if engine == "atheris":
        atheris_engine(run, args.inputs, args.seconds)
    else:
        seeded(run, args.inputs, args.seconds, args.first)
    return 1 if run.kinds else 0


if __name__ == "__main__":
    sys.exit(main())
