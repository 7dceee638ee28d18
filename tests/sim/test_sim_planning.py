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
from commonlang.frontend.parser import parse
from commonlang.frontend.source import read_source
from commonlang.planning.expand import planned
from commonlang.robots.files import search_path
from commonlang.platform.trace import printed_text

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
