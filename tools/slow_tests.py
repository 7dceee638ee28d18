"""Write tests/slow_tests.txt, the tests the fast lane leaves out, from measured runs.

    pytest --junitxml=run.xml                 (the whole suite, on a quiet machine)
    python tools/slow_tests.py run.xml --budget 90
    pytest tests/new_module.py --junitxml=new.xml; python tools/slow_tests.py run.xml new.xml
    pytest tests/new_module.py --junitxml=new.xml; python tools/slow_tests.py --add 2 new.xml

A test counts by its node id without parameters, its parametrisations added up (a
module's fixtures count towards the test that set them up). The slowest are listed
until the rest fits the budget in seconds; the figures are printed so that the
lane's size can be checked against the run it came from. Several runs may be given:
a later one's figure for a test replaces an earlier one's, so a run of only the
modules that are new since the whole run places them without measuring all again.
Without the whole run's file, --add SECONDS keeps the list and places the modules of
the runs given alone: a test of SECONDS or more (or in a module whose set-up takes
that long) is slow.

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


def durations(junit: Path) -> tuple[dict[str, float], dict[str, float]]:
    """({node id without parameters: seconds}, {module: seconds of its set-up}): the
    parametrisations of a test added up; a module's set-up is the first `setup`
    property (tests/conftest.py) of its tests in the run, what its module fixtures
    cost, taken off that test."""
    totals: dict[str, float] = collections.defaultdict(float)
    setups: dict[str, float] = {}
    for case in ET.parse(junit).getroot().iter("testcase"):
        test = node_id(case.get("classname", ""), case.get("name", ""))
        if test is None:
            continue
        seconds = float(case.get("time", 0))
        module = module_of(test)
        setup = next((float(p.get("value", 0)) for p in case.iter("property")
                      if p.get("name") == "setup"), 0.0)
        if setup and module not in setups:
            # the module's first long set-up: its module fixtures (a later one is
            # a function fixture's, the test's own)
            setups[module] = min(setup, seconds)
            seconds -= setups[module]
        totals[test] += seconds
    return dict(totals), setups


def fast_lane_seconds(times: dict[str, float], setups: dict[str, float], slow) -> float:
    """What the tests not in `slow` take, with the set-ups of the modules they are in."""
    kept = [test for test in times if test not in slow]
    return (sum(times[test] for test in kept)
            + sum(setups.get(module, 0.0) for module in {module_of(t) for t in kept}))


def choose(times: dict[str, float], budget: float, setups=None) -> list[str]:
    """The slowest tests, as few as leave the rest within `budget` seconds. A
    module's set-up is one more thing to leave out: leaving it out is leaving out
    every test of the module."""
    setups = setups or {}
    tests_of: dict[str, list[str]] = collections.defaultdict(list)
    for test in times:
        tests_of[module_of(test)].append(test)
    units = [(seconds, test, [test]) for test, seconds in times.items()]
    units += [(seconds, f"{module} (set-up)", tests_of[module])
              for module, seconds in setups.items()]
    slow: set[str] = set()
    for _, _, tests in sorted(units, key=lambda unit: (-unit[0], unit[1])):
        if fast_lane_seconds(times, setups, slow) <= budget:
            break
        slow.update(tests)
    return sorted(slow)


def module_of(test: str) -> str:
    return test.split("::")[0]


def render(slow: list[str], modules: set[str]) -> str:
    return (HEADER + "[slow]\n" + "".join(f"{name}\n" for name in slow)
            + "[measured]\n" + "".join(f"{name}\n" for name in sorted(modules)))


def read(path: Path) -> tuple[set[str], set[str]]:
    """(slow node ids, measured modules) of a list this tool wrote."""
    sections: dict[str, set[str]] = {"slow": set(), "measured": set()}
    current = sections["slow"]
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.strip()
        if line.startswith("[") and line.endswith("]"):
            current = sections.setdefault(line[1:-1], set())
        elif line and not line.startswith("#"):
            current.add(line)
    return sections["slow"], sections["measured"]


def add(junit: Path, over: float) -> str:
    """Place the modules of one run (new or changed ones) into the list as it is: a
    test of `over` seconds or more is slow, and a module whose set-up takes that
    long is slow whole; the list's other modules keep their lanes."""
    slow, measured = read(OUTPUT)
    times, setups = durations(junit)
    modules = {module_of(test) for test in times}
    slow = {test for test in slow if module_of(test) not in modules}
    slow |= {test for test, seconds in times.items()
             if seconds >= over or setups.get(module_of(test), 0.0) >= over}
    OUTPUT.write_text(render(sorted(slow), measured | modules), encoding="utf-8")
    placed = sum(module_of(test) in modules for test in slow)
    return (f"{len(times)} tests in {len(modules)} modules placed: {placed} slow; "
            f"wrote {OUTPUT}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("junit", type=Path, nargs="+",
                        help="junit files of runs, the whole suite's first")
    parser.add_argument("--budget", type=float, default=90.0,
                        help="seconds the fast lane may take in the measured run")
    parser.add_argument("--add", type=float, metavar="SECONDS",
                        help="keep the list and place only the modules of the run(s) "
                             "given: their tests of SECONDS or more are slow")
    args = parser.parse_args(argv)
    if args.add is not None:
        for junit in args.junit:
            print(add(junit, args.add))
        return 0
    times: dict[str, float] = {}
    setups: dict[str, float] = {}
    for junit in args.junit:
        run, run_setups = durations(junit)
        # a later run measures its modules anew: its figures replace theirs whole
        remeasured = {module_of(test) for test in run}
        times = {test: s for test, s in times.items() if module_of(test) not in remeasured}
        setups = {module: s for module, s in setups.items() if module not in remeasured}
        times.update(run)
        setups.update(run_setups)
    slow = choose(times, args.budget, setups)
    total = sum(times.values()) + sum(setups.values())
    fast = fast_lane_seconds(times, setups, set(slow))
    modules = {module_of(test) for test in times}
    OUTPUT.write_text(render(slow, modules), encoding="utf-8")
    print(f"{len(times)} tests in {len(modules)} modules, {total:.0f} s in all; "
          f"{len(slow)} slow ({total - fast:.0f} s), fast lane {len(times) - len(slow)} "
          f"tests in {fast:.0f} s; wrote {OUTPUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
