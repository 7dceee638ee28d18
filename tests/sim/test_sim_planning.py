"""Replanning on the robot (goals and tasks, commonlang/planning), in the real
generated programs: the Delivery example under a scenario that blocks its first
way (a bump 400 ms into GoTo(hall, kitchen)), on the Shield-Bot in simavr and on
the EV3 on python-ev3dev2. The robot reports the failure, plans again from where
it is, goes round and still reaches both goals; the trace shows the plan, the
injected bump, the failure and every replan."""

from __future__ import annotations

import pytest
from colc_testing import ROOT

from commonlang.diagnostics import Reporter
from commonlang.driver import compile_file
from commonlang.frontend.parser import parse
from commonlang.frontend.source import read_source
from commonlang.planning.expand import planned
from commonlang.platform.trace import printed_text
from commonlang.robots.files import search_path

DELIVERY = ROOT / "examples" / "Delivery.commonlang"
TARGETS = ("ShieldBot1", "EV3_1")
ACTIONS = ("GoTo", "PickUp", "PutDown")


def delivery_plans():
    source = read_source(str(DELIVERY), "CommonLang file")
    _, plans = planned(parse(source), search_path(source.path), Reporter())
    return plans["Delivery"]


@pytest.mark.parametrize("config", TARGETS)
def test_a_blocked_way_makes_the_robot_replan_and_still_reach_its_goals(example_runs, config):
    sim_run = example_runs("Delivery")[config]
    out = [printed_text(e) for e in sim_run.events if e.source == "out"]
    assert out[0] == ("colc plan 1: GoTo(hall, kitchen), PickUp(cup, kitchen), "
                      "GoTo(kitchen, office), PutDown(cup, office)")
    failed = out.index("colc failed: GoTo(hall, kitchen)")
    # round by the lab and the office: six steps where four were planned
    assert out[failed + 1] == "colc replan 1: 6 step(s), next GoTo(hall, lab)"
    assert any(e.source == "input" and e.t_ms == pytest.approx(400) for e in sim_run.events)
    assert "errand done" in out
    calls = [c for c in sim_run.calls if c.name in ACTIONS]
    assert [c.label() for c in calls[:7]] == [
        "GoTo 0 1", "GoTo 0 3", "GoTo 3 2", "GoTo 2 1", "PickUp 4 1", "GoTo 1 2",
        "PutDown 4 2"]
    # the calls the robot made, replayed over the planning domain: every step could
    # run where it ran, and at the end both goals hold
    plans = delivery_plans()
    world = plans.world
    names = list(world.objects)
    by_call = {(a.metamethod, a.numbers): a for a in plans.grounded.actions}
    state = world.initial
    for number, call in enumerate(calls):
        action = by_call[(call.name, tuple(int(x) for x in call.args))]
        assert action.pre <= state, (number, action.text)
        blocked = number == 0            # the bump: the one GoTo that failed
        state = ((state - action.fail_delete) | action.fail_add) if blocked \
            else action.apply(state)
    assert {("placed", ("cup", "office")), ("placed", ("book", "kitchen")),
            ("at", ("hall",))} <= state, sorted(state)
    assert names[:4] == ["hall", "kitchen", "office", "lab"]


def test_without_a_failure_the_robot_runs_the_compile_time_plans_alone(tmp_path):
    """No bump: the calls are exactly the two plans made at compile time, and no
    replan happens."""
    from commonlang.sim.simulator import simulate

    scenario = tmp_path / "calm.toml"
    scenario.write_text('description = "nothing in the way"\nduration = "13s"\n')
    (sim_run,) = simulate(DELIVERY, scenario, only="EV3_1")
    out = [printed_text(e) for e in sim_run.events if e.source == "out"]
    assert not any(line.startswith(("colc replan", "colc failed")) for line in out), out
    plans = delivery_plans()
    expected = [f"{s.metamethod} {' '.join(map(str, s.numbers))}"
                for goal in plans.goals for s in goal.plan.steps]
    assert [c.label() for c in sim_run.calls if c.name in ACTIONS] == expected


@pytest.mark.parametrize("config", TARGETS)
def test_a_fact_a_sensor_changes_makes_the_robot_replan(tmp_path, config):
    """tests/fixtures/goals/Sensed.commonlang: the plan made at compile time starts
    by the way from the dock to the bench; the robot sees an obstacle there, observes
    that the way is gone before it moves, and plans round by the shelf."""
    from commonlang.sim.simulator import simulate

    scenario = tmp_path / "seen.toml"
    scenario.write_text('description = "something between the dock and the bench"\n'
                        'duration = "8s"\n\n[inputs]\nobstacle = true\n')
    (sim_run,) = simulate(ROOT / "tests" / "fixtures" / "goals" / "Sensed.commonlang",
                          scenario, only=config)
    out = [printed_text(e) for e in sim_run.events if e.source == "out"]
    assert out[0].startswith("colc plan 1: GoTo(dock, bench), PickUp(box, bench)")
    assert "colc replan 1: 6 step(s), next GoTo(dock, shelf)" in out
    calls = [c.label() for c in sim_run.calls if c.name in ACTIONS]
    # dock 0, shelf 1, bench 2; the box is 3
    assert calls == ["GoTo 0 1", "GoTo 1 2", "PickUp 3 2", "GoTo 2 1", "PutDown 3 1",
                     "GoTo 1 0"]


def test_delivery_replans_its_second_goal_at_once_and_drives_four_legs(example_runs):
    """The way from the hall to the kitchen is known blocked when the second goal
    starts, and its compile-time plan takes it: the robot checks the whole plan,
    replans before it moves, and drives 4 legs (office, lab, office, kitchen, hall)
    where following the stale plan to the blocked way took 6."""
    for config in TARGETS:
        sim_run = example_runs("Delivery")[config]
        out = [printed_text(e) for e in sim_run.events if e.source == "out"]
        second = next(i for i, line in enumerate(out) if line.startswith("colc plan 2:"))
        replan = out.index("colc replan 2: 6 step(s), next GoTo(office, lab)")
        assert replan > second
        calls = [c.label() for c in sim_run.calls if c.name in ACTIONS]
        # the first goal: the failed leg, three round by the lab, and back to the office
        goal2 = calls[7:]
        assert goal2 == ["GoTo 2 3", "PickUp 5 3", "GoTo 3 2", "GoTo 2 1", "PutDown 5 1",
                         "GoTo 1 0"], (config, goal2)
        assert sum(call.startswith("GoTo") for call in goal2) == 4


GRID = ROOT / "tests" / "fixtures" / "goals" / "Grid.commonlang"


def test_a_20_object_grid_replans_after_a_failure_the_same_on_both_robots(tmp_path):
    """tests/fixtures/goals/Grid.commonlang: 16 rooms and 4 items. A bump 400 ms into
    the second leg blocks a way; each robot keeps the steps that can still run, finds
    a detour back onto its plan, and reaches both goals: the same calls in simavr
    and on python-ev3dev2, each of which could run where it ran."""
    from commonlang.sim.simulator import simulate

    scenario = tmp_path / "grid.toml"
    scenario.write_text('description = "a bump in the second leg"\nduration = "40s"\n\n'
                        '[inputs]\nbumper = [[0, false], ["1400ms", true], ["1700ms", false]]\n')
    runs = {r.label.split(" (")[0]: r for r in simulate(GRID, scenario)}
    sequences = {}
    for config in TARGETS:
        sim_run = runs[config]
        out = [printed_text(e) for e in sim_run.events if e.source == "out"]
        assert "grid done" in out, (config, out)
        failed = next(i for i, line in enumerate(out) if line.startswith("colc failed: GoTo"))
        assert out[failed + 1].startswith("colc replan 1: "), out[failed:failed + 2]
        assert not any("cannot be reached" in line or "search limit" in line for line in out)
        # the program never started again (a reset, as a recursive search's stack
        # overflow gave on the Uno, would log the first plan a second time)
        assert sum(line.startswith("colc plan 1:") for line in out) == 1, out
        sequences[config] = [c.label() for c in sim_run.calls if c.name in ACTIONS]
    assert sequences["ShieldBot1"] == sequences["EV3_1"]
    # replayed over the tables: every step could run where it ran; the one that
    # failed is the one the bump hit; at the end both goals hold
    source = read_source(str(GRID), "CommonLang file")
    _, plans = planned(parse(source), search_path(source.path), Reporter())
    tables = plans["Grid"].tables
    by_call = {(tables.metamethods[a.metamethod][0], a.args): a for a in tables.actions}
    state = set(tables.initial)
    calls = [c for c in runs["EV3_1"].calls if c.name in ACTIONS]
    for number, call in enumerate(calls):
        action = by_call[(call.name, tuple(int(x) for x in call.args))]
        assert set(action.pre) <= state, (number, action.text)
        bumped = number == 1
        state -= set(action.fail_delete if bumped else action.delete)
        state |= set(action.fail_add if bumped else action.add)
    assert {tables.facts.index("placed(cup, r33)"), tables.facts.index("placed(book, r03)"),
            tables.facts.index("at(r00)")} <= state


@pytest.mark.parametrize("config", TARGETS)
def test_a_way_blocked_once_is_tried_again_after_the_declared_time(tmp_path, config):
    """tests/fixtures/goals/Forget.commonlang: the bump teaches that the way from the
    hall to the kitchen is blocked, for the 20 s the shipped GoTo declares
    (forget-after): until then the robot goes round by the lab, after that it takes
    the way again (virtual time in the simulator)."""
    from commonlang.sim.simulator import simulate

    scenario = tmp_path / "once.toml"
    scenario.write_text('description = "one bump"\nduration = "35s"\n\n'
                        '[inputs]\nbumper = [[0, false], ["400ms", true], ["700ms", false]]\n')
    (sim_run,) = simulate(ROOT / "tests" / "fixtures" / "goals" / "Forget.commonlang",
                          scenario, only=config)
    # when the robot said it (its Log call; the serial line prints it a little later)
    logs = [(c.t_ms, c.args[0]) for c in sim_run.calls if c.name == "Log"]
    failed = next(t for t, line in logs if line == "colc failed: GoTo(hall, kitchen)")
    forgot = next(t for t, line in logs
                  if line == "colc forgets what the failure of GoTo(hall, kitchen) taught")
    assert forgot - failed >= 20000
    direct = [c.t_ms for c in sim_run.calls if c.label() == "GoTo 0 1"]
    # the failed try, none while the bump is believed, and again once it is forgotten
    assert direct[0] < failed
    assert all(t > forgot for t in direct[1:]) and len(direct) >= 2, direct
    round_by_lab = [c.t_ms for c in sim_run.calls if c.label() == "GoTo 0 2"]
    assert round_by_lab and all(failed < t < forgot for t in round_by_lab)


@pytest.mark.parametrize("config", TARGETS)
def test_a_search_that_stops_at_its_limit_says_so(tmp_path, config):
    """tests/fixtures/goals/Ring.commonlang: the way round is longer than the search
    looks, so the robot reports the limit it reached (a line of its own), not that the
    goal cannot be reached; `if (!achieve at(r1))` is then true, and the script
    says so."""
    from commonlang.sim.simulator import simulate

    scenario = tmp_path / "ring.toml"
    scenario.write_text('description = "a bump on the one leg"\nduration = "3s"\n\n'
                        '[inputs]\nbumper = [[0, false], ["400ms", true], ["700ms", false]]\n')
    (sim_run,) = simulate(ROOT / "tests" / "fixtures" / "goals" / "Ring.commonlang",
                          scenario, only=config)
    said = [c.args[0] for c in sim_run.calls if c.name == "Log"]
    assert said == ["colc plan 1: GoTo(r0, r1)", "colc failed: GoTo(r0, r1)",
                    "colc: goal 1: search limit reached (4 steps, 1000 nodes), given up",
                    "ring given up"]


def test_a_plan_line_is_logged_whole_where_the_globals_leave_little_ram(tmp_path):
    """tests/fixtures/goals/PlanLines.commonlang: goals at run time fill the Uno's
    globals (~700 B) and a start-up goal logs its ~100-character plan line, built in
    the heap. The serial ring lies in the free RAM too: both robots log the same
    lines (the ring once took all of it and the Shield-Bot logged "")."""
    from commonlang.sim.simulator import simulate

    scenario = tmp_path / "calm.toml"
    scenario.write_text('description = "nothing in the way"\nduration = "3s"\n')
    runs = {r.label.split(" (")[0]: r
            for r in simulate(ROOT / "tests" / "fixtures" / "goals" / "PlanLines.commonlang",
                              scenario)}
    said = {config: [c.args[0] for c in runs[config].calls if c.name == "Log"]
            for config in TARGETS}
    assert said["EV3_1"][:2] == ["start", "colc plan 1: GoTo(hall, kitchen), PickUp(cup, "
                                 "kitchen), GoTo(kitchen, office), PutDown(cup, office)"]
    assert said["ShieldBot1"] == said["EV3_1"]


def test_achieve_as_a_condition_is_true_when_the_goal_holds_on_both_robots(tmp_path):
    """tests/fixtures/goals/AchieveCondition.commonlang: goals in an if, in a
    declaration, in a method's return and in a while condition; nothing in the way,
    so each is true, and both robots make the same calls."""
    from commonlang.sim.simulator import simulate

    scenario = tmp_path / "calm.toml"
    scenario.write_text('description = "nothing in the way"\nduration = "7s"\n')
    runs = {r.label.split(" (")[0]: r
            for r in simulate(ROOT / "tests" / "fixtures" / "goals" /
                              "AchieveCondition.commonlang", scenario)}
    calls = {}
    for config in TARGETS:
        said = [c.args[0] for c in runs[config].calls if c.name == "Log"]
        assert "in the kitchen" in said, (config, said)
        assert not any("given up" in line or "cannot" in line for line in said)
        calls[config] = [c.label() for c in runs[config].calls if c.name in ACTIONS]
    # kitchen (goal 2), hall (3), the cup fetched and back (1), kitchen (4)
    assert calls["EV3_1"][:6] == ["GoTo 0 1", "GoTo 1 0", "PickUp 2 0", "GoTo 0 1",
                                  "PutDown 2 1", "GoTo 1 0"], calls["EV3_1"]
    assert calls["ShieldBot1"] == calls["EV3_1"]


@pytest.mark.parametrize("config", TARGETS)
def test_without_log_the_trace_still_shows_plans_failures_and_given_up_goals(tmp_path,
                                                                             config):
    """The Ring fixture without Log: the robot has no console line to say it on, but
    the build colc sim runs reports the same lines on its trace channel, as calls of
    `colc_goal` (a program built for the robot has none of it)."""
    from commonlang.sim.simulator import simulate

    text = (ROOT / "tests" / "fixtures" / "goals" / "Ring.commonlang").read_text()
    text = text.replace('                Log("ring given up");\n', "            ")
    text = text.replace("    meta void Log(string text);\n", "")
    script = tmp_path / "Ring.commonlang"
    script.write_text(text)
    scenario = tmp_path / "ring.toml"
    scenario.write_text('description = "a bump on the one leg"\nduration = "3s"\n\n'
                        '[inputs]\nbumper = [[0, false], ["400ms", true], ["700ms", false]]\n')
    (sim_run,) = simulate(script, scenario, only=config)
    assert [c.args[0] for c in sim_run.calls if c.name == "colc_goal"] == [
        "colc plan 1: GoTo(r0, r1)", "colc failed: GoTo(r0, r1)",
        "colc: goal 1: search limit reached (4 steps, 1000 nodes), given up"]
    built = compile_file(script).outputs
    assert not any("colc_goal" in o.text for o in built)
