"""`colc sim --fleet`: two EV3 robots (examples/Messages.commonlang with the follower
on an EV3 too) on the real python-ev3dev2, in lockstep through the virtual broker.

The follower moves when the coordinator says so and answers; the same seed gives
the same merged trace; a link's latency shows exactly in every receive time; loss
drops messages, the same ones for the same seed. The example as shipped adds a
Shield-Bot follower: its firmware in simavr behind the real `colc bridge` logic.
A robot whose simulator has no lockstep is refused at its target pair.
"""

from __future__ import annotations

import pytest
from colc_testing import ROOT, run_colc
from sim_testing import SCENARIOS, SIM_FIXTURES

from commonlang.diagnostics import CompileError
from commonlang.sim.fleet import simulate_fleet

FLEET = SIM_FIXTURES / "FleetMessages.commonlang"
MESSAGES = ROOT / "examples" / "Messages.commonlang"
COORDINATOR, FOLLOWER = "Coordinator/EV3_1", "Follower/EV3_1"
SHIELDBOT = "Follower/ShieldBot1"
PRESS = """
description = "the coordinator's touch sensor pressed once, at 1 s"
duration = "{duration}"
[inputs.Coordinator]
touch = [[0, false], ["1s", true], ["{release}", false]]
"""


def scenario(tmp_path, network="", duration="2.5s", name="fleet.toml", release="1.2s"):
    path = tmp_path / name
    path.write_text(PRESS.format(duration=duration, release=release) + network,
                    encoding="utf-8")
    return path


def events(fleet, name, *sources):
    run = fleet.runs[fleet.names.index(name)]
    return [e for e in run.events if not sources or e.source in sources]


def first(items, predicate):
    return next(item for item in items if predicate(item))


@pytest.fixture(scope="module")
def plain(tmp_path_factory):
    return simulate_fleet(FLEET, scenario(tmp_path_factory.mktemp("plain")))


def test_the_follower_moves_on_the_coordinators_command(plain):
    assert plain.names == [COORDINATOR, FOLLOWER]
    go = first(events(plain, FOLLOWER, "receive"), lambda e: e.detail.startswith('"go"'))
    assert go.name == "fleet/follower" and go.detail == f'"go" from {COORDINATOR}'
    commands = [e for e in events(plain, FOLLOWER, "motor") if e.detail.startswith("command=run")]
    assert commands, "the follower's motors never ran"
    assert min(e.t_ms for e in commands) > go.t_ms      # not before it was told
    calls = [c.label() for c in plain.runs[1].calls if c.name in ("MoveForward", "TurnRight")]
    assert calls[:2] == ["MoveForward 500", "TurnRight 90"]
    # the answer goes back and the coordinator counts it
    done = first(events(plain, COORDINATOR, "receive"), lambda e: '"done"' in e.detail)
    logged = first(events(plain, COORDINATOR, "out"), lambda e: "round 1" in e.detail)
    assert go.t_ms < done.t_ms < logged.t_ms
    lines = plain.lines(("send", "receive"))
    assert lines[0] == f'{first(events(plain, COORDINATOR, "send"), bool).t_ms:.3f} ' \
                       f'{COORDINATOR} send fleet/follower "go"'


def test_the_default_link_is_5_ms_each_way(plain):
    sent = [(e.name, e.detail, e.t_ms) for run in plain.runs for e in run.events
            if e.source == "send"]
    receives = [e for run in plain.runs for e in run.events if e.source == "receive"]
    assert len(receives) >= 4
    for receive in receives:
        payload = receive.detail.rsplit(" from ", 1)[0]
        assert receive.t_ms - max(t for topic, p, t in sent
                                  if topic == receive.name and p == payload
                                  and t < receive.t_ms) == pytest.approx(10.0)


def test_the_same_seed_gives_the_same_trace(tmp_path):
    # held for 2 s, the sensor makes the coordinator say "go" several times
    noisy = scenario(tmp_path, '[network]\nlatency = "4ms"\njitter = "6ms"\nloss = 0.25\n',
                     duration="4s", release="3s")
    once = simulate_fleet(FLEET, noisy, seed=11)
    again = simulate_fleet(FLEET, noisy, seed=11)
    assert once.lines() == again.lines()
    sources = {line.split(" ")[2] for line in once.lines()}
    assert {"send", "receive", "lost", "motor"} <= sources
    assert len(once.lines()) > 500


def test_latency_shifts_the_receive_events_by_it(tmp_path, plain):
    slow = simulate_fleet(FLEET, scenario(tmp_path, '[network.Follower]\nlatency = "60ms"\n'))
    go_sent = first(events(slow, COORDINATOR, "send"), bool)
    assert go_sent.t_ms == first(events(plain, COORDINATOR, "send"), bool).t_ms
    go = first(events(slow, FOLLOWER, "receive"), bool)
    assert go.t_ms == pytest.approx(go_sent.t_ms + 5 + 60)
    plain_go = first(events(plain, FOLLOWER, "receive"), bool)
    assert go.t_ms - plain_go.t_ms == pytest.approx(55.0)
    done_sent = first(events(slow, FOLLOWER, "send"), bool)
    done = first(events(slow, COORDINATOR, "receive"), bool)
    assert done.t_ms == pytest.approx(done_sent.t_ms + 60 + 5)
    # the follower's motors start later by as much
    start = first(events(slow, FOLLOWER, "motor"), lambda e: e.detail.startswith("command=run"))
    plain_start = first(events(plain, FOLLOWER, "motor"),
                        lambda e: e.detail.startswith("command=run"))
    assert start.t_ms > plain_start.t_ms + 40


def test_loss_drops_messages_deterministically(tmp_path):
    cut = simulate_fleet(FLEET, scenario(tmp_path, '[network.Follower]\nloss = 1.0\n'))
    assert events(cut, FOLLOWER, "receive") == []
    assert not [e for e in events(cut, FOLLOWER, "motor") if e.detail.startswith("command=run")]
    lost = events(cut, FOLLOWER, "lost")
    assert lost and lost[0].name == "fleet/follower" and lost[0].detail.startswith('"go"')
    lossy = scenario(tmp_path, '[network]\nloss = 0.3\n', duration="6s", name="lossy.toml")
    runs = [simulate_fleet(FLEET, lossy, seed=seed) for seed in (3, 3)]
    lost_lines = [fleet.lines(("lost",)) for fleet in runs]
    assert lost_lines[0] == lost_lines[1]


def test_cli_fleet_prints_one_merged_trace(tmp_path):
    trace = tmp_path / "fleet.trace"
    done = run_colc("sim", FLEET, "--fleet", "--scenario", scenario(tmp_path), "--seed", "4",
                    "--trace", trace, "-q")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("colc sim: fleet of 2 robots, seed 4: 2.500 s simulated in ")
    assert lines[1].startswith(f"colc sim: {COORDINATOR} (LegoMindstormsEV3): ")
    written = trace.read_text().splitlines()
    assert written[0].startswith(f"# fleet: {COORDINATOR}, {FOLLOWER};")
    assert any(f' {FOLLOWER} receive fleet/follower "go" from {COORDINATOR}' in line
               for line in written)
    times = [float(line.split(" ")[0]) for line in written[1:]]
    assert times == sorted(times)


@pytest.fixture(scope="module")
def mixed():
    """examples/Messages.commonlang as shipped: the Shield-Bot follower's firmware in
    simavr behind the real bridge logic, with the two EV3 robots."""
    return simulate_fleet(MESSAGES, SCENARIOS / "fleet.toml")


def test_a_shieldbot_behind_its_bridge_plays_along(mixed):
    assert mixed.names == [COORDINATOR, SHIELDBOT, FOLLOWER]
    receives = events(mixed, SHIELDBOT, "receive")
    go = first(receives, lambda e: e.detail.startswith('"go"'))
    # both followers get the same message at the same time: 5 ms + 5 ms after it left
    go_sent = first(events(mixed, COORDINATOR, "send"), bool)
    assert go.t_ms == pytest.approx(go_sent.t_ms + 10.0)
    assert first(events(mixed, FOLLOWER, "receive"), bool).t_ms == go.t_ms
    # the firmware takes it at its next poll and drives: servo pulses after it
    drive = first(mixed.runs[1].calls, lambda c: c.name == "MoveForward")
    assert go.t_ms < drive.t_ms < go.t_ms + 60
    servos = [e for e in events(mixed, SHIELDBOT, "servo") if e.t_ms > go.t_ms]
    assert servos and servos[0].t_ms > drive.t_ms
    # its "done" goes through the bridge: the `pub` line, then the broker
    pub = first(events(mixed, SHIELDBOT, "mqtt"), lambda e: e.name == "pub")
    done = first(events(mixed, SHIELDBOT, "send"), bool)
    assert (done.name, done.detail) == ("fleet/coordinator", '"done"')
    assert pub.t_ms < done.t_ms < pub.t_ms + 10        # when its line was complete
    heard = first(events(mixed, COORDINATOR, "receive"), lambda e: SHIELDBOT in e.detail)
    assert heard.t_ms == pytest.approx(done.t_ms + 10.0)
    said = [e.detail for e in events(mixed, SHIELDBOT, "net") if e.name == "bridge"]
    assert any("connected to colc-sim-broker:1883" in text for text in said)


def test_a_mixed_fleet_is_deterministic(mixed):
    again = simulate_fleet(MESSAGES, SCENARIOS / "fleet.toml")
    assert again.lines() == mixed.lines()


def test_a_simulator_without_a_lockstep_is_refused(monkeypatch):
    from commonlang.platforms.arduino.simavr.simulator import SimavrSimulator
    from commonlang.sim.fleet import plan_fleet
    from commonlang.platform.simulator import Simulator

    monkeypatch.setattr(SimavrSimulator, "fleet_member", Simulator.fleet_member)
    with pytest.raises(CompileError) as caught:
        plan_fleet(MESSAGES)
    [problem] = caught.value.diagnostics
    assert (problem.line, problem.col) == (31, 26)
    assert problem.message.startswith("(ArduinoShieldBot, ShieldBot1) of script 'Follower' "
                                      "is not yet simulated in a fleet")


def test_a_network_section_for_no_robot_is_an_error(tmp_path):
    bad = scenario(tmp_path, '[network.Leader]\nlatency = "1ms"\n')
    done = run_colc("sim", FLEET, "--fleet", "--scenario", bad)
    assert done.returncode == 1
    assert f"{bad}:6: error[E0703]: [network.Leader] names no robot of the fleet" in done.stderr
