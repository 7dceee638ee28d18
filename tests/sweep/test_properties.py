"""Properties decided on trace files: the line and time that decide each kind, a
robot's lines only, deadlines, and a team's hand-over acknowledged at its sender.
Then the same on a real run: the outcomes colc sweep tabulates are those of the
trace its replay command (an ordinary `colc sim --trace`) writes."""

from __future__ import annotations

import json
import shlex

import pytest
from colc_testing import run_colc
from sweep_testing import CLASSROOM, EXAMPLES, grading

from commonlang.sweep.properties import Outcome, Property, check, read_trace

FLEET = """\
# fleet: A/X, B/Y; s.toml; 5000 ms; seed 0
0.000 A/X meta StartConnection
10.000 A/X send t "m1"
20.000 B/Y receive t "m1" from A/X
25.000 B/Y send u "m1ok"
30.000 A/X receive u "m1ok" from B/Y
40.000 B/Y world contact edge north
50.000 B/Y meta PutDown 3 2
60.000 B/Y world contact obstacle 1
5000.000 A/X end time
5000.000 B/Y end time
"""
TRACE = read_trace(FLEET, {"B/Y": "KindOfY"})


def outcome(kind, what, robot=None, within=None, trace=TRACE):
    return check(Property("p", kind, what, robot, within), trace)


def test_asking_properties_pass_at_the_first_line_showing_it():
    assert outcome("called", "PutDown 3 2", "Y") == \
        Outcome(True, 50.0, 8, "50.000 B/Y meta PutDown 3 2")
    assert outcome("called", "PutDown") == outcome("called", "PutDown 3 2")
    assert outcome("received", "m1", "B/Y") == \
        Outcome(True, 20.0, 4, '20.000 B/Y receive t "m1" from A/X')
    assert outcome("sent", "m1ok", "KindOfY").line == 5     # the kind names B/Y


def test_asking_properties_fail_where_their_chance_ended():
    # other arguments: never seen, decided by the robot's last line
    assert outcome("called", "PutDown 3 1", "Y") == \
        Outcome(False, 5000.0, 11, "5000.000 B/Y end time")
    # too late: decided by the first of its lines past the deadline, at the deadline
    assert outcome("called", "PutDown 3 2", "Y", within=45.0) == \
        Outcome(False, 45.0, 8, "50.000 B/Y meta PutDown 3 2")
    # only that robot's lines count
    assert not outcome("called", "PutDown", "X").passed


def test_an_acknowledgement_counts_at_the_robot_that_sent_the_message():
    assert outcome("acknowledged", "m1") == \
        Outcome(True, 30.0, 6, '30.000 A/X receive u "m1ok" from B/Y')
    assert outcome("acknowledged", "m1", "Y") == \
        Outcome(False, 5000.0, 11, "5000.000 B/Y end time")     # Y never sent m1


def test_forbidding_properties_fail_at_the_first_line_showing_it():
    assert outcome("never_called", "StartConnection", "X") == \
        Outcome(False, 0.0, 2, "0.000 A/X meta StartConnection")
    assert outcome("no_contact", "wall", "Y") == \
        Outcome(False, 40.0, 7, "40.000 B/Y world contact edge north")
    assert outcome("no_contact", "obstacle", "Y").line == 9
    assert outcome("no_contact", "anything", "Y").line == 7
    # nothing of it: passes at the robot's last line; with a deadline, at the deadline
    assert outcome("no_contact", "robot", "Y") == \
        Outcome(True, 5000.0, 11, "5000.000 B/Y end time")
    assert outcome("no_contact", "wall", "Y", within=30.0) == \
        Outcome(True, 30.0, 7, "40.000 B/Y world contact edge north")


def test_single_runs_traces_name_their_robot_in_each_header():
    text = ("# ShieldBot1 (ArduinoShieldBot): build/x.ino, s.toml, 1000 ms\n"
            "0.000 meta Log \"ready\"\n"
            "1000.000 end time\n"
            "# EV3_1 (LegoMindstormsEV3): build/x.py, s.toml, 1000 ms\n"
            "0.000 meta Log \"go\"\n"
            "1000.000 end time\n")
    trace = read_trace(text)
    assert outcome("called", 'Log "go"', trace=trace).line == 5
    assert not outcome("called", 'Log "go"', "ArduinoShieldBot", trace=trace).passed
    assert outcome("called", 'Log "ready"', "ShieldBot1", trace=trace).line == 2


def test_no_line_of_the_robot_is_a_failure_at_no_line():
    assert outcome("never_called", "X", "Nobody") == Outcome(False, 0.0, 0, "")


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    folder = tmp_path_factory.mktemp("graded")
    sweep = grading(folder, runs=3)
    done = run_colc("sweep", CLASSROOM / "Carol.commonlang", sweep, "-o", folder / "out",
                    "--serial", timeout=300)
    assert done.returncode == 0, done.stderr
    return folder, json.loads((folder / "out" / "results.json").read_text())


def test_a_replayed_run_decides_its_properties_as_the_sweep_did(graded):
    folder, results = graded
    properties = [Property(p["name"], *_kind(p["checks"])) for p in results["properties"]]
    for row in results["runs"]:
        words = shlex.split(row["replay"])
        assert words[:2] == ["colc", "sim"]
        done = run_colc(*words[1:], "-q", cwd=folder, timeout=300)
        assert done.returncode == 0, done.stderr
        trace = read_trace((folder / f"run-{row['run']:04d}.trace").read_text())
        got = {p.name: check(p, trace) for p in properties}
        assert {name: (o.passed, o.t_ms, o.line, o.text) for name, o in got.items()} == \
            {name: (v["passed"], v["t_ms"], v["line"], v["text"])
             for name, v in row["properties"].items()}
        assert (folder / f"run-{row['run']:04d}.png").stat().st_size > 0


def _kind(checks):
    """Property fields back from the classroom sweep's `checks` texts."""
    words = checks.split(" ")
    within = None
    if "within" in words:
        within = float(words[words.index("within") + 1])
        words = words[:words.index("within")]
    return words[0], " ".join(words[1:]), None, within


def test_a_team_goal_is_reached_by_the_last_step_of_its_plan():
    from commonlang.sweep.goals import goal_calls, resolve

    calls = goal_calls(EXAMPLES / "Relay.commonlang")
    # colc plan: "EV3_1 runs: GoTo(office, kitchen), PickUp(cup, kitchen),
    # GoTo(kitchen, office), PutDown(cup, office)"; office is 2, cup 3
    assert calls == {"placed(cup,office)": ("EV3_1", "PutDown 3 2")}
    (goal,) = resolve((Property("cup", "goal", "placed(cup,  office)"),), calls)
    assert (goal.call, goal.robot) == ("PutDown 3 2", "EV3_1")
    relay = read_trace(FLEET.replace("B/Y", "Relay_EV3_1/EV3_1"))
    assert check(goal, relay).line == 8
    # a goal the script does not plan: never reached
    (other,) = resolve((Property("x", "goal", "placed(cup, hall)"),), calls)
    assert not check(other, relay).passed
    assert goal_calls(EXAMPLES / "MyScript.commonlang") == {}
