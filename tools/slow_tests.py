"""Write tests/slow_tests.txt, the tests the fast lane leaves out, from measured runs.

    pytest --junitxml=run.xml                 (the whole suite, on a quiet machine)
    python tools/slow_tests.py run.xml --budget 90
    pytest tests/new_module.py --junitxml=new.xml; python tools/slow_tests.py run.xml new.xml

A test counts by its node id without parameters, its parametrisations added up (a
module's fixtures count towards the test that set them up). The slowest are listed
until the rest fits the budget in seconds; the figures are printed so that the
lane's size can be checked against the run it came from. Several runs may be given:
a later one's figure for a test replaces an earlier one's, so a run of only the
modules that are new since the whole run places them without measuring all again.

The file also lists the modules that were measured. A module missing there is new:
tests/conftest.py puts its tests in the slow lane when they need a real toolchain,
server, clock or browser (tests/lanes.py), in the fast lane otherwise, and the
session's header names the modules waiting for a measurement.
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
# run of the whole suite, by node id without parameters, under [slow]; the modules
# that run measured, under [measured]. Written by tools/slow_tests.py (see its doc);
# tests/lanes.py reads it.
"""


def node_id(classname: str, name: str) -> str | None:
    """'sub/test_mod.py::Class::test_name' (relative to tests/) of a junit testcase, or
    None for one that is not a test function (a collection error's entry)."""
    # classname is tests.sub.test_mod or tests.sub.test_mod.Class (classes after the
    # module); the module is the last test_ part
    parts = classname.split(".")
    modules = [i for i, part in enumerate(parts) if part.startswith("test_")]
    if not modules or not name:
        return None
    end = modules[0] + 1
    folders = parts[1:end] if parts[0] == "tests" else parts[:end]
    return "::".join(["/".join(folders) + ".py", *parts[end:], name.split("[")[0]])


def durations(junit: Path) -> dict[str, float]:
    """{node id without parameters: seconds}, parametrisations added up."""
    totals: dict[str, float] = collections.defaultdict(float)
    for case in ET.parse(junit).getroot().iter("testcase"):
        test = node_id(case.get("classname", ""), case.get("name", ""))
        if test is not None:
            totals[test] += float(case.get("time", 0))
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


def module_of(test: str) -> str:
    return test.split("::")[0]


def render(slow: list[str], modules: set[str]) -> str:
    return (HEADER + "[slow]\n" + "".join(f"{name}\n" for name in slow)
            + "[measured]\n" + "".join(f"{name}\n" for name in sorted(modules)))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("junit", type=Path, nargs="+",
                        help="junit files of runs, the whole suite's first")
    parser.add_argument("--budget", type=float, default=90.0,
                        help="seconds the fast lane may take in the measured run")
    args = parser.parse_args(argv)
    times: dict[str, float] = {}
    for junit in args.junit:
        run = durations(junit)
        # a later run measures its modules anew: its figures replace theirs whole
        remeasured = {module_of(test) for test in run}
        times = {test: s for test, s in times.items() if module_of(test) not in remeasured}
        times.update(run)
    slow = choose(times, args.budget)
    total = sum(times.values())
    fast = total - sum(times[name] for name in slow)
    modules = {module_of(test) for test in times}
    OUTPUT.write_text(render(slow, modules), encoding="utf-8")
    print(f"{len(times)} tests in {len(modules)} modules, {total:.0f} s in all; "
          f"{len(slow)} slow ({total - fast:.0f} s), fast lane {len(times) - len(slow)} "
          f"tests in {fast:.0f} s; wrote {OUTPUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
