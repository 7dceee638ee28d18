"""Compiler speed: parse, check and generate on generated 1k- and 10k-line scripts,
and the wall time of `colc build examples/MyScript.commonlang` as a user runs it.

    python bench/bench_compiler.py [--repeat N]

Prints lines/s per stage and end to end (both shipped targets), the 10k/1k time
ratio (linear would be 10), and the example build's wall time.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from commonlang.frontend.checker import check  # noqa: E402
from commonlang.diagnostics import Reporter  # noqa: E402
from commonlang.backends.generate import generate  # noqa: E402
from commonlang.middle.lower import lower  # noqa: E402
from commonlang.frontend.parser import metamodel, parse  # noqa: E402
from commonlang.driver import collector_paused  # noqa: E402
from commonlang.robots.files import search_path  # noqa: E402
from commonlang.robots.lookup import resolve  # noqa: E402
from commonlang.backends import targets  # noqa: E402
from commonlang.frontend.source import SourceFile  # noqa: E402

METAS = """metamethodscollection {
    meta void ReadSensors();
    meta boolean Touching();
    meta boolean Seeing();
    meta void MoveForward(int time);
    meta void MoveBackward(int time);
    meta void TurnLeft(int degrees);
    meta void TurnRight(int degrees);
    meta void Log(string text);
}
"""


def method(i):
    """A 20-line user method with mixed statements and expressions."""
    return f"""    int work{i}(int a, int b) {{
        int total = a * {i % 7 + 1} + b / 3 - (a % 5);
        string label = "step " + total;
        boolean near = total > {i % 50} && !(b == 0) || a <= -{i % 9};
        for (int k = 0; k < 3; k++) {{
            total += k * 2;
        }}
        while (total > 1000) {{
            total -= 100;
        }}
        if (near !&& Touching()) {{
            MoveForward(total % 200 + 50);
        }} else if (Seeing()) {{
            TurnLeft(45);
        }} else {{
            Log(label);
        }}
        counter++;
        return total;
    }}

"""


def script(lines):
    count = max(1, (lines - 20) // 20)
    body = "".join(method(i) for i in range(count))
    calls = "\n".join(f"        counter = work{i}(counter, {i});" for i in range(min(count, 5)))
    return (f"script Bench targets (ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1) {{\n"
            f"    int counter = 0;\n{body}    void loop() {{\n        ReadSensors();\n{calls}\n"
            f"    }}\n}}\n\n{METAS}")


def measure(text, path):
    source = SourceFile(str(path), text)
    t0 = time.perf_counter()
    program = parse(source)
    t1 = time.perf_counter()
    reporter = Reporter()
    checked = check(program, reporter)
    robots = resolve(program, search_path(path), reporter, targets.available())
    t2 = time.perf_counter()
    for checked_script in checked.scripts:
        for pair in checked_script.script.targets:
            robot = robots[(pair.kind, pair.config)]
            target = targets.load(robot.kind.target)
            generate(lower(checked, checked_script, robot, target, reporter, path.name), target)
    t3 = time.perf_counter()
    assert not reporter.errors, reporter.errors[:3]
    return t1 - t0, t2 - t1, t3 - t2


def best_of(repeat, text, path):
    with collector_paused():   # as compile_file runs the stages
        runs = [measure(text, path) for _ in range(repeat)]
    return min(runs, key=sum)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    metamodel()  # built once per process, like in colc
    tmp = Path(tempfile.mkdtemp(prefix="colc-bench-"))
    totals = {}
    print(f"{'lines':>7} {'parse l/s':>11} {'check l/s':>11} {'generate l/s':>13} "
          f"{'end-to-end l/s':>15} {'total s':>8}")
    for lines in (1000, 10000):
        text = script(lines)
        n = text.count("\n")
        path = tmp / f"Bench{lines}.commonlang"
        path.write_text(text)
        parse_s, check_s, gen_s = best_of(args.repeat, text, path)
        total = parse_s + check_s + gen_s
        totals[lines] = total
        print(f"{n:7d} {n / parse_s:11.0f} {n / check_s:11.0f} {n / gen_s:13.0f} "
              f"{n / total:15.0f} {total:8.3f}")
    print(f"time(10k) / time(1k) = {totals[10000] / totals[1000]:.2f}  (linear: 10, target <= 11)")
    exe = shutil.which("colc")
    if exe:
        walls = []
        for _ in range(5):
            out = tmp / "build"
            t0 = time.perf_counter()
            subprocess.run([exe, "build", str(ROOT / "examples" / "MyScript.commonlang"),
                            "-o", str(out)], check=True, capture_output=True,
                           env=dict(os.environ))
            walls.append(time.perf_counter() - t0)
        print(f"colc build examples/MyScript.commonlang: {min(walls):.3f} s wall "
              f"(best of 5, median {sorted(walls)[2]:.3f} s; target < 0.4 s)")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
