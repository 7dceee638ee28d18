"""How long the studio takes to answer an edit, beside what it is made of, medians
from the same run (these machines are noisy: compare within a run only).

    python bench/bench_studio.py [--repeat N]

Per example: `colc check`'s work (check_source) and a whole compile (compile_file,
the reference: what `colc build` does in memory), the conversion alone (text to
blocks and blocks to text), and the studio's answers to a text edit
(view_of_text: compile, check, blocks, diagnostics on blocks) and to a blocks edit
(view_of_blocks).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from commonlang.driver import check_source, compile_file  # noqa: E402
from commonlang.frontend.source import SourceFile  # noqa: E402
from commonlang.studio.analysis import view_of_blocks, view_of_text  # noqa: E402
from commonlang.studio.blocks import workspace_state  # noqa: E402
from commonlang.studio.text import program_text  # noqa: E402


def median_ms(work, repeat):
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        work()
        times.append((time.perf_counter() - started) * 1000)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args()
    print(f"{'example':<22}{'check':>9}{'compile':>10}{'convert':>10}"
          f"{'text edit':>11}{'blocks edit':>13}   (ms, median of {args.repeat})")
    for path in sorted((ROOT / "examples").glob("*.commonlang")):
        text = path.read_text(encoding="utf-8")
        front = check_source(SourceFile(str(path), text))
        blocks = workspace_state(front.program, text)
        figures = [
            median_ms(lambda: check_source(SourceFile(str(path), text)), args.repeat),
            median_ms(lambda: compile_file(path), args.repeat),
            median_ms(lambda: program_text(workspace_state(front.program, text)), args.repeat),
            median_ms(lambda: view_of_text(path, text), args.repeat),
            median_ms(lambda: view_of_blocks(path, blocks), args.repeat),
        ]
        print(f"{path.name:<22}" + "".join(f"{f:>{w}.1f}" for f, w in
                                          zip(figures, (9, 10, 10, 11, 13))))


if __name__ == "__main__":
    main()
