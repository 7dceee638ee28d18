"""Compiler speed and memory, each figure beside its reference from the same run
(these machines are noisy: compare within a run, never across runs).

    python bench/bench_compiler.py [--repeat N]

- lines/s per stage and end to end (both shipped targets) on generated 1k-, 10k- and
  50k-line scripts, and t(50k)/t(10k) (linear: 5; issue 13 asks <= 5.5);
- parsing: the hand-written parser against the textX path it stands in for;
- peak memory (max RSS) of compiling the 10k- and 50k-line scripts in a fresh
  process, beside the same process that only imports colc;
- `colc build examples/MyScript.commonlang` against `python3 -c pass`, medians
  (issue 26 asks <= 6x, goal 4x), and `python -m commonlang build` with this
  checkout's code beside the same with the reference's (--reference REV, default
  main, extracted with `git archive`); as a user's second build runs: bytecode
  written (PYTHONDONTWRITEBYTECODE dropped), caches warm;
- a script holding a string literal of almost 2 MiB (the most colc reads): seconds
  and peak memory of compiling it, this checkout's code beside the reference's.
"""

from __future__ import annotations

import argparse
import os
import resource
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
from commonlang.frontend.parser import parse  # noqa: E402
from commonlang.driver import collector_paused  # noqa: E402
from commonlang.robots.files import search_path  # noqa: E402
from commonlang.robots.lookup import resolve  # noqa: E402
from commonlang import targets  # noqa: E402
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
    parser.add_argument("--reference", default="main",
                        help="git revision measured beside this checkout (start-up, literal)")
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="colc-bench-"))
    totals = {}
    print(f"{'lines':>7} {'parse l/s':>11} {'check l/s':>11} {'generate l/s':>13} "
          f"{'end-to-end l/s':>15} {'total s':>8}")
    for lines in (1000, 10000, 50000):
        text = script(lines)
        n = text.count("\n")
        path = tmp / f"Bench{lines}.commonlang"
        path.write_text(text)
        parse_s, check_s, gen_s = best_of(args.repeat, text, path)
        total = parse_s + check_s + gen_s
        totals[lines] = total
        print(f"{n:7d} {n / parse_s:11.0f} {n / check_s:11.0f} {n / gen_s:13.0f} "
              f"{n / total:15.0f} {total:8.3f}")
    print(f"time(10k) / time(1k) = {totals[10000] / totals[1000]:.2f}  (linear: 10)")
    print(f"time(50k) / time(10k) = {totals[50000] / totals[10000]:.2f}  (linear: 5, "
          f"issue 13: <= 5.5)")
    parsers(tmp, args.repeat)
    memory(tmp)
    reference = reference_tree(args.reference, tmp)
    startup(tmp, reference)
    huge_literal(tmp, reference)
    shutil.rmtree(tmp, ignore_errors=True)


def parsers(tmp, repeat):
    """The fast path against the textX path, on the same 10k-line text."""
    from commonlang.frontend import parser as parsing

    text = script(10000)
    n = text.count("\n")
    source = SourceFile(str(tmp / "Bench10000.commonlang"), text)
    timings = {}
    with collector_paused():
        for name, run in (("textX path", lambda: parsing._parse_textx(source, Reporter())),
                          ("fast path", lambda: parsing._parse_fast(source, Reporter()))):
            best = float("inf")
            for _ in range(repeat):
                t0 = time.perf_counter()
                run()
                best = min(best, time.perf_counter() - t0)
            timings[name] = best
    slow, fast = timings["textX path"], timings["fast path"]
    print(f"parse 10k lines: textX path {n / slow:.0f} l/s, fast path {n / fast:.0f} l/s "
          f"({slow / fast:.1f}x)")


# VmHWM, not ru_maxrss: Linux keeps ru_maxrss across fork and exec, so a child of this
# (big) process would report the parent's peak
_PEAK = """
import sys
sys.setrecursionlimit(20000)
from commonlang.driver import compile_file
if len(sys.argv) > 1:
    compile_file(sys.argv[1])
with open("/proc/self/status") as status:
    print(next(line.split()[1] for line in status if line.startswith("VmHWM:")))
"""


def _peak_kib(*args):
    done = subprocess.run([sys.executable, "-c", _PEAK, *map(str, args)], check=True,
                          capture_output=True, text=True, cwd=ROOT)
    return int(done.stdout.split()[-1])


def memory(tmp):
    """Max RSS of a process compiling a big script, beside one that only imports colc."""
    base = _peak_kib()
    for lines in (10000, 50000):
        path = tmp / f"Bench{lines}.commonlang"
        peak = _peak_kib(path)
        print(f"peak memory, {lines // 1000}k lines: {peak / 1024:.0f} MB (colc imported, "
              f"nothing compiled: {base / 1024:.0f} MB; issue 13: <= 60 MB at 10k)")


def _median_wall(argv, runs=9, env=None, cwd=None):
    return _medians(argv, runs, env, cwd)[0]


def _medians(argv, runs=9, env=None, cwd=None):
    """(wall, CPU) seconds of a command, medians of `runs`. The CPU time (user +
    system, of the child) is what a busy shared machine disturbs least: wall time
    there includes waiting for a core."""
    walls, cpus = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True, env=env or dict(os.environ),
                       cwd=cwd)
        walls.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return sorted(walls)[runs // 2], sorted(cpus)[runs // 2]


def reference_tree(revision, tmp):
    """(label, folder) of the code of a git revision, extracted for PYTHONPATH."""
    folder = tmp / "reference"
    folder.mkdir()
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", revision], check=True,
                             capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", revision],
                            check=True, capture_output=True, text=True).stdout.strip()
    return f"{revision} ({commit})", folder


def _as_installed(**extra):
    """The environment of a user's colc: bytecode is written (an installed package
    has it; PYTHONDONTWRITEBYTECODE, set in some shells and CI, would time
    compiling every module again instead)."""
    env = dict(os.environ, **extra)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def _with_code(folder):
    """The environment that runs `python -m commonlang` with the code in `folder`."""
    return _as_installed(PYTHONPATH=str(folder))


def startup(tmp, reference):
    exe = shutil.which("colc")
    if not exe:
        print("colc is not installed: no start-up figure (pip install .)")
        return
    # warm the caches a user's second build finds (compiled templates, the
    # entry-point scan)
    example = str(ROOT / "examples" / "MyScript.commonlang")
    subprocess.run([exe, "build", example, "-o", str(tmp / "build")], check=True,
                   capture_output=True, env=_as_installed())
    python, python_cpu = _medians([sys.executable, "-c", "pass"], env=_as_installed())
    build, build_cpu = _medians([exe, "build", example, "-o", str(tmp / "build")],
                                env=_as_installed())
    print(f"colc build examples/MyScript.commonlang: {build * 1000:.0f} ms, python3 -c pass: "
          f"{python * 1000:.0f} ms ({build / python:.1f}x; issue 26: <= 6x, goal 4x); "
          f"CPU {build_cpu * 1000:.0f} ms against {python_cpu * 1000:.0f} ms "
          f"({build_cpu / max(python_cpu, 1e-9):.1f}x)")
    label, folder = reference
    argv = [sys.executable, "-m", "commonlang", "build", example, "-o", str(tmp / "build")]
    figures = {}
    for name, code in ((f"reference {label}", folder), ("this checkout", ROOT)):
        subprocess.run(argv, check=True, capture_output=True, env=_with_code(code), cwd=tmp)
        figures[name] = _medians(argv, env=_with_code(code), cwd=tmp)
    print("python -m commonlang build examples/MyScript.commonlang: " + ", ".join(
        f"{name} {wall * 1000:.0f} ms ({wall / python:.1f}x), CPU {cpu * 1000:.0f} ms "
        f"({cpu / max(python_cpu, 1e-9):.1f}x)" for name, (wall, cpu) in figures.items()))


_LITERAL = """
import sys, time
from commonlang.driver import compile_file
started = time.perf_counter()
compile_file(sys.argv[1])
seconds = time.perf_counter() - started
with open("/proc/self/status") as status:
    peak = next(line.split()[1] for line in status if line.startswith("VmHWM:"))
print(seconds, peak)
"""


def huge_literal(tmp, reference):
    """A Log() of a string literal that brings the file to just under 2 MiB."""
    from commonlang.frontend.source import MAX_SOURCE_BYTES

    text = (ROOT / "examples" / "MyScript.commonlang").read_text()
    text = text.replace("metamethodscollection {",
                        "metamethodscollection {\n    meta void Log(string text);", 1)
    room = MAX_SOURCE_BYTES - len(text.encode()) - 64
    literal = ("robot " * (room // 6 + 1))[:room]
    text = text.replace("ReadSensors();", f'ReadSensors();\n        Log("{literal}");', 1)
    path = tmp / "Literal.commonlang"
    path.write_text(text)
    label, folder = reference
    figures = []
    for name, code in ((f"reference {label}", folder), ("this checkout", ROOT)):
        done = subprocess.run([sys.executable, "-c", _LITERAL, str(path)], check=True,
                              capture_output=True, text=True, env=_with_code(code), cwd=tmp)
        seconds, peak = done.stdout.split()[-2:]
        figures.append(f"{name} {float(seconds):.2f} s, {int(peak) / 1024:.0f} MB")
    print(f"a {len(literal) / 1024 / 1024:.2f} MiB string literal: " + "; ".join(figures)
          + f" (colc imported, nothing compiled: {_peak_kib() / 1024:.0f} MB)")


if __name__ == "__main__":
    main()
