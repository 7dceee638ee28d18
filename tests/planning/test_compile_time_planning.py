"""Compile-time planning that scales and is honest (commonlang/planning/engines.py,
reachability.py, solve.py): goals out of reach are located errors found before any
search, costs from the robot files decide the plan, a planning time limit is a
located error rather than a hang, the PDDL `colc plan -o` writes is read by both
engines' own command lines, and the same input builds byte for byte the same
under any hash seed."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from colc_testing import EXAMPLES, FIXTURES, ROOT, SHIPPED_ROBOTS, run_colc

from commonlang.diagnostics import Reporter
from commonlang.frontend.parser import parse
from commonlang.frontend.source import read_source
from commonlang.planning.engines import FastDownward, Pyperplan
from commonlang.planning.expand import planned
from commonlang.planning.solve import solve
from commonlang.robots.files import search_path

DELIVERY = ROOT / "examples" / "Delivery.commonlang"
RELAY = ROOT / "examples" / "Relay.commonlang"
METAS = """metamethodscollection {
    meta boolean GoTo(int origin, int destination);
    meta void PickUp(int item, int room);
    meta void PutDown(int item, int room);
    meta void Idle(int time);
    meta void Log(string text);
}
"""


def errand(objects, goals=None, rooms=None) -> str:
    """A script for the EV3 over `objects` world objects: rooms on a ring (three in
    five of the objects, or `rooms`) and items, each of the first three to be
    brought half way round the ring (or the `goals` given), and an attic with no way
    in."""
    rooms = rooms or max(2, objects * 3 // 5)
    room = [f"r{i}" for i in range(rooms)]
    item = [f"i{i}" for i in range(objects - rooms)]
    lines = [f"script Errand{objects} targets (LegoMindstormsEV3, EV3_1) {{",
             "    world {", f"        room {', '.join(room)}, attic;"]
    if item:
        lines.append(f"        item {', '.join(item)};")
    for i in range(rooms):
        a, b = room[i], room[(i + 1) % rooms]
        lines += [f"        path({a}, {b});", f"        path({b}, {a});"]
    lines += [f"        at({room[0]});", "        free();"]
    lines += [f"        placed({it}, {room[(k * 3) % rooms]});" for k, it in enumerate(item)]
    lines += ["    }", "    void loop() {"]
    if goals is None:
        goals = [f"placed({it}, {room[(k * 3 + rooms // 2) % rooms]})"
                 for k, it in enumerate(item[:3])]
    lines += [f"        achieve {goal};" for goal in goals]
    lines += ["        Idle(100);", "    }", "}", ""]
    return "\n".join(lines) + METAS


def line_of(text, needle) -> tuple:
    """(line, column) where `needle` starts in `text`, 1-based."""
    for number, line in enumerate(text.split("\n"), 1):
        if needle in line:
            return number, line.index(needle) + 1
    raise AssertionError(needle)


# ----- reachability before search ---------------------------------------------------

def test_an_unreachable_goal_among_20_items_is_a_located_error(tmp_path):
    """The attic has no way in: the delete relaxation proves it without searching
    the states of 20 objects (what took minutes grew with every item added)."""
    text = errand(20, goals=["placed(i0, attic) && at(r0)"])
    script = tmp_path / "Errand20.commonlang"
    script.write_text(text)
    out = tmp_path / "out"
    done = run_colc("build", script, "-o", out)
    assert done.returncode == 1, done.stderr
    line, col = line_of(text, "achieve placed(i0, attic)")
    assert f"Errand20.commonlang:{line}:{col}: error[E0602]: this goal cannot be reached: " \
           "no action can make placed(i0, attic) true\n" in done.stderr
    assert f"{line:>5} |         achieve placed(i0, attic) && at(r0);\n" \
           f"      |         ^~~~~~~" in done.stderr
    assert not out.exists()


@pytest.mark.parametrize("goal, why", [
    # `at` keeps one room true at a time
    ("at(r0) && at(r2)", "at(r0) and at(r2) can never hold together"),
    # one hand: `free()` and `carrying(*)`, one of them true at a time
    ("carrying(i0) && carrying(i1)", "carrying(i0) and carrying(i1) can never hold together"),
    # an item is in one place: `placed(i0, *)` and `carrying(i0)`
    ("placed(i0, r2) && carrying(i0)", "carrying(i0) and placed(i0, r2) can never hold "
                                        "together")])
def test_goal_facts_that_exclude_each_other_are_named(tmp_path, goal, why):
    """Each is reachable alone (a search would try every state of the world)."""
    text = errand(5, goals=[goal])
    script = tmp_path / "Two.commonlang"
    script.write_text(text)
    done = run_colc("check", script)
    assert done.returncode == 1
    line, col = line_of(text, f"achieve {goal}")
    assert f"Two.commonlang:{line}:{col}: error[E0602]: this goal cannot be reached: " \
           f"{why}\n" in done.stderr


def test_facts_that_can_hold_together_are_not_called_exclusive(tmp_path):
    """The family check can fail: two items placed, the robot somewhere else."""
    text = errand(5, goals=["placed(i0, r2) && placed(i1, r1) && at(r0)"])
    script = tmp_path / "Fine.commonlang"
    script.write_text(text)
    done = run_colc("check", script)
    assert done.returncode == 0, done.stderr


# ----- costs --------------------------------------------------------------------------

LIFT = """script Lift targets (LiftBot, LiftBot1) {
    world {
        room hall, landing, stair, attic;
        path(hall, landing);
        path(landing, stair);
        path(stair, attic);
        lift(hall, attic);
        at(hall);
        free();
    }

    void loop() {
        achieve at(attic);
        Idle(100);
    }
}

metamethodscollection {
    meta boolean GoTo(int origin, int destination);
    meta void TakeLift(int origin, int destination);
    meta void Idle(int time);
}
"""

TAKE_LIFT = """  <metamethod name="TakeLift">
    <doc>Ride the lift from room origin to room destination.</doc>
    <param name="origin" type="int" object="room"/>
    <param name="destination" type="int" object="room"/>
    <action cost="10">
      <pre>at(origin)</pre>
      <pre>lift(origin, destination)</pre>
      <add>at(destination)</add>
      <del>at(origin)</del>
    </action>
    <body><![CDATA[
      driveFor(SERVO_STOP_US, SERVO_STOP_US, 200);
    ]]></body>
  </metamethod>

"""


def lift_world(folder) -> Path:
    """A Shield-Bot kind with a lift at cost 10 beside stairs of three GoTo legs at
    cost 2 each: fewest steps takes the lift, least cost the stairs."""
    kind = (SHIPPED_ROBOTS / "ArduinoShieldBot.xml").read_text()
    kind = kind.replace('name="ArduinoShieldBot"', 'name="LiftBot"')
    kind = kind.replace("  <!-- Goals and tasks", TAKE_LIFT + "  <!-- Goals and tasks", 1)
    kind = kind.replace("  <world>\n", '  <world>\n    <fact name="lift" args="room room">'
                        "<doc>a lift runs from the first room to the second</doc></fact>\n", 1)
    (folder / "LiftBot.xml").write_text(kind)
    config = (SHIPPED_ROBOTS / "ShieldBot1.xml").read_text()
    (folder / "LiftBot1.xml").write_text(config.replace(
        'name="ShieldBot1" kind="ArduinoShieldBot"', 'name="LiftBot1" kind="LiftBot"'))
    script = folder / "Lift.commonlang"
    script.write_text(LIFT)
    return script


def test_costs_from_the_robot_file_choose_the_stairs_over_the_lift(tmp_path):
    done = run_colc("plan", lift_world(tmp_path))
    assert done.returncode == 0, done.stderr
    # (lama-first, which counts steps, takes the lift; A* finds the cheaper stairs)
    assert ";; plan (validated: 3 step(s), cost 6; search: Fast Downward A* with LM-cut: " \
           "optimal by cost)\n(goto hall landing)\n(goto landing stair)\n" \
           "(goto stair attic)\n" in done.stdout
    assert "(:action takelift" in done.stdout and "(increase (total-cost) 10)" in done.stdout


def test_pyperplan_says_it_does_not_plan_by_cost(tmp_path):
    """The fallback engine plans with unit costs: it takes the lift, and says so."""
    source = read_source(str(lift_world(tmp_path)), "CommonLang file")
    reporter = Reporter()
    _, plans = planned(parse(source), search_path(source.path), reporter)
    assert not reporter.errors, reporter.errors
    lift = plans["Lift"]
    goal = lift.goals[0]
    assert [s.text for s in goal.plan.steps] == ["GoTo(hall, landing)", "GoTo(landing, stair)",
                                                 "GoTo(stair, attic)"]
    plan = solve(lift.domain, lift.world, lift.grounded, goal.plan.start, goal.written,
                 use=Pyperplan())
    assert [s.text for s in plan.steps] == ["TakeLift(hall, attic)"]
    assert plan.cost == 10 and not plan.optimal
    assert "pyperplan reads no action costs" in plan.search


# ----- the time limit -------------------------------------------------------------------

@pytest.mark.parametrize("command", ["build", "plan", "sim"])
def test_a_goal_that_outlasts_the_plan_timeout_is_a_located_error(tmp_path, command):
    text = errand(100)
    script = tmp_path / "Errand100.commonlang"
    script.write_text(text)
    out = tmp_path / "out"
    args = ["-o", out] if command in ("build", "plan") else ["--duration", "1s"]
    done = run_colc(command, script, "--plan-timeout", "100ms", *args)
    assert done.returncode == 1, done.stderr
    line, col = line_of(text, "achieve placed(i0,")
    assert f"Errand100.commonlang:{line}:{col}: error[E0630]: planning this goal took " \
           "longer than 0.1 s, the planning time limit\n" in done.stderr
    assert "= note: give it more time with --plan-timeout (e.g. --plan-timeout 30s), or make " \
           "the problem smaller" in done.stderr
    assert "Traceback" not in done.stderr
    assert not out.exists()


def test_the_plan_timeout_takes_a_unit():
    done = run_colc("build", DELIVERY, "--plan-timeout", "10")
    assert done.returncode == 2
    assert "--plan-timeout: '10' has no unit" in done.stderr


def test_a_planner_that_fails_is_a_located_error_not_a_traceback(tmp_path, monkeypatch):
    """A Fast Downward whose search binary fails (here a stand-in that says why and
    exits with the search's critical-error status, 32)."""
    from commonlang.planning import engines

    bin_folder = tmp_path / "downward" / "builds" / "release" / "bin"
    bin_folder.mkdir(parents=True)
    (tmp_path / "downward" / "fast-downward.py").write_text("")
    fake = bin_folder / "downward"
    fake.write_text("#!/bin/sh\necho 'Illegal instruction: this build needs AVX-512'\nexit 32\n")
    fake.chmod(0o755)
    monkeypatch.setattr(engines, "_ENGINE", [engines.FastDownward(tmp_path / "downward" /
                                                                  "fast-downward.py")])
    monkeypatch.setattr(engines, "_MEMO", {})
    source = read_source(str(DELIVERY), "CommonLang file")
    reporter = Reporter()
    planned(parse(source), search_path(source.path), reporter)
    first = reporter.errors[0]
    assert (first.code, first.line, first.col) == ("E0631", 30, 9)
    assert first.message == ("the planner stopped with an error of its own while planning "
                             "this goal: Fast Downward's search stopped (32):")
    assert "Illegal instruction: this build needs AVX-512" in first.notes[0]


# ----- the PDDL, read by the engines colc names ------------------------------------------

def _fast_downward(domain, problem, folder):
    driver = FastDownward.find()
    done = subprocess.run(driver.command("--plan-file", "plan", "--alias", "seq-opt-lmcut",
                                         str(domain), str(problem)),
                          cwd=folder, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    return (folder / "plan").read_text().splitlines()


def _pyperplan(domain, problem, folder):
    done = subprocess.run([sys.executable, "-m", "pyperplan", "-s", "astar", "-H", "lmcut",
                           str(domain), str(problem)], cwd=folder, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return Path(f"{problem}.soln").read_text().splitlines()


def test_the_written_pddl_is_read_by_fast_downward_and_pyperplan(tmp_path):
    done = run_colc("plan", DELIVERY, "-o", tmp_path / "pddl")
    assert done.returncode == 0, done.stderr
    pddl = tmp_path / "pddl"
    for number in (1, 2):
        printed = done.stdout.split(f";; goal {number} ")[1].split(";; plan (")[1]
        cost = int(printed.split("cost ")[1].split(";")[0])
        steps = printed.split("\n\n")[0].splitlines()[1:]
        # with the costs, as Fast Downward reads them: its optimal plan costs the same
        fd = _fast_downward(pddl / "Delivery-domain.pddl", pddl / f"Delivery-goal{number}.pddl",
                            tmp_path)
        assert fd[-1] == f"; cost = {cost} (general cost)"
        assert len([s for s in fd if s.startswith("(")]) == len(steps)
        # without them, for pyperplan (which refuses :functions)
        pp = _pyperplan(pddl / "Delivery-unitcost-domain.pddl",
                        pddl / f"Delivery-unitcost-goal{number}.pddl", tmp_path)
        assert len([s for s in pp if s.startswith("(")]) == len(steps)
    assert "(:functions" not in (pddl / "Delivery-unitcost-domain.pddl").read_text()
    assert "(:functions (total-cost) - number)" in (pddl / "Delivery-domain.pddl").read_text()


def test_the_team_pddl_is_read_by_both_engines(tmp_path):
    done = run_colc("plan", RELAY, "-o", tmp_path / "pddl")
    assert done.returncode == 0, done.stderr
    pddl = tmp_path / "pddl"
    steps = int(done.stdout.split(";; team plan (validated: ")[1].split(" ")[0])
    for plan in (_fast_downward(pddl / "Relay-domain.pddl", pddl / "Relay-goal1.pddl", tmp_path),
                 _pyperplan(pddl / "Relay-domain.pddl", pddl / "Relay-goal1.pddl", tmp_path)):
        assert len([s for s in plan if s.startswith("(")]) == steps


# ----- the same bytes under any hash seed --------------------------------------------------

# run in a fresh interpreter per seed: every example and goal program, every target
# built, and what `colc plan -o` writes; prints {file: sha256}
_BUILD_ALL = textwrap.dedent("""
    import hashlib, json, sys
    from pathlib import Path
    from commonlang.cli.plan import script_text, team_text
    from commonlang.driver import check_source, compile_file
    from commonlang.frontend.source import read_source
    from commonlang.planning.teamscript import TeamPlans

    digests = {}
    for path in sys.argv[1:]:
        for output in compile_file(path).outputs:
            digests[f"{path}:{output.path}"] = hashlib.sha256(output.text.encode()).hexdigest()
        front = check_source(read_source(path, "CommonLang file"))
        files = {}
        for name, plans in front.plans.items():
            text = team_text if isinstance(plans, TeamPlans) else script_text
            list(text(plans, files, Path("."), name))
        for file, content in files.items():
            digests[f"{path}:{file}"] = hashlib.sha256(content.encode()).hexdigest()
    print(json.dumps(digests, sort_keys=True))
""")


def test_every_example_and_goal_program_builds_the_same_bytes_under_five_hash_seeds(tmp_path):
    errand20 = tmp_path / "Errand20.commonlang"
    errand20.write_text(errand(20))
    programs = [str(p) for p in EXAMPLES + sorted((ROOT / "examples").glob("*/*.commonlang"))
                + sorted((FIXTURES / "goals").glob("*.commonlang"))] + [str(errand20)]
    # (side by side: a machine with more cores takes the time of one)
    running = {seed: subprocess.Popen([sys.executable, "-c", _BUILD_ALL, *programs],
                                      env=dict(os.environ, PYTHONHASHSEED=str(seed)),
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True)
               for seed in range(1, 6)}
    seen = {}
    for seed, child in running.items():
        out, err = child.communicate(timeout=300)
        assert child.returncode == 0, err
        seen[seed] = json.loads(out)
    first = seen[1]
    # every target of every program, and the PDDL of those with goals
    assert any(key.endswith(".ino") for key in first) and any(key.endswith(".py")
                                                               for key in first)
    assert any("Relay" in key and key.endswith("-goal1.pddl") for key in first)
    assert any("Errand20" in key and key.endswith("-goal3.pddl") for key in first)
    for seed, digests in seen.items():
        differ = sorted(k for k in first if digests.get(k) != first[k])
        assert not differ and digests.keys() == first.keys(), f"seed {seed}: {differ}"
    assert hashlib.sha256(b"").hexdigest() not in first.values()
