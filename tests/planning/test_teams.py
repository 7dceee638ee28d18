"""Teams (commonlang/planning/team.py, teamscript.py): one plan over several robots,
each robot given the steps its own actions and ways allow, the split into one
program per robot checked in every order it allows, hand-overs as messages."""

from __future__ import annotations

import dataclasses
import py_compile

from colc_testing import ROOT, run_colc

from commonlang import targets
from commonlang.diagnostics import Reporter
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile, read_source
from commonlang.planning.domain import Domain
from commonlang.planning.expand import goal_statements
from commonlang.planning.team import plan_team, validate_split
from commonlang.planning.teamscript import plan_team_script
from commonlang.robots.files import search_path
from commonlang.robots.lookup import resolve

RELAY = ROOT / "examples" / "Relay.commonlang"


def relay(text=None):
    return _team(RELAY, text)


def _team(path, text=None, board_memory=None):
    source = read_source(str(path), "CommonLang file")
    if text is not None:
        source = SourceFile(source.path, text)
    program = parse(source)
    robots = resolve(program, search_path(source.path, ()), Reporter(), targets.available())
    script = program.scripts[0]
    reporter = Reporter()
    plans = plan_team_script(program, script, goal_statements(script), robots, reporter,
                             board_memory=board_memory)
    return plans, reporter


def test_the_relay_is_one_plan_split_by_robot_with_one_hand_over():
    plans, reporter = relay()
    assert not reporter.errors
    (_, _, plan), = plans.goals
    mine = {m.robot: [plan.steps[i].action.text for i in plan.of(m.robot)]
            for m in plans.members}
    # each robot drives only its own ways: the cup changes hands in the kitchen
    assert mine["ShieldBot1"] == ["PickUp(cup, hall)", "GoTo(hall, kitchen)",
                                  "PutDown(cup, kitchen)"]
    assert mine["EV3_1"][1:] == ["PickUp(cup, kitchen)", "GoTo(kitchen, office)",
                                 "PutDown(cup, office)"]
    (handover,) = plan.handovers
    assert (handover.sender, handover.receiver) == ("ShieldBot1", "EV3_1")
    assert plan.steps[handover.after].action.text == "PutDown(cup, kitchen)"
    assert plan.steps[handover.before].action.text == "PickUp(cup, kitchen)"
    assert handover.facts == ("placed(cup, kitchen)",)
    assert ("placed", ("cup", "office")) in plan.end
    assert validate_split(plan) is None


def test_the_split_check_fails_without_the_hand_over():
    """The check can fail: without the wait, the EV3 may reach for the cup in the
    kitchen before the Shield-Bot has left it there."""
    plans, _ = relay()
    (_, _, plan), = plans.goals
    plan.handovers = []
    problem = validate_split(plan)
    assert problem and "PickUp(cup, kitchen), needs placed(cup, kitchen)" in problem


def test_the_planner_gives_each_step_to_a_robot_whose_kind_has_the_action():
    plans, _ = relay()
    shieldbot, ev3 = plans.members
    # the same world, but only the EV3 can pick things up: it must fetch the cup
    # from the hall itself, so it is given the Shield-Bot's ways too
    no_hands = dataclasses.replace(shieldbot, domain=Domain(
        shieldbot.domain.facts,
        {n: a for n, a in shieldbot.domain.actions.items() if n != "PickUp"},
        shieldbot.domain.kinds))
    (_, _, before), = plans.goals
    start = before.start | {("path", ("EV3_1", "hall", "kitchen")),
                            ("path", ("EV3_1", "kitchen", "hall"))}
    plan = plan_team([no_hands, ev3], plans.objects, start, before.goal, name="Relay")
    assert plan is not None
    assert not any(s.robot == "ShieldBot1" and s.action.metamethod == "PickUp"
                   for s in plan.steps)
    assert any(s.robot == "EV3_1" and s.action.text == "PickUp(cup, hall)"
               for s in plan.steps)
    assert validate_split(plan) is None


def test_a_goal_the_team_cannot_reach_is_a_located_error():
    text = RELAY.read_text().replace("path(EV3_1, kitchen, office);", "")
    plans, reporter = relay(text)
    assert plans is None
    (error,) = reporter.errors
    assert "this goal cannot be reached by the team" in error.message
    assert error.line == next(i for i, line in enumerate(text.splitlines(), 1)
                              if "achieve" in line and "placed" in line)


def test_a_fact_about_a_robot_must_name_it_in_a_team():
    text = RELAY.read_text().replace("at(EV3_1, office);", "at(office);")
    _, reporter = relay(text)
    (error,) = reporter.errors
    assert "fact 'at' takes 2 object(s) in a team (robot, room), not 1" in error.message


def test_colc_plan_prints_the_team_plan_and_its_hand_over(tmp_path):
    done = run_colc("plan", RELAY, "-o", tmp_path)
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "(:types robot item room - object)" in out
    assert "(:action pickup\n    :parameters (?r - robot ?item - item ?room - room)" in out
    assert "split validated" in out
    assert "(putdown shieldbot1 cup kitchen)" in out
    assert ('hand-over 1: ShieldBot1 publishes "g1handover1#N" (N: the goal\'s run) on '
            "colc/relay/ev3_1 after PutDown(cup, kitchen), again until EV3_1 acknowledges "
            "it; EV3_1 waits for it before PickUp(cup, kitchen)") in out
    assert ";; model-checked with SPIN: no deadlock, every robot done in every weakly " \
           "fair run with up to 2 messages lost and 1 failed step, the goal reached unless " \
           "a robot gave up its part (" in out
    assert (tmp_path / "Relay-domain.pddl").is_file()
    assert (tmp_path / "Relay-goal1.pddl").is_file()
    # the model SPIN checked, for anyone to check again: spin -a Relay-goal1.pml
    assert "active proctype EV3_1()" in (tmp_path / "Relay-goal1.pml").read_text()


def test_colc_build_writes_each_robot_its_part_and_the_ev3_program_compiles(tmp_path):
    done = run_colc("build", RELAY, "-o", tmp_path)
    assert done.returncode == 0, done.stderr
    ev3 = tmp_path / "LegoMindstormsEV3" / "Relay_EV3_1EV3_1.py"
    ino = tmp_path / "ArduinoShieldBot" / "Relay_ShieldBot1ShieldBot1" / \
        "Relay_ShieldBot1ShieldBot1.ino"
    py_compile.compile(str(ev3), doraise=True)
    python, sketch = ev3.read_text(), ino.read_text()
    # the EV3 serves (acknowledging every copy) until the hand-over is there, then
    # takes the cup on
    wait = python.index("while not colc_team_got_1_1 and not colc_team_failed_1:")
    assert wait < python.index("PickUp(3, 1)")
    assert ('while ReceivedMessage("g1handover1#" + str(colc_team_round_1)):\n'
            "        colc_team_got_1_1 = True\n"
            '        Publish("colc/relay/shieldbot1", "g1handover1#" + '
            'str(colc_team_round_1) + "ok")') in python
    assert "PickUp(3, 0)" not in python          # the Shield-Bot's step
    # the Shield-Bot publishes after leaving the cup and goes on; its service resends
    # until the EV3 acknowledges, and its goal ends when that has come
    put = sketch.index("PutDown(3, 1)")
    assert put < sketch.index("colc_team_sent_1_1 = 1;", put) < \
        sketch.index('"colc/relay/ev3_1"', put)
    assert "PickUp(3, 1)" not in sketch
    # a failed GoTo is a team failure: said, told the mate, and nothing after it is
    # put down or handed over (the step's name in the literal: no string parameter,
    # which would be a String on the Shield-Bot)
    assert 'if not GoTo(1, 2):\n        Log("colc team: GoTo(kitchen, office) failed; goal 1 ' \
           'given up, telling ShieldBot1")\n        colc_team_fail_1()\n        return\n' in python


def test_a_team_without_the_messaging_metamethods_is_a_located_error():
    text = RELAY.read_text().replace("    meta void Subscribe(string topic);\n", "")
    _, reporter = relay(text)
    (error,) = reporter.errors
    assert error.message == ("team script 'Relay' needs the messaging metamethods for its "
                             "hand-overs")
    assert "meta void Subscribe(string topic);" in error.notes[0]


def test_a_team_plan_is_the_same_under_any_hash_seed():
    """pyperplan interleaves two robots' independent steps differently from one
    hash seed to the next; the plan colc keeps (and the hand-overs' numbers) is one
    canonical order of them. Crossing hand-overs showed two orders before."""
    crossing = ROOT / "tests" / "sim" / "fixtures" / "Crossing.commonlang"
    outputs = set()
    for seed in ("1", "2", "3", "4"):
        done = run_colc("plan", crossing, env={"PYTHONHASHSEED": seed})
        assert done.returncode == 0, done.stderr
        outputs.add(done.stdout)
    (out,) = outputs
    assert ';; hand-over 1: EV3_1 publishes "g1handover1#N"' in out
    assert ';; hand-over 2: ShieldBot1 publishes "g1handover2#N"' in out


DETOUR = ROOT / "tests" / "sim" / "fixtures" / "Detour.commonlang"


def test_a_robot_repairs_only_its_private_steps_with_its_private_actions():
    """Detour: each robot may replan its loaded GoTo round a blocked way with its own
    GoTos; no repair action touches a fact a mate's action can touch (placed(cup, ·)
    is shared: PickUp and PutDown are never part of a repair). The Relay has no
    second way: nothing to repair, and no runtime on either robot."""
    from commonlang.planning.team import ground_team
    from commonlang.planning.teamrepair import _facts, private_facts

    plans, reporter = _team(DETOUR)
    assert not reporter.errors
    (_, _, plan), = plans.goals
    found = {robot: [(plan.steps[r.step].action.text, r.detour) for r in p.repairs]
             for robot, p in plans.repairs.items()}
    assert found == {
        "ShieldBot1": [("GoTo(hall, kitchen)", ("GoTo(hall, lobby)", "GoTo(lobby, kitchen)"))],
        "EV3_1": [("GoTo(kitchen, office)", ("GoTo(kitchen, study)", "GoTo(study, office)"))]}
    candidates = ground_team(plans.members, plans.objects)
    for robot, repairs in plans.repairs.items():
        private = private_facts(candidates, robot)
        mates = set().union(*(_facts(c.action) for c in candidates if c.robot != robot))
        assert private and not private & mates
        assert ("placed", ("cup", "kitchen")) not in private
        tables = repairs.tables
        assert {tables.metamethods[a.metamethod][0] for a in tables.actions} == {"GoTo"}
    # what the rest of the EV3's part needs after its GoTo: to be in the office with
    # the cup (the goal's placed(cup, office) is PutDown's, which is shared)
    (ev3,) = plans.repairs["EV3_1"].repairs
    assert sorted(ev3.needs) == [("at", ("EV3_1", "office")), ("carrying", ("EV3_1", "cup"))]
    relay, _ = _team(ROOT / "examples" / "Relay.commonlang")
    assert all(not p.repairs and p.tables is None for p in relay.repairs.values())


def test_colc_plan_names_the_repairs():
    done = run_colc("plan", DETOUR)
    assert done.returncode == 0, done.stderr
    assert (";; ShieldBot1 replans its own part on board if GoTo(hall, kitchen) fails (a "
            "repair from where the plan expects it: GoTo(hall, lobby), GoTo(lobby, kitchen)); "
            "its mates are told only if it gives up") in done.stdout.splitlines()
    assert (";; ShieldBot1's on-board repair: 4 private action(s), searched 4 steps deep; "
            "about 6925 bytes of flash and 257 of RAM on an AVR (an upper estimate)") \
        in done.stdout.splitlines()


def test_a_team_with_repairs_builds_the_same_bytes_under_any_hash_seed(tmp_path):
    """The repairs' private facts and actions are sets: their tables come out in
    one order whatever the hash seed."""
    outputs = set()
    for seed in ("1", "2", "3"):
        out = tmp_path / seed
        done = run_colc("build", DETOUR, "-o", out, env={"PYTHONHASHSEED": seed})
        assert done.returncode == 0, done.stderr
        files = sorted(p for p in out.rglob("*") if p.is_file())
        assert any(p.suffix == ".ino" for p in files) and any(p.suffix == ".py" for p in files)
        outputs.add(tuple((p.relative_to(out).as_posix(), p.read_bytes()) for p in files))
    (built,) = outputs
    assert any(b"colc_achieve" in text for _, text in built)


def test_a_repair_leaves_what_the_later_goals_need():
    """With a second goal that sends the Shield-Bot home, its repair of goal 1's
    GoTo must leave it able to take goal 2's way back: the regression runs through
    the later goals' parts too."""
    text = DETOUR.read_text().replace(
        "achieve placed(cup, office);",
        "achieve placed(cup, office);\n            achieve at(ShieldBot1, hall);")
    plans, reporter = _team(DETOUR, text)
    assert not reporter.errors and len(plans.goals) == 2
    (first,) = [r for r in plans.repairs["ShieldBot1"].repairs if r.goal == 1]
    # PutDown(cup, kitchen) needs the first two; goal 2's GoTo the way back
    assert sorted(first.needs) == [("at", ("ShieldBot1", "kitchen")),
                                   ("carrying", ("ShieldBot1", "cup")),
                                   ("path", ("ShieldBot1", "kitchen", "hall"))]
    (_, _, second), = plans.goals[1:]
    assert [s.text for s in second.steps] == ["ShieldBot1: GoTo(kitchen, hall)"]


def test_a_repair_too_big_for_its_board_is_left_out_with_a_warning():
    """On a board with 4,000 bytes of flash the Shield-Bot's repair tables and search
    (about 6,925 bytes) would take more than half: it is built without them (its
    failed GoTo a team failure at once); the EV3 has no board to size and keeps its."""
    boards = []

    def tiny(target, board):
        boards.append((target, board))
        return (4000, 2048)
    plans, reporter = _team(DETOUR, board_memory=tiny)
    assert not reporter.errors
    (warning,) = reporter.warnings
    assert warning.code == "W0652"
    assert warning.message == ("ShieldBot1's on-board repair would need about 6925 bytes of "
                               "flash, more than half of the 4000 bytes of board 'uno': it is "
                               "built without it")
    world = next(i for i, line in enumerate(DETOUR.read_text().splitlines(), 1)
                 if line.strip() == "world {")
    assert warning.line == world
    assert boards == [("arduino", "uno")]
    assert plans.repairs["ShieldBot1"].tables is None and not plans.repairs["ShieldBot1"].repairs
    assert plans.repairs["EV3_1"].tables is not None
    # and the real Uno has room for it
    from commonlang.planning.expand import _board_memory

    plans, reporter = _team(DETOUR, board_memory=_board_memory)
    assert not reporter.warnings and plans.repairs["ShieldBot1"].tables is not None
