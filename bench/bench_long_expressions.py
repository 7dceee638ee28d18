"""Long flat expressions: check and lower time of `x = 1 + 1 + ... + 1` (n terms), beside
a reference of the same n terms as n short statements, in the same run.

    python bench/bench_long_expressions.py [--terms 1000,2000,5000] [--repeat 3]

Each row is one script compiled in memory (parse, check, lower, generate for both
shipped targets; no start-up, no files written): a flat sum of constants (folded), a
flat sum of a global (not folded: every operand is asked whether it calls or reads
a global; past 1,000 operators the checker rejects it, marked *), and the reference,
`x = x + 1;` written n times. Medians of --repeat
runs. Linear code gives t(5000)/t(1000) near 5 on each row and the flat rows stay
within a small factor of the reference; issue 13 measured 29-47 s for 5,000
constant terms before the memo in constant_eval and operand_order.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from commonlang.diagnostics import CompileError  # noqa: E402
from commonlang.driver import compile_file  # noqa: E402

HEAD = ("script Long targets (ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1) {\n"
        "    int g = 1;\n    void setup() {\n        int x = 0;\n")
TAIL = ("        Log(\"\" + x);\n    }\n    void loop() { }\n}\n"
        "metamethodscollection {\n    meta void Log(string text);\n}\n")

SHAPES = {
    "flat constant sum": lambda n: f"        x = {' + '.join(['1'] * n)};\n",
    "flat sum of a global": lambda n: f"        x = {' + '.join(['g'] * n)};\n",
    "reference: n statements": lambda n: "        x = x + 1;\n" * n,
}


def seconds(path: Path, repeat: int) -> tuple:
    """(median seconds, whether colc rejected it): past 1,000 operators an expression
    that does not fold is an error (docs/language.md, Limits), found by the checker."""
    times, rejected = [], False
    for _ in range(repeat):
        start = time.perf_counter()
        try:
            compile_file(path)
        except CompileError:
            rejected = True
        times.append(time.perf_counter() - start)
    return statistics.median(times), rejected


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--terms", default="1000,2000,5000")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    counts = [int(n) for n in args.terms.split(",")]
    print(f"{'shape':<26}" + "".join(f"{n:>9} terms" for n in counts)
          + f"   t({counts[-1]})/t({counts[0]})")
    with tempfile.TemporaryDirectory(prefix="colc-long-") as scratch:
        for name, body in SHAPES.items():
            row = []
            for n in counts:
                path = Path(scratch) / f"Long{n}.commonlang"
                path.write_text(HEAD + body(n) + TAIL)
                row.append(seconds(path, args.repeat))
            print(f"{name:<26}" + "".join(f"{t * 1000:>10.0f} ms{'*' if no else ' '}"
                                          for t, no in row)
                  + f"   {row[-1][0] / row[0][0]:>6.1f} (linear: {counts[-1] / counts[0]:g})")
    print("* rejected: more than 1,000 operators deep (the time is parse and check)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
