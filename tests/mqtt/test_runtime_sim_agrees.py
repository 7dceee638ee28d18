"""The simulator runs the robot's own service layer on its virtual clock, with
the network's latency modelled (TCP's handshake, then CONNECT and CONNACK), and
agrees with the real thing: fixtures/Runtime.commonlang's Echo on the EV3, once in
`colc sim --fleet` with a 15 ms one-way latency and once in real time (python-ev3dev2
on a fake sysfs, ev3_runner.py --real-time) against a real mosquitto through the
tests' latency proxy at 15 ms each way. When it connects and when its first
message (its own greeting, back from the broker) arrives agree within one loop
pass (100 ms). Times count from the robot's first motor command (its first pass,
just after StartConnection began the attempt): before it the real program spends
a few hundred ms importing python-ev3dev2 and paho, which the simulation does not
count."""

from __future__ import annotations

import json
import time

import pytest
from latency_proxy import LatencyProxy
from network_robots import CONNECTED
from runtime_robots import SCRIPT, build, mqtt_env, start

from colc_testing import run_colc

PASS_MS = 100.0
ONE_WAY_MS = 15


def simulated(tmp_path):
    scenario = tmp_path / "network.toml"
    scenario.write_text(f'description = "a {2 * ONE_WAY_MS} ms round trip"\n'
                        f'duration = "3s"\n\n[network]\nlatency = "{ONE_WAY_MS}ms"\n')
    done = run_colc("sim", SCRIPT, "--target", "Echo", "--fleet", "--scenario", scenario,
                    "--trace", tmp_path / "trace.txt", timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    connected = got = first_motor = None
    passes = []
    for line in (tmp_path / "trace.txt").read_text().splitlines():
        fields = line.split(" ", 4)
        if len(fields) < 4 or line.startswith("#"):
            continue
        t = float(fields[0])
        if first_motor is None and fields[2] == "motor":
            first_motor = t
        if fields[2:4] == ["motor", "outA"] and "command=run-forever" in line:
            passes.append(t)
        if connected is None and "colc: MQTT: connected" in line:
            connected = t
        if got is None and fields[2:4] == ["out", "text"] and "got hello" in line:
            got = t
    return (connected - first_motor, got - first_motor,
            [pass_of(passes, connected), pass_of(passes, got)])


def real(tmp_path):
    program = build("Echo", "ev3", tmp_path / "real")
    broker_folder = tmp_path / "broker"
    broker_folder.mkdir()
    from mqtt_broker import Broker

    broker = Broker(broker_folder).start()
    proxy = LatencyProxy(broker.port, delay_ms=ONE_WAY_MS).start()
    handle = start("ev3", program, tmp_path / "run", mqtt_env(proxy.port), seconds=3)
    try:
        connected = handle.wait_for(CONNECTED, seconds=5)
        got = handle.wait_for(r"^got hello$", seconds=5)
        time.sleep(0.2)
    finally:
        handle.stop()
        proxy.stop()
        broker.stop()
    assert connected is not None and got is not None, handle.tail()
    record = json.loads((tmp_path / "run" / "writes.json").read_text())
    first_motor = record["start"] + record["writes"][0][0]
    passes = [record["start"] + t for t, port, attribute, value in record["writes"]
              if (port, attribute, value) == ("outA", "command", "run-forever")]
    return ((connected - first_motor) * 1000.0, (got - first_motor) * 1000.0,
            [pass_of(passes, connected), pass_of(passes, got)])


def pass_of(pass_starts, t):
    """Which loop pass (1, 2, ...) was under way at t: its drive had started."""
    return sum(1 for start in pass_starts if start <= t)


def test_simulated_and_real_runs_agree_within_a_loop_pass(tmp_path):
    sim_connected, sim_got, sim_passes = simulated(tmp_path)
    real_connected, real_got, real_passes = real(tmp_path)
    print(f"connected: simulated {sim_connected:.1f} ms (pass {sim_passes[0]}), real "
          f"{real_connected:.1f} ms (pass {real_passes[0]}); first message: simulated "
          f"{sim_got:.1f} ms (pass {sim_passes[1]}), real {real_got:.1f} ms "
          f"(pass {real_passes[1]})")
    # the same loop pass, or the next: an arrival near a pass's end may fall on
    # either side of it
    for sim_pass, real_pass in zip(sim_passes, real_passes):
        assert abs(sim_pass - real_pass) <= 1, (sim_passes, real_passes)
    assert sim_connected == pytest.approx(real_connected, abs=PASS_MS)
    # and neither is the trivial answer: both take at least a round trip
    assert sim_connected >= 2 * ONE_WAY_MS and real_connected >= 2 * ONE_WAY_MS


def test_a_six_second_pass_connects_in_its_first_pass_in_simulation_too(tmp_path):
    """LongDrive at 200 ms round trip: what test_runtime_python.py shows in real
    time, the simulation says too (connected long before the 6 s pass ends)."""
    scenario = tmp_path / "slow.toml"
    scenario.write_text('description = "a 200 ms round trip"\nduration = "7s"\n\n'
                        '[network]\nlatency = "100ms"\n')
    done = run_colc("sim", SCRIPT, "--target", "LongDrive/EV3_1", "--fleet", "--scenario",
                    scenario, "--trace", tmp_path / "trace.txt", timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    lines = (tmp_path / "trace.txt").read_text().splitlines()
    connected = [float(line.split(" ", 1)[0]) for line in lines
                 if "colc: MQTT: connected" in line]
    assert connected and 400.0 <= connected[0] < 1000.0, connected
