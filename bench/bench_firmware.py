"""Benchmark of the firmware step: cold and warm compile times, flash and RAM sizes.

    python bench/bench_firmware.py [SKETCH_DIR ...] [--build-dir DIR] [--board uno]
                                   [--repeat 3] [--pair GENERATED HANDWRITTEN ...]

With no arguments it builds every example for ShieldBot1 into a temporary folder and
compares each with its hand-written twin (DEFAULT_PAIRS).

Each sketch folder is copied to a temporary folder (the tree stays clean) and compiled
twice over: *cold* with an empty core cache (the Arduino core and the sketch), then
*warm* with the core cached (the sketch only; the median of --repeat runs). Without
sketch arguments it takes every sketch folder (X/X.ino) below --build-dir, plus the
hand-written references in bench/handwritten/.

--pair compares a generated sketch with its hand-written reference (folders, or names
from the table) against colc's budget: generated flash and RAM <= 1.05x the
hand-written one. The exit status is 1 if a sketch fails to compile or a pair is over.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from commonlang.diagnostics import CompileError  # noqa: E402, RUF100
from commonlang.platforms.arduino import board_names, compile_sketch  # noqa: E402, RUF100

HANDWRITTEN = HERE / "handwritten"
# generated sketch -> the hand-written sketch with the same behaviour, the exact
# durations of docs/language.md#time included (tests/sim/test_handwritten_twins.py runs each pair in simavr,
# test_handwritten_twins_bridge.py the messaging ones in a simulated fleet behind the bridge);
# WhiskerAvoid, WhiskerCounter and WhiskerHelper are older references of other shapes
DEFAULT_PAIRS = [("MyScriptShieldBot1", "MyScriptByHand"),
                 ("BumpCounterShieldBot1", "BumpCounterByHand"),
                 ("PatrolShieldBot1", "PatrolByHand"),
                 ("FollowerShieldBot1", "MessagesByHand"),
                 ("Relay_ShieldBot1ShieldBot1", "RelayByHand")]


def build_examples(out: Path) -> Path:
    """Generate every example's ShieldBot1 sketch into `out` (as `colc build` does)."""
    from commonlang.driver import CompileOptions, build

    for example in sorted((HERE.parent / "examples").glob("*.commonlang")):
        try:
            build(example, out, CompileOptions(only="ShieldBot1"))
        except CompileError:
            pass  # an example without a ShieldBot1 target
    return out


FLASH_BUDGET, RAM_BUDGET = 1.05, 1.05     # issue 13: both within 1.05x


def sketch_folders(root: Path) -> list[Path]:
    """Every folder X below `root` that holds X.ino."""
    return sorted(ino.parent for ino in root.rglob("*.ino") if ino.stem == ino.parent.name)


def measure(folder: Path, board: str, repeat: int) -> dict:
    """Cold and warm compile of one sketch; sizes from the warm build."""
    with tempfile.TemporaryDirectory(prefix="colc-bench-") as scratch:
        scratch = Path(scratch)
        sketch = Path(shutil.copytree(folder, scratch / folder.name))
        cache = scratch / "cache"
        start = time.perf_counter()
        result = compile_sketch(sketch, board=board, cache_dir=cache)
        cold = time.perf_counter() - start
        warm_times = []
        for _ in range(repeat):
            start = time.perf_counter()
            result = compile_sketch(sketch, board=board, cache_dir=cache)
            warm_times.append(time.perf_counter() - start)
        assert not result.core_built, "warm build rebuilt the core"
    return {"name": folder.name, "folder": folder, "cold": cold,
            "warm": statistics.median(warm_times), "flash": result.flash_used,
            "ram": result.ram_used}


def print_table(rows, board):
    print(f"board {board}")
    print(f"{'sketch':<26} {'cold s':>7} {'warm s':>7} {'flash B':>8} {'RAM B':>6}")
    for row in rows:
        print(f"{row['name']:<26} {row['cold']:>7.2f} {row['warm']:>7.2f} "
              f"{row['flash']:>8} {row['ram']:>6}")


def find_row(rows, key: str):
    path = Path(key).resolve()
    for row in rows:
        if row["folder"].resolve() == path or row["name"] == key:
            return row
    return None


def print_ratios(rows, pairs) -> bool:
    """The generated/hand-written table; False when a pair is over budget."""
    print()
    print(f"{'generated':<26} {'hand-written':<16} {'flash x':>8} {'RAM x':>6}  "
          f"budget {FLASH_BUDGET}x / {RAM_BUDGET}x")
    ok = True
    for generated, handwritten in pairs:
        gen, hand = find_row(rows, generated), find_row(rows, handwritten)
        if gen is None or hand is None:
            print(f"{generated:<26} {handwritten:<16} (not measured)")
            ok = False
            continue
        flash = gen["flash"] / hand["flash"]
        ram = gen["ram"] / hand["ram"] if hand["ram"] else float("inf")
        verdict = "ok" if flash <= FLASH_BUDGET and ram <= RAM_BUDGET else "OVER"
        ok &= verdict == "ok"
        print(f"{gen['name']:<26} {hand['name']:<16} {flash:>8.3f} {ram:>6.3f}  {verdict}")
    return ok


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sketches", nargs="*", type=Path, help="sketch folders (X/X.ino)")
    parser.add_argument("--build-dir", type=Path, help="take every sketch folder below it")
    parser.add_argument("--board", choices=board_names(), default="uno")
    parser.add_argument("--repeat", type=int, default=3, help="warm runs per sketch")
    parser.add_argument("--pair", nargs=2, action="append", default=[],
                        metavar=("GENERATED", "HANDWRITTEN"),
                        help="compare a generated sketch with its hand-written reference")
    args = parser.parse_args(argv)

    folders = list(args.sketches)
    if not folders and not args.build_dir:
        args.build_dir = build_examples(Path(tempfile.mkdtemp(prefix="colc-bench-")))
        args.pair = args.pair or [list(p) for p in DEFAULT_PAIRS]
    if not folders:
        if args.build_dir:
            folders += sketch_folders(args.build_dir)
        folders += sketch_folders(HANDWRITTEN)
    for generated, handwritten in args.pair:
        for key in (generated, handwritten):
            if Path(key).is_dir() and Path(key).resolve() not in {f.resolve() for f in folders}:
                folders.append(Path(key))

    rows, failed = [], False
    for folder in folders:
        try:
            rows.append(measure(folder, args.board, max(1, args.repeat)))
        except CompileError as exc:
            failed = True
            first = exc.diagnostics[0] if exc.diagnostics else None
            print(f"{folder}: does not compile: "
                  f"{first.location + ': ' + first.message if first else exc}", file=sys.stderr)
    print_table(rows, args.board)
    if args.pair and not print_ratios(rows, args.pair):
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
