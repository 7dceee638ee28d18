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
    source = read_source(str(RELAY), "CommonLang file")
    if text is not None:
        source = SourceFile(source.path, text)
    program = parse(source)
    robots = resolve(program, search_path(source.path, ()), Reporter(), targets.available())
    script = program.scripts[0]
    reporter = Reporter()
    plans = plan_team_script(program, script, goal_statements(script), robots, reporter)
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
           "fair run with up to 2 messages lost and 1 failed step, the goal reached where " \
           "none failed (" in out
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
