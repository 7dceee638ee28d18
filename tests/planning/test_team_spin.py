"""The team split model-checked by the real SPIN (commonlang/planning/promela.py,
spin.py, teamcheck.py): the protocol the robots run has no deadlock and finishes
on the Relay and on crossing hand-overs; the protocol before issue 23 is refuted
(so the check can fail), and a refuted split is an error at its achieve with the
counterexample; without spin a team builds with one warning."""

from __future__ import annotations

import shutil

import pytest
from colc_testing import ROOT, run_colc

from commonlang import targets
from commonlang.diagnostics import Reporter
from commonlang.frontend.parser import parse
from commonlang.frontend.source import read_source
from commonlang.planning import promela, spin, teamcheck
from commonlang.planning.expand import goal_statements
from commonlang.planning.teamscript import plan_team_script
from commonlang.robots.files import search_path
from commonlang.robots.lookup import resolve

RELAY = ROOT / "examples" / "Relay.commonlang"
CROSSING = ROOT / "tests" / "sim" / "fixtures" / "Crossing.commonlang"
DETOUR = ROOT / "tests" / "sim" / "fixtures" / "Detour.commonlang"

pytestmark = pytest.mark.skipif(not spin.available(), reason="needs spin and gcc "
                                "(tests/install-toolchain.sh)")


def team(path):
    source = read_source(str(path), "CommonLang file")
    program = parse(source)
    robots = resolve(program, search_path(source.path, ()), Reporter(), targets.available())
    script = program.scripts[0]
    reporter = Reporter()
    plans = plan_team_script(program, script, goal_statements(script), robots, reporter)
    return plans, reporter


def plan_of(path):
    plans, _ = team(path)
    (_, _, plan), = plans.goals
    return plan


@pytest.mark.parametrize("path", [RELAY, CROSSING], ids=["relay", "crossing"])
def test_the_protocol_the_robots_run_cannot_deadlock_and_finishes(path):
    result = spin.check(promela.model(plan_of(path), protocol="current").text)
    assert result.holds, result.refutation
    assert result.states > 100          # a real search, not an empty model


def test_spin_finds_the_crossing_deadlock_of_the_old_protocol():
    """Before issue 23 each robot republished its hand-over until confirmed before
    it would wait for (and answer) the other's: both resend for ever."""
    result = spin.check(promela.model(plan_of(CROSSING), protocol="answer-once").text)
    refutation = result.refutation
    assert refutation is not None and "acceptance cycle" in refutation.problem
    cycle = refutation.trace[refutation.trace.index("then, over and over:") + 1:]
    # in the cycle both keep sending their hand-over, and neither takes a step
    assert any(line.startswith("ShieldBot1 -> EV3_1: g1handover") for line in cycle)
    assert any(line.startswith("EV3_1 -> ShieldBot1: g1handover") for line in cycle)
    assert not any("->" not in line for line in cycle), cycle


def test_spin_finds_the_lost_ok_of_the_old_protocol():
    """The old receiver answered once: its ok lost, the Shield-Bot resends for ever."""
    trace = spin.check(promela.model(plan_of(RELAY), protocol="answer-once").text
                       ).refutation.trace
    lost = trace.index("EV3_1 -> ShieldBot1: g1handover1ok (lost)")
    assert trace.index("EV3_1 takes g1handover1") < lost < trace.index("then, over and over:")


def test_spin_finds_a_step_that_cannot_run():
    """Without its hand-over the EV3 may reach for the cup before it is there: the
    model's precondition assertion fails."""
    plan = plan_of(RELAY)
    plan.handovers = []
    refutation = spin.check(promela.model(plan).text).refutation
    assert "assertion violated" in refutation.problem
    assert refutation.trace[-1] == "EV3_1 PickUp(cup, kitchen)"


def test_spin_finds_a_failure_the_mates_are_not_told_of(monkeypatch):
    """The model lets one step that can fail (a GoTo) fail: the robot takes no
    further step and tells its mates. Were it not to tell them, the EV3 would wait
    for the cup for good: a deadlock."""
    def silent(self, robot, stage):
        return ["    if", f"    :: failures < MAX_FAILURES -> failures++; failed = true; "
                f'failed_{robot} = true; printf("MSC: {robot} fails\\n"); goto finish',
                "    :: true -> skip", "    fi;"]
    plan = plan_of(RELAY)
    assert "ShieldBot1 GoTo(hall, kitchen) fails" in promela.model(plan).text
    monkeypatch.setattr(promela._Writer, "failure", silent)
    refutation = spin.check(promela.model(plan).text).refutation
    assert refutation.trace[-1] == spin.STOPPED
    assert teamcheck._meaning(refutation) == ("the robots can stop for good before the goal "
                                              "is reached (a deadlock)")
    assert any(line.endswith(" fails") for line in refutation.trace)


def _repairable(plans):
    return frozenset(r.step for p in plans.repairs.values() for r in p.repairs)


def test_a_team_that_repairs_its_part_still_reaches_the_goal_or_reports():
    """Detour: each robot's loaded GoTo may fail and be repaired or given up; in
    every weakly fair run every robot is done, with the goal reached unless a robot
    gave up (then its mates were told)."""
    plans, reporter = team(DETOUR)
    assert not reporter.errors
    (_, _, plan), = plans.goals
    repairable = _repairable(plans)
    assert sorted(plan.steps[i].text for i in repairable) == [
        "EV3_1: GoTo(kitchen, office)", "ShieldBot1: GoTo(hall, kitchen)"]
    text = promela.model(plan, repairable=repairable).text
    assert text.count("replans its own part") == 2
    result = spin.check(text)
    assert result.holds, result.refutation
    # the repairs are more runs to check than giving up alone
    assert result.states > spin.check(promela.model(plan).text).states


def test_spin_refutes_a_robot_that_gives_up_without_telling_its_mates():
    """The `untold` protocol: a robot that cannot repair its failed step stops
    without the failure message; its mate waits for the hand-over for good."""
    plans, _ = team(DETOUR)
    (_, _, plan), = plans.goals
    text = promela.model(plan, protocol="untold", repairable=_repairable(plans)).text
    refutation = spin.check(text).refutation
    assert refutation is not None
    assert teamcheck._meaning(refutation) == ("the robots can stop for good before the goal "
                                              "is reached (a deadlock)")
    assert refutation.trace[-1] == spin.STOPPED
    assert "ShieldBot1 GoTo(hall, kitchen) fails" in refutation.trace
    assert not any("failed" in line for line in refutation.trace)


def test_a_refuted_split_is_an_error_at_its_achieve_with_the_counterexample(monkeypatch):
    monkeypatch.setattr(teamcheck, "PROTOCOL", "answer-once")
    plans, reporter = team(CROSSING)
    assert plans is None
    (error,) = reporter.errors
    assert error.code == "E0650"
    assert error.message.startswith("SPIN refutes this goal's team split: the robots can go "
                                    "on for ever without reaching the goal (acceptance cycle")
    text = CROSSING.read_text()
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "achieve" in t and "(" in t)
    assert (error.line, error.col) == (line, text.splitlines()[line - 1].index("achieve") + 1)
    counterexample = error.notes[0].splitlines()
    assert counterexample[0] == "the counterexample, SPIN's run of the robots' programs:"
    assert " " * 16 + "ShieldBot1 PutDown(cup, kitchen)" in counterexample
    assert " " * 16 + "then, over and over:" in counterexample
    assert error.notes[1] == "see docs/language.md#teams"


def test_colc_build_without_spin_warns_once_and_builds(tmp_path):
    empty = tmp_path / "bin"
    empty.mkdir()
    done = run_colc("build", RELAY, "-o", tmp_path / "out", env={"PATH": str(empty)})
    assert done.returncode == 0, done.stderr
    (warning,) = [line for line in done.stderr.splitlines() if "warning[" in line]
    assert warning.endswith("warning[W0650]: the team's hand-overs were not model-checked: "
                            "spin (and gcc) are needed to model-check a team's hand-overs")
    assert "Traceback" not in done.stderr
    assert (tmp_path / "out" / "LegoMindstormsEV3" / "Relay_EV3_1EV3_1.py").is_file()


def test_a_checked_model_is_kept_and_not_checked_again(tmp_path, monkeypatch):
    text = promela.model(plan_of(RELAY)).text
    first = spin.check(text, tmp_path)
    monkeypatch.setattr(spin, "_verify", lambda text: pytest.fail("checked again"))
    assert spin.check(text, tmp_path) == first
    assert shutil.which("spin")


def test_a_search_cut_short_is_a_warning_not_a_proof(monkeypatch, tmp_path):
    """pan stops at its depth limit: no error found, but the split is not proven."""
    monkeypatch.setattr(spin, "DEPTH", 20)
    monkeypatch.setattr(teamcheck, "cache_root", lambda: tmp_path)
    plans, reporter = team(RELAY)
    assert plans is not None and not reporter.errors
    (warning,) = reporter.warnings
    assert warning.code == "W0651"
    assert warning.message.startswith("the team's hand-overs were model-checked only in "
                                      "part: the search reached its depth limit (20 steps)")


def _code_order(text):
    """What one goal method of a robot's CommonLang does, in order: its steps (by
    metamethod), the hand-overs it waits for and the ones it sends."""
    import re

    body = text[text.index("void colc_team_achieve_1()"):text.index("void colc_team_finish_1()")]
    # (a step its robot can repair runs as its on-board goal: colc_achieve(n))
    found = re.findall(r"while \(!colc_team_got_1_(\d+)|colc_team_sent_1_(\d+) = 1;|"
                       r"^\s+(?:if \(!)?(GoTo|PickUp|PutDown|colc_achieve)\(", body, re.M)
    return [f"wait {w}" if w else f"send {s}" if s else "GoTo" if m == "colc_achieve" else m
            for w, s, m in found]


def _model_order(text, robot):
    import re

    body = text[text.index(f"active proctype {robot}()"):]
    body = body[:body.index("finish:")]
    found = re.findall(r":: got(\d+) \|\| failed -> break|^\s+sent(\d+) = 1;|"
                       rf'printf\("MSC: {robot} (GoTo|PickUp|PutDown)\(.*\)\\n"\)', body, re.M)
    return [f"wait {w}" if w else f"send {s}" if s else m for w, s, m in found]


@pytest.mark.parametrize("path", [RELAY, CROSSING, DETOUR], ids=["relay", "crossing", "detour"])
def test_the_model_does_what_each_robots_program_does(path):
    """The model SPIN checks and the CommonLang each robot runs wait, step and send
    in the same order (both are written from handover.part)."""
    from commonlang.planning.teamprogram import robot_members

    plans, _ = team(path)
    (_, _, plan), = plans.goals
    text = promela.model(plan, repairable=_repairable(plans)).text
    for member in plans.members:
        code = _code_order(robot_members(plans, member.robot,
                                         repairs=plans.repairs[member.robot]))
        assert code == _model_order(text, member.robot), member.robot
        assert any(x.startswith("send") for x in code) or \
            any(x.startswith("wait") for x in code)


def test_a_verifier_gcc_will_not_build_is_a_warning_not_a_traceback(monkeypatch, tmp_path):
    """A gcc that fails (here one that refuses everything: spin preprocesses its
    models with gcc, so spin fails first) leaves the split unchecked, with the
    reason, as a missing spin does."""
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "gcc").write_text("#!/bin/sh\necho 'gcc: fatal error: no space left' >&2\nexit 1\n")
    (fake / "gcc").chmod(0o755)
    monkeypatch.setenv("PATH", f"{fake}:/usr/bin:/bin")
    monkeypatch.setattr(teamcheck, "cache_root", lambda: tmp_path / "cache")
    plans, reporter = team(RELAY)
    assert plans is not None and not reporter.errors
    (warning,) = reporter.warnings
    assert warning.code == "W0650"
    assert warning.message.startswith("the team's hand-overs were not model-checked: spin "
                                      "refused the model: spin: preprocessing failed")
