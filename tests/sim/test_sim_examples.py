"""Every example on both targets under a scenario: the real generated programs (the
sketch as firmware in simavr, the Python program on python-ev3dev2) behave as the
script says, read from their actuator traces, and `compare` finds no difference
(except the one the messaging example has without a broker, pinned below)."""

from __future__ import annotations

import pytest
from colc_testing import EXAMPLES
from sim_testing import EXAMPLE_SCENARIOS, drive_phases

from commonlang.sim.compare import Agreement, compare_runs
from commonlang.platform.trace import printed_text

TARGETS = ("ShieldBot1", "EV3_1")


def kinds(phases):
    return [kind for _, _, kind in phases]


def duration(phase):
    return phase[1] - phase[0]


@pytest.mark.parametrize("config", TARGETS)
def test_myscript_backs_up_and_turns_left_after_a_whisker_hit(example_runs, config):
    sim_run = example_runs("MyScript")[config]
    phases = drive_phases(sim_run)
    assert kinds(phases) == ["forward", "backward", "left", "forward"], phases
    forward, backward, left, again = phases
    assert forward[0] < 10                          # drives off at once
    assert 450 <= backward[0] <= 620                # the bump at 450 ms, seen by the next loop
    assert duration(backward) == pytest.approx(500, abs=30)      # MoveBackward(500)
    assert 450 <= duration(left) <= 750             # TurnLeft(90), per the calibration
    assert again[1] >= 4990                         # and forward until the end (5 s)
    names = [c.label() for c in sim_run.calls]
    hit = names.index("MoveBackward 500")
    assert names[hit - 2:hit + 2] == ["ReadSensors", "Touching", "MoveBackward 500",
                                      "TurnLeft 90"]
    assert set(names[:hit - 2]) == {"ReadSensors", "Touching", "MoveForward 100"}


def test_myscript_shieldbot_pulses_are_the_servo_commands(example_runs):
    """1700/1300 us forward, 1300/1700 backward, 1300/1300 a left pivot, 20 ms apart
    (a few microseconds more: digitalWrite takes time, and Serial interrupts stretch
    the first pulse after a traced call)."""
    sim_run = example_runs("MyScript")["ShieldBot1"]
    left = [e for e in sim_run.events if e.source == "pin" and e.name == "D13"]
    highs = [e.t_ms for e in left if e.detail == "HIGH"]
    widths = [(low.t_ms - high.t_ms) * 1000 for high, low in
              zip([e for e in left if e.detail == "HIGH"],
                  [e for e in left if e.detail == "LOW" and e.t_ms > highs[0]])]
    steps = [b - a for a, b in zip(highs, highs[1:])]
    assert sorted(steps)[len(steps) // 2] == pytest.approx(20.0, abs=0.2)
    forward = [w for t, w in zip(highs, widths) if 100 < t < 450]
    backward = [w for t, w in zip(highs, widths) if 560 < t < 990]
    assert sorted(forward)[len(forward) // 2] == pytest.approx(1700, abs=25)
    assert sorted(backward)[len(backward) // 2] == pytest.approx(1300, abs=25)


def test_myscript_ev3_motor_writes(example_runs):
    """MoveTank at SpeedPercent(50): speed_sp 525 of max 1050, run-forever, then stop."""
    sim_run = example_runs("MyScript")["EV3_1"]
    writes = [(e.name, e.detail) for e in sim_run.events if e.source == "motor"]
    assert ("outA", "speed_sp=525") in writes and ("outB", "speed_sp=525") in writes
    assert ("outA", "speed_sp=-525") in writes                  # backing up, turning left
    assert ("outB", "command=run-forever") in writes
    assert ("outA", "command=stop") in writes


@pytest.mark.parametrize("config", TARGETS)
def test_bumpcounter_turns_left_then_right_and_logs(example_runs, config):
    sim_run = example_runs("BumpCounter")[config]
    phases = drive_phases(sim_run)
    assert kinds(phases) == ["forward", "backward", "left", "forward", "backward", "right",
                             "forward"], phases
    assert 180 <= phases[0][0] <= 230               # setup(): LightOn, Delay(200), LightOff
    assert duration(phases[1]) == pytest.approx(300, abs=30)
    assert phases[4][0] >= 3000                     # the second bump at 3 s
    assert duration(phases[4]) == pytest.approx(300, abs=30)
    out = [printed_text(e) for e in sim_run.events if e.source == "out"]
    assert out == ["ready", "bumps: 1", "bumps: 2"]


def test_bumpcounter_shieldbot_blinks_its_led(example_runs):
    sim_run = example_runs("BumpCounter")["ShieldBot1"]
    led = [(e.t_ms, e.detail) for e in sim_run.events if e.source == "pin" and e.name == "D8"]
    on = [t for t, level in led if level == "HIGH"]
    off = [t for t, level in led if level == "LOW" and on and t > on[0]]
    assert on and off and off[0] - on[0] == pytest.approx(200, abs=5)


def test_bumpcounter_ev3_leaves_out_the_light(example_runs):
    calls = {c.name for c in example_runs("BumpCounter")["EV3_1"].calls}
    assert "LightOn" not in calls and "Delay" in calls


@pytest.mark.parametrize("config", TARGETS)
def test_patrol_zigzags_and_backs_away_from_obstacles(example_runs, config):
    sim_run = example_runs("Patrol")[config]
    phases = drive_phases(sim_run)
    assert kinds(phases)[:8] == ["forward", "left", "forward", "right", "forward", "left",
                                 "backward", "left"], phases
    for phase in phases[:6]:
        limit = 280 if phase[2] == "forward" else 200      # legs of 250 ms, small turns
        assert duration(phase) < limit, phase
    backward, turn = phases[6], phases[7]
    assert 900 <= backward[0] <= 1500               # the obstacle from 0.9 s to 1.5 s
    assert duration(backward) == pytest.approx(400, abs=30)
    assert 800 <= duration(turn) <= 1100            # TurnLeft(135)
    bumped = [p for p in phases if p[2] == "backward" and p[0] >= 4000]
    assert bumped and duration(bumped[0]) == pytest.approx(400, abs=30)


def test_every_example_has_a_scenario():
    assert {path.stem for path in EXAMPLES} == set(EXAMPLE_SCENARIOS)


@pytest.mark.parametrize("name", ["BumpCounter", "MyScript", "Patrol"])
def test_every_example_agrees_across_targets(example_runs, name):
    runs = list(example_runs(name).values())
    assert len(runs) == 2
    outcomes = compare_runs(runs)
    assert all(isinstance(o, Agreement) for o in outcomes), \
        "\n".join(getattr(o, "diff", lambda: "")() for o in outcomes)
    assert outcomes[0].calls > 40


def test_messages_without_a_broker(example_runs):
    runs = example_runs("Messages")
    assert sorted(runs) == ["Coordinator/EV3_1", "Follower/EV3_1", "Follower/ShieldBot1"]
    published = [c for c in runs["Coordinator/EV3_1"].calls if c.name == "Publish"]
    assert [c.args for c in published] == [("fleet/follower", "go")]     # the one bump
    assert 500 <= published[0].t_ms <= 650
    for name in ("Follower/EV3_1", "Follower/ShieldBot1"):
        follower = runs[name]
        assert drive_phases(follower) == []                  # no message: it never drives
        received = {c.args for c in follower.calls if c.name == "ReceivedMessage"}
        assert received == {("go",), ("TurnRight",)}


def test_messages_followers_agree_with_a_bridge_that_has_no_broker(example_runs):
    """The harness answers the Shield-Bot's polls as a `colc bridge` without a broker
    would ("@mqtt down"), so its StartConnection returns at once like the EV3's, and
    the two followers make the same calls."""
    runs = example_runs("Messages")
    (outcome,) = compare_runs([runs["Follower/ShieldBot1"], runs["Follower/EV3_1"]])
    assert isinstance(outcome, Agreement), outcome.diff()
    polls = [c for c in runs["Follower/ShieldBot1"].calls if c.name == "StartConnection"]
    assert len(polls) > 40
