"""What 32-bit wrapping costs a Python robot (docs/language.md#integers-wrap,
commonlang/middle/int_wrapping.py).

    python bench/bench_int_wrapping.py [--repeat N]

Each workload is compiled for a Python robot twice, side by side in this run: as
colc writes it (ints wrapped where they can leave 32 bits) and with wrapping
switched off (what colc wrote before; wrong on overflow, the reference for speed).
Both programs run setup() in a fresh interpreter, alternately, N times each;
the medians, their ratio and the number of wrapped sites in the program are printed. The EV3's ARM9 runs CPython 3.5 about 50x
slower than this machine, but the ratio of the two programs carries over: the
extra work is one function call per wrapped result.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from commonlang.middle import lower as lowering  # noqa: E402
from commonlang.driver import CompileOptions, compile_file  # noqa: E402

KINDS = ROOT / "tests" / "fixtures" / "semantics"
METAS = """
metamethodscollection {
    meta void Log(string text);
}
"""
WORKLOADS = {
    # arithmetic the compiler cannot bound, so every result is wrapped (the values
    # stay small, so the unwrapped program computes the same)
    "hashing": """
script Hash targets (PyKind, PyBot) {
    void setup() {
        int h = 17;
        for (int i = 0; i < 200000; i++) {
            h = (h * 31 + i) % 1000003;
            h = h - h / 7 + 3;
        }
        Log("" + h);
    }
    void loop() { }
}""",
    # bounded counters and comparisons: the loop steps need no wrapping
    "counting": """
script Count targets (PyKind, PyBot) {
    void setup() {
        int hits = 0;
        for (int i = 0; i < 300; i++) {
            for (int j = 0; j < 1000; j++) {
                if (j > i) {
                    hits++;
                }
            }
        }
        Log("" + hits);
    }
    void loop() { }
}""",
    # a robot loop: sensors, a counter, a little arithmetic on readings
    "robot loop": """
script Loop targets (PyKind, PyBot) {
    int seen = 0;
    int reading(int k) { return k % 97; }
    void setup() {
        for (int k = 0; k < 100000; k++) {
            int d = reading(k);
            if (d < 20) {
                seen += 1;
            }
        }
        Log("" + seen);
    }
    void loop() { }
}""",
}

RUNNER = """
import importlib.util, sys, time
spec = importlib.util.spec_from_file_location("program", sys.argv[1])
module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(module)
started = time.perf_counter()
module.setup()
print(time.perf_counter() - started, file=sys.stderr)
"""


def program_text(script: Path, wrapping: bool) -> str:
    """The Python program of `script`, with or without 32-bit wrapping."""
    if wrapping:
        return compile_file(script, CompileOptions(config_paths=[KINDS])).outputs[0].text
    original = lowering.Lowering._semantics

    def without_wrapping(self, function):
        self.target = dataclasses.replace(self.target, int_overflow="wraps")
        return original(self, function)

    lowering.Lowering._semantics = without_wrapping
    try:
        return compile_file(script, CompileOptions(config_paths=[KINDS])).outputs[0].text
    finally:
        lowering.Lowering._semantics = original


def time_once(program: Path) -> tuple:
    done = subprocess.run([sys.executable, "-c", RUNNER, str(program)], capture_output=True,
                          text=True, check=True)
    return float(done.stderr.strip().splitlines()[-1]), done.stdout.strip()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(f"{'workload':<12} {'wrapped s':>10} {'unwrapped s':>12} {'ratio':>7}  "
          f"sites  output (wrapped | unwrapped)")
    with tempfile.TemporaryDirectory() as folder:
        for name, body in WORKLOADS.items():
            script = Path(folder) / f"{name.replace(' ', '_')}.commonlang"
            script.write_text(body + METAS)
            programs = {}
            for wrapping in (True, False):
                text = program_text(script, wrapping)
                path = Path(folder) / f"{script.stem}_{int(wrapping)}.py"
                path.write_text(text)
                sites = text.count("_wrap(") - text.count("def _wrap(") + \
                    text.count(" > 0x7FFFFFFF:") + text.count(" < -0x80000000:")
                programs[wrapping] = (path, sites)
            times = {True: [], False: []}
            outputs = {}
            for _ in range(args.repeat):
                for wrapping in (True, False):
                    seconds, output = time_once(programs[wrapping][0])
                    times[wrapping].append(seconds)
                    outputs[wrapping] = output
            wrapped = statistics.median(times[True])
            plain = statistics.median(times[False])
            print(f"{name:<12} {wrapped:>10.4f} {plain:>12.4f} {wrapped / plain:>7.2f}  "
                  f"{programs[True][1]:>5}  {outputs[True]} | {outputs[False]}")


if __name__ == "__main__":
    main()
