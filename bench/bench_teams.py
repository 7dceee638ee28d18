"""Teams: what the model check of a split costs, and the Relay at 50 % loss over
all 20 seeds (tests/sim/test_sim_teams.py runs a slice of 4), each figure beside
a reference from the same run.

    python bench/bench_teams.py [--seeds 20]

- SPIN on the Relay, on crossing hand-overs (tests/sim/fixtures/Crossing) and on
  Detour (tests/sim/fixtures/Detour, whose robots can repair a failed GoTo): the
  states the search stored and its wall time (spin -a, gcc, pan; no cache) for the
  model without failures, with one failed step, and (Detour) with its repairs,
  beside the old protocol's and the untold protocol's models of the same split,
  which SPIN refutes, and beside planning the team without the check;
- Detour's Shield-Bot program on the Uno with its on-board repair and without
  (the repairs left out, the failed GoTo a team failure at once);
- the Relay at 50 % loss on every hop, one run per seed in one process: how many
  seeds complete the hand-over, the simulated time it took (median, worst), the
  copies sent, beside the same run with no loss;
- the Shield-Bot's part of the Relay on the Uno (avr-gcc): flash and RAM beside
  the same script built by a reference commit (--reference, default the commit
  before the protocol, whose sender waited for one ok), from `git archive`.

    python bench/bench_teams.py [--seeds 20] [--reference REV] [--no-firmware]
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "sim"))

from team_testing import CROSSING, DETOUR, RELAY, relay_completed, run_team, scenario  # noqa: E402

from commonlang import targets  # noqa: E402
from commonlang.diagnostics import Reporter  # noqa: E402
from commonlang.frontend.parser import parse  # noqa: E402
from commonlang.frontend.source import read_source  # noqa: E402
from commonlang.planning import promela, spin  # noqa: E402
from commonlang.planning.goal_statements import goal_statements  # noqa: E402
from commonlang.planning.team import plan_team  # noqa: E402
from commonlang.planning.teamscript import plan_team_script  # noqa: E402
from commonlang.robots.files import search_path  # noqa: E402
from commonlang.robots.lookup import resolve  # noqa: E402


def team_plan(path):
    source = read_source(str(path), "CommonLang file")
    program = parse(source)
    robots = resolve(program, search_path(source.path, ()), Reporter(), targets.available())
    script = program.scripts[0]
    plans = plan_team_script(program, script, goal_statements(script), robots, Reporter())
    (_, _, plan), = plans.goals
    return plans, plan


def model_checks():
    print("SPIN, no cache (states stored; wall time of spin -a, gcc -O0, pan -a -f)")
    print(f"  {'team':10} {'model':28} {'verdict':9} {'states':>8} {'check':>7} "
          f"{'planning alone':>15}")
    for name, path in (("Relay", RELAY), ("Crossing", CROSSING), ("Detour", DETOUR)):
        plans, plan = team_plan(path)
        started = time.perf_counter()
        plan_team(plans.members, plans.objects, plan.start, plan.goal, name=name)
        planning = time.perf_counter() - started
        repairable = frozenset(r.step for p in plans.repairs.values() for r in p.repairs)
        models = [("current, no failure", "current", 0, frozenset()),
                  ("current, 1 failed step", "current", 1, frozenset())]
        if repairable:
            models.append(("current, 1 failure, repairs", "current", 1, repairable))
        models += [(protocol, protocol, 1, repairable) for protocol in promela.PROTOCOLS
                   if protocol != "current"]
        for label, protocol, failures, repairs in models:
            text = promela.model(plan, protocol=protocol, max_failures=failures,
                                 repairable=repairs).text
            started = time.perf_counter()
            result = spin.check(text)
            wall = time.perf_counter() - started
            verdict = "holds" if result.holds else "refuted"
            print(f"  {name:10} {label:28} {verdict:9} {result.states:>8} "
                  f"{wall:>6.2f}s {planning:>14.2f}s")


def relay_at_loss(seeds):
    with tempfile.TemporaryDirectory() as folder:
        print(f"\nthe Relay, 40 s simulated, one process ({len(seeds)} seeds)")
        for loss in (0.0, 0.5):
            path = scenario(Path(folder), 'description = "bench"\nduration = "40s"\n'
                                          f"[network]\nloss = {loss}\n")
            started = time.perf_counter()
            runs = run_team(RELAY, path, seeds=seeds if loss else seeds[:1])
            wall = time.perf_counter() - started
            done = [relay_completed(r) for r in runs]
            times = [t for t in done if t is not None]
            copies = [sum(1 for _, line in r.lines("ShieldBot1", "team")
                          if line.startswith("handover g1handover1#1 ")
                          and ("sent on" in line or "retransmitted" in line)) for r in runs]
            print(f"  loss {loss:.0%}: completed {len(times)}/{len(runs)}; done at "
                  f"median {statistics.median(times) / 1000:.2f}s, worst "
                  f"{max(times) / 1000:.2f}s simulated; hand-over copies median "
                  f"{statistics.median(copies)}, most {max(copies)}; {wall:.1f}s wall")


_SIZE = re.compile(r"Sketch uses (\d+) bytes.*?Global variables use (\d+) bytes", re.S)


def firmware_size(tree: Path, out: Path):
    """(flash, RAM) bytes of the Relay's Shield-Bot program built by the colc in
    `tree` (its own examples/Relay.commonlang)."""
    done = subprocess.run([sys.executable, "-m", "commonlang", "build",
                           "examples/Relay.commonlang", "-o", str(out), "--compile",
                           "--target", "ShieldBot1"], cwd=tree, capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(tree)})
    found = _SIZE.search(done.stdout + done.stderr)
    if found is None:
        raise SystemExit(f"the build in {tree} failed:\n{done.stderr}")
    return int(found[1]), int(found[2])


def firmware(reference: str):
    with tempfile.TemporaryDirectory() as folder:
        old = Path(folder, "reference")
        old.mkdir()
        archive = subprocess.run(["git", "archive", reference], cwd=ROOT, capture_output=True,
                                 check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(old)], input=archive, check=True)
        new_flash, new_ram = firmware_size(ROOT, Path(folder, "new"))
        old_flash, old_ram = firmware_size(old, Path(folder, "old"))
    print(f"\nthe Relay's Shield-Bot program on the Uno (avr-gcc), beside {reference}")
    print(f"  flash {new_flash} bytes ({old_flash} before), RAM {new_ram} bytes "
          f"({old_ram} before) of 2048")


# Detour's Shield-Bot built with the repairs left out: its program as it was
# before a team robot could repair its part
_WITHOUT_REPAIRS = (
    "import sys\n"
    "from commonlang.planning import teamrepair, teamscript\n"
    "teamscript.part_repairs = lambda plans, robot, log: teamrepair.PartRepairs(robot)\n"
    "from commonlang.cli.main import main\n"
    "sys.exit(main(sys.argv[1:]))\n")


def detour_firmware():
    sizes = []
    with tempfile.TemporaryDirectory() as folder:
        for label, command in (("with", ["-m", "commonlang"]),
                               ("without", ["-c", _WITHOUT_REPAIRS])):
            done = subprocess.run([sys.executable, *command, "build", str(DETOUR), "-o",
                                   str(Path(folder, label)), "--compile", "--target",
                                   "ShieldBot1"], cwd=ROOT, capture_output=True, text=True)
            found = _SIZE.search(done.stdout + done.stderr)
            if found is None:
                raise SystemExit(f"the Detour build {label} repairs failed:\n{done.stderr}")
            sizes.append((int(found[1]), int(found[2])))
    (flash, ram), (bare_flash, bare_ram) = sizes
    print("\nDetour's Shield-Bot program on the Uno (avr-gcc), with its on-board repair")
    print(f"  flash {flash} bytes ({bare_flash} without), RAM {ram} bytes ({bare_ram} "
          "without) of 2048")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--reference", default="fd3add7")
    parser.add_argument("--no-firmware", action="store_true")
    args = parser.parse_args()
    model_checks()
    if not args.no_firmware:
        firmware(args.reference)
        detour_firmware()
    if args.seeds:
        relay_at_loss(list(range(args.seeds)))


if __name__ == "__main__":
    main()
