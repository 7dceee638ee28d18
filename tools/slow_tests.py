"""Write tests/slow_tests.txt, the tests the fast lane leaves out, from a measured run.

    pytest --junitxml=run.xml                 (the whole suite, on a quiet machine)
    python tools/slow_tests.py run.xml --budget 90

A test counts by its name without parameters, its parametrisations added up (a
module's fixtures count towards the test that set them up). The slowest are listed
until the rest of the suite fits the budget in seconds; the figures are printed so
that the lane's size can be checked against the run it came from.
"""

from __future__ import annotations

import argparse
import collections
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = ROOT / "tests" / "slow_tests.txt"
HEADER = """\
# Tests the fast lane (pytest -m "not slow") leaves out: the slowest of a measured
# run of the whole suite, by name without parameters. Written by tools/slow_tests.py
# (see its doc); tests/lanes.py reads it.
"""


def durations(junit: Path) -> dict[str, float]:
    """{'file.py::test_name' relative to tests/: seconds}, parametrisations added up."""
    totals: dict[str, float] = collections.defaultdict(float)
    for case in ET.parse(junit).getroot().iter("testcase"):
        module = case.get("classname", "").replace(".", "/")
        # classname is tests.sub.test_mod(.Class); the file is the test_ part
        parts = module.split("/")
        while parts and not parts[-1].startswith("test_"):
            parts.pop()
        if not parts:
            continue
        path = "/".join(parts[1:] if parts[0] == "tests" else parts) + ".py"
        totals[f"{path}::{case.get('name', '').split('[')[0]}"] += float(case.get("time", 0))
    return dict(totals)


def choose(times: dict[str, float], budget: float) -> list[str]:
    """The slowest tests, as few as leave the rest within `budget` seconds."""
    slow, rest = [], sum(times.values())
    for name, seconds in sorted(times.items(), key=lambda kv: (-kv[1], kv[0])):
        if rest <= budget:
            break
        slow.append(name)
        rest -= seconds
    return sorted(slow)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("junit", type=Path)
    parser.add_argument("--budget", type=float, default=90.0,
                        help="seconds the fast lane may take in the measured run")
    args = parser.parse_args(argv)
    times = durations(args.junit)
    slow = choose(times, args.budget)
    total = sum(times.values())
    fast = total - sum(times[name] for name in slow)
    OUTPUT.write_text(HEADER + "".join(f"{name}\n" for name in slow), encoding="utf-8")
    print(f"{len(times)} tests, {total:.0f} s in all; {len(slow)} slow ({total - fast:.0f} s), "
          f"fast lane {len(times) - len(slow)} tests in {fast:.0f} s; wrote {OUTPUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
