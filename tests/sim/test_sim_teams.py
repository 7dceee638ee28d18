"""Teams in a simulated fleet, the real generated programs (the Shield-Bot's firmware
in simavr behind its bridge, the EV3's program on python-ev3dev2) on the virtual
broker: the Relay's hand-over, crossing hand-overs that deadlocked before issue 23,
the Relay at 50 % message loss, a failed step in a team that no robot can repair,
and failed steps the failing robot repairs on board (each back end's runtime)."""

from __future__ import annotations

import random

from colc_testing import run_colc
from team_testing import CROSSING, DETOUR, RELAY, relay_completed, run_team, scenario


def test_the_relay_hands_the_cup_on_through_the_broker(tmp_path):
    trace = tmp_path / "relay.trace"
    done = run_colc("sim", RELAY, "--fleet", "--duration", "5s", "--trace", trace,
                    timeout=300)
    assert done.returncode == 0, done.stderr
    # colc sim prints what the hand-over messages mean with the rest
    assert " Relay_EV3_1/EV3_1 team handover g1handover1#1 received from " \
        "Relay_ShieldBot1/ShieldBot1\n" in done.stdout
    events = [line.split(" ", 2) for line in trace.read_text().splitlines()
              if not line.startswith("#")]

    def first(robot, text):
        return next(float(t) for t, who, what in events
                    if who.startswith(robot) and what.startswith(text))
    put = first("Relay_ShieldBot1", "meta PutDown 3 1")
    received = first("Relay_EV3_1", 'receive colc/relay/ev3_1 "g1handover1#1" from '
                                    "Relay_ShieldBot1")
    take = first("Relay_EV3_1", "meta PickUp 3 1")
    confirmed = first("Relay_ShieldBot1", 'receive colc/relay/shieldbot1 "g1handover1#1ok"')
    assert put < received < take < confirmed
    # what the messages mean, in the trace
    assert first("Relay_ShieldBot1", "team handover g1handover1#1 sent on colc/relay/ev3_1") \
        < first("Relay_EV3_1", "team handover g1handover1#1 received from "
                               "Relay_ShieldBot1/ShieldBot1") \
        < first("Relay_ShieldBot1", "team handover g1handover1#1 acknowledged by "
                                    "Relay_EV3_1/EV3_1")
    # the EV3 drove to the kitchen meanwhile: its own ways need no hand-over
    assert first("Relay_EV3_1", "meta GoTo 2 1") < put
    # both robots did their whole part: the cup ends in the office
    assert take < first("Relay_EV3_1", "meta GoTo 1 2") < first("Relay_EV3_1",
                                                              "meta PutDown 3 2")
    assert first("Relay_ShieldBot1", "meta Idle") > confirmed


def test_crossing_hand_overs_deliver_both_items(tmp_path):
    """Each robot hands an item to the other and waits for the other's: under the
    old protocol both republished for ever; now each answers the other while it
    waits, and both items arrive, at 30 % loss too."""
    calm, lossy = (scenario(tmp_path, f'description = "crossing"\nduration = "12s"\n'
                                      f'[network]\nloss = {loss}\n') for loss in (0.0, 0.3))
    for path in (calm, lossy):
        (run,) = run_team(CROSSING, path, seeds=(1,))
        # hall 0, kitchen 1, office 2, cup 3, book 4 (the world's objects but robots)
        assert run.calls("ShieldBot1")[-1] == "PutDown 4 0", run.calls("ShieldBot1")
        assert run.calls("EV3_1")[-1] == "PutDown 3 2", run.calls("EV3_1")
        for robot, mate, take in (("ShieldBot1", "EV3_1", "PickUp 4 1"),
                                  ("EV3_1", "ShieldBot1", "PickUp 3 1")):
            team = [line for _, line in run.lines(robot, "team")]
            # one hand-over each way: sent once, received once from the mate (later
            # copies are retransmissions and duplicates), acknowledged
            assert sum(" sent on " in line for line in team) == 1, team
            received = [line for line in team if " received from " in line]
            assert received == [received[0]] and \
                received[0].endswith(f" received from Crossing_{mate}/{mate}"), team
            assert any(line.endswith(f" acknowledged by Crossing_{mate}/{mate}")
                       for line in team), team
            # and the robot took the mate's item only once it had the hand-over
            got = run.first(robot, "team", received[0])
            assert got < run.first(robot, "meta", take)


# The Relay at 50 % loss on every hop (a message gets through one time in four):
# CI runs a seeded slice of the 20 seeds; bench/bench_teams.py runs all 20.
SEEDS = sorted(random.Random(23).sample(range(20), 4))


def test_the_relay_hand_over_completes_at_half_the_messages_lost(tmp_path):
    path = scenario(tmp_path, 'description = "half lost"\nduration = "20s"\n'
                              "[network]\nloss = 0.5\n")
    runs = run_team(RELAY, path, seeds=SEEDS)
    for seed, run in zip(SEEDS, runs):
        assert relay_completed(run) is not None, (seed, run.lines("ShieldBot1", "team"))
        # the cup was taken once, after the hand-over reached the EV3
        assert run.calls("EV3_1").count("PickUp 3 1") == 1
    # the network did lose messages, hand-overs and acknowledgements among them
    lost = [line for run in runs for robot in ("ShieldBot1", "EV3_1")
            for _, line in run.lines(robot, "lost")]
    assert any('"g1handover1#1"' in line for line in lost)
    assert any('"g1handover1#1ok"' in line for line in lost)


def test_a_failed_step_in_a_team_is_reported_and_nothing_is_handed_over(tmp_path):
    """The Shield-Bot bumps on its way to the kitchen: its GoTo returns false. It
    says so, puts nothing down and hands nothing over; it tells the EV3, which stops
    before taking a cup that is not there and says why."""
    path = scenario(tmp_path, 'description = "a bump"\nduration = "6s"\n'
                              "[inputs.ShieldBot1]\n"
                              'bumper = [[0, false], ["600ms", true], ["900ms", false]]\n')
    (run,) = run_team(RELAY, path)
    assert run.calls("ShieldBot1") == ["PickUp 3 0", "GoTo 0 1"]
    assert run.first("ShieldBot1", "meta", 'Log "colc team: GoTo(hall, kitchen) failed; '
                                          'goal 1 given up, telling EV3_1"') is not None
    assert not any("handover" in line for _, line in run.lines("ShieldBot1", "team"))
    heard = run.first("EV3_1", "team", "failure g1fail:ShieldBot1:EV3_1#1 heard from "
                                       "Relay_ShieldBot1/ShieldBot1: the team stops")
    stopped = run.first("EV3_1", "meta", 'Log "colc team: ShieldBot1 failed a step; goal 1 '
                                         'stopped"')
    assert heard is not None and stopped is not None and heard <= stopped
    # the EV3 had driven to the kitchen on its own, and took nothing there
    assert run.calls("EV3_1") == ["GoTo 2 1"]
    assert run.first("ShieldBot1", "team", "failure g1fail:ShieldBot1:EV3_1#1 acknowledged by") \
        is not None


# Detour's objects but robots: hall 0, lobby 1, kitchen 2, study 3, office 4, cup 5
DETOUR_ERRAND = {"ShieldBot1": ["PickUp 5 0", "GoTo 0 2", "PutDown 5 2"],
                 "EV3_1": ["GoTo 4 2", "PickUp 5 2", "GoTo 2 4", "PutDown 5 4"]}


def _repaired(run, robot, failed, detour, first_leg):
    """The robot's GoTo `failed` bumped, it replanned round it on board (its
    runtime's log) and drove `detour`; nobody was told of a failure."""
    logs = [line for _, line in run.lines(robot, "meta") if line.startswith("Log ")]
    assert f'Log "colc failed: {failed}"' in logs, logs
    assert f'Log "colc replan 1: 2 step(s), next {first_leg}"' in logs, logs
    assert run.first(robot, "meta", 'Log "colc failed') < \
        run.first(robot, "meta", 'Log "colc replan 1')
    assert not any("colc team:" in line for line in logs), logs
    for who in ("ShieldBot1", "EV3_1"):
        assert not any("failure" in line for _, line in run.lines(who, "team")), who


def test_a_failed_step_the_shield_bot_can_repair_is_replanned_on_board(tmp_path):
    """The Shield-Bot bumps on its way to the kitchen (its GoTo returns false, in
    simavr): the C++ runtime learns the way is blocked, replans through the lobby
    and goes on; it hands the cup over as planned and the EV3 never notices."""
    path = scenario(tmp_path, 'description = "a bump"\nduration = "9s"\n'
                              "[inputs.ShieldBot1]\n"
                              'bumper = [[0, false], ["600ms", true], ["900ms", false]]\n')
    (run,) = run_team(DETOUR, path)
    assert run.calls("ShieldBot1") == ["PickUp 5 0", "GoTo 0 2", "GoTo 0 1", "GoTo 1 2",
                                       "PutDown 5 2"]
    assert run.calls("EV3_1") == DETOUR_ERRAND["EV3_1"]
    _repaired(run, "ShieldBot1", "GoTo(hall, kitchen)", "GoTo 0 1", "GoTo(hall, lobby)")
    # the hand-over after the repaired leg, and the EV3 took the cup only then
    assert run.first("ShieldBot1", "meta", "GoTo 1 2") < \
        run.first("ShieldBot1", "team", "handover g1handover1#1 sent on") < \
        run.first("EV3_1", "meta", "PickUp 5 2")
    assert run.first("ShieldBot1", "team", "handover g1handover1#1 acknowledged by") is not None
    # between the detour's legs the robot served the team (its service's first poll)
    legs = [t for t, line in run.lines("ShieldBot1", "meta") if line in ("GoTo 0 1", "GoTo 1 2")]
    assert any(legs[0] < t < legs[1] and line == 'ReceivedMessage "g1handover1#1ok"'
               for t, line in run.lines("ShieldBot1", "meta"))


def test_a_failed_step_the_ev3_can_repair_is_replanned_on_board(tmp_path):
    """The EV3 bumps with the cup on its way to the office (python-ev3dev2's touch
    sensor): the Python runtime replans through the study and puts the cup down."""
    path = scenario(tmp_path, 'description = "a bump"\nduration = "9s"\n'
                              "[inputs.EV3_1]\n"
                              'touch = [[0, false], ["2000ms", true], ["2300ms", false]]\n')
    (run,) = run_team(DETOUR, path)
    assert run.calls("ShieldBot1") == DETOUR_ERRAND["ShieldBot1"]
    assert run.calls("EV3_1") == ["GoTo 4 2", "PickUp 5 2", "GoTo 2 4", "GoTo 2 3", "GoTo 3 4",
                                  "PutDown 5 4"]
    _repaired(run, "EV3_1", "GoTo(kitchen, office)", "GoTo 2 3", "GoTo(kitchen, study)")


def test_a_repair_the_robot_gives_up_is_a_team_failure(tmp_path):
    """The Shield-Bot's detour bumps too (the lobby's way): with both ways learnt
    blocked its runtime finds no way to the kitchen and gives up; only then is it a
    team failure, which the EV3 hears, and it stops before taking the cup."""
    path = scenario(tmp_path, 'description = "two bumps"\nduration = "6s"\n'
                              "[inputs.ShieldBot1]\n"
                              'bumper = [[0, false], ["600ms", true], ["900ms", false], '
                              '["1200ms", true], ["1500ms", false]]\n')
    (run,) = run_team(DETOUR, path)
    assert run.calls("ShieldBot1") == ["PickUp 5 0", "GoTo 0 2", "GoTo 0 1"]
    given_up = run.first("ShieldBot1", "meta", 'Log "colc: goal 1 cannot be reached from here"')
    told = run.first("ShieldBot1", "meta", 'Log "colc team: GoTo(hall, kitchen) failed; goal 1 '
                                           'given up, telling EV3_1"')
    assert run.first("ShieldBot1", "meta", 'Log "colc failed: GoTo(hall, lobby)"') < \
        given_up < told
    heard = run.first("EV3_1", "team", "failure g1fail:ShieldBot1:EV3_1#1 heard from "
                                       "Detour_ShieldBot1/ShieldBot1: the team stops")
    stopped = run.first("EV3_1", "meta", 'Log "colc team: ShieldBot1 failed a step; goal 1 '
                                         'stopped"')
    assert told < heard <= stopped
    assert run.calls("EV3_1") == ["GoTo 4 2"]


def test_colc_sim_shows_the_repair_in_the_trace(tmp_path):
    path = scenario(tmp_path, 'description = "a bump"\nduration = "6s"\n'
                              "[inputs.ShieldBot1]\n"
                              'bumper = [[0, false], ["600ms", true], ["900ms", false]]\n')
    done = run_colc("sim", DETOUR, "--fleet", "--scenario", path, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    failed = next(i for i, line in enumerate(lines)
                  if line.endswith('Log "colc failed: GoTo(hall, kitchen)"'))
    replan = next(i for i, line in enumerate(lines)
                  if line.endswith('Log "colc replan 1: 2 step(s), next GoTo(hall, lobby)"'))
    assert failed < replan
    assert " Detour_ShieldBot1/ShieldBot1 " in lines[replan]
