"""The EV3 programs talk through a real mosquitto broker with paho-mqtt, running
against the real python-ev3dev2 on a fake sysfs (tests/fixtures/fake_ev3_sysfs.py)."""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

import paho.mqtt.client as mqtt
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "fixtures"))

from fake_ev3_sysfs import FakeBrick, load_program  # noqa: E402

from commonlang.driver import CompileOptions, compile_file  # noqa: E402

MESSAGES = ROOT / "examples" / "Messages.commonlang"
# The fake brick replaces time.sleep with its virtual clock while a test runs; the
# waits for the network below must really wait.
real_sleep = time.sleep
PINGPONG = Path(__file__).parent / "fixtures" / "PingPong.commonlang"


def ev3_program(tmp_path, source, script, defines):
    result = compile_file(source, CompileOptions(only="EV3_1", defines=defines))
    output = next(o for o in result.outputs if o.script == script)
    path = tmp_path / f"{script}.py"
    path.write_text(output.text)
    return path


def settle(step, seconds=0.3):
    """Keep a robot's loop (its network traffic) going for a while of real time: what
    paho queues inside a callback — the subscriptions made on connect — is written
    on the next loop, and the broker must have it before anyone publishes."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        step()
        real_sleep(0.002)


def until(condition, step, seconds=15.0):
    """Call step() until condition() holds; fail after `seconds` of real time."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if condition():
            return
        step()
        real_sleep(0.002)
    pytest.fail("condition not reached in time")


class Listener:
    """A paho client that records every message on the topics it subscribes to."""

    def __init__(self, port, *topics):
        self.messages = []
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        self.client.on_message = lambda c, u, m: self.messages.append((m.topic, m.payload))
        self.client.connect("127.0.0.1", port)
        for topic in topics:
            self.client.subscribe(topic)
        self.client.loop_start()
        real_sleep(0.3)

    def publish(self, topic, payload):
        self.client.publish(topic, payload).wait_for_publish(2)

    def close(self):
        self.client.loop_stop()
        self.client.disconnect()


@pytest.fixture
def brick(tmp_path):
    fake = FakeBrick(tmp_path / "sys")
    with fake.installed():
        yield fake


def connected(program):
    return program.mqtt_link().connected


def test_follower_receives_go_runs_its_motors_and_answers(tmp_path, broker, brick):
    path = ev3_program(tmp_path, MESSAGES, "Follower",
                       {"MQTT_HOST": "127.0.0.1", "MQTT_PORT": str(broker.port)})
    program = load_program(path, "follower_go")
    listener = Listener(broker.port, "fleet/coordinator")
    try:
        program.setup()
        until(lambda: connected(program), program.loop)
        settle(program.loop)   # the broker must have the subscription
        assert brick.runs("outA") == []
        listener.publish("fleet/follower", "go")
        until(lambda: brick.runs("outA"), program.loop)
        first = brick.runs("outA")[0]
        assert first.speed_sp > 0 and brick.runs("outB")[0].speed_sp > 0
        assert first.stop - first.start == pytest.approx(0.5)
        until(lambda: ("fleet/coordinator", b"done") in listener.messages, program.loop)
    finally:
        listener.close()


def test_broker_address_from_the_environment_at_run_time(tmp_path, broker, brick,
                                                         monkeypatch):
    path = ev3_program(tmp_path, MESSAGES, "Follower", {})
    assert 'MQTT_HOST = os.environ.get("COLC_MQTT_HOST", "")' in path.read_text()
    monkeypatch.setenv("COLC_MQTT_HOST", "127.0.0.1")
    monkeypatch.setenv("COLC_MQTT_PORT", str(broker.port))
    program = load_program(path, "follower_env")
    program.setup()
    until(lambda: connected(program), program.loop)


def test_unreachable_broker_keeps_the_loop_running_and_connects_later(
        tmp_path, broker, brick, capsys):
    port = broker.port
    broker.stop()
    path = ev3_program(tmp_path, MESSAGES, "Follower",
                       {"MQTT_HOST": "127.0.0.1", "MQTT_PORT": str(port)})
    program = load_program(path, "follower_down")
    program.setup()
    for _ in range(50):
        program.loop()        # must neither raise nor block
    assert not connected(program)
    err = capsys.readouterr().err
    # one attempt so far (the next one waits about a second): one line
    assert err.count(f"colc: MQTT: cannot reach the broker 127.0.0.1:{port}") == 1
    assert re.search(r"\(\[Errno 111\] Connection refused\); retrying in 1\.[01] s\n$", err)
    broker.start()
    until(lambda: connected(program), program.loop, seconds=10)


def test_broker_restart_mid_run_reconnects_and_resubscribes(tmp_path, broker, brick):
    path = ev3_program(tmp_path, MESSAGES, "Follower",
                       {"MQTT_HOST": "127.0.0.1", "MQTT_PORT": str(broker.port)})
    program = load_program(path, "follower_restart")
    program.setup()
    until(lambda: connected(program), program.loop)
    broker.restart()
    until(lambda: not connected(program), program.loop)
    until(lambda: connected(program), program.loop, seconds=10)
    settle(program.loop)
    listener = Listener(broker.port, "fleet/coordinator")
    try:
        listener.publish("fleet/follower", "go")
        until(lambda: ("fleet/coordinator", b"done") in listener.messages, program.loop)
    finally:
        listener.close()


def test_malformed_oversized_and_unexpected_payloads(tmp_path, broker, brick):
    path = ev3_program(tmp_path, MESSAGES, "Follower",
                       {"MQTT_HOST": "127.0.0.1", "MQTT_PORT": str(broker.port)})
    program = load_program(path, "follower_bad")
    program.setup()
    until(lambda: connected(program), program.loop)
    program.Subscribe("fleet/#")   # so that other fleet topics reach the robot
    settle(program.loop)
    listener = Listener(broker.port)
    try:
        listener.publish("fleet/follower", b"\xff\xfe go")      # not UTF-8
        listener.publish("fleet/follower", b"g" * 5000)         # over the 1024-byte limit
        listener.publish("elsewhere/topic", b"go")              # not subscribed: never arrives
        listener.publish("fleet/follower", b"")
        deadline = time.monotonic() + 1.0
        while time.monotonic() < deadline:
            program.mqtt_link().poll()
        queue = list(program.mqtt_link().queue)
        assert queue == ["\ufffd\ufffd go", ""]
        assert program.ReceivedMessage("go") is False
        assert brick.runs("outA") == []
        listener.publish("fleet/follower", "go")
        until(lambda: brick.runs("outA"), program.loop)
    finally:
        listener.close()


def test_received_message_takes_exactly_one_and_the_queue_is_bounded(tmp_path, broker, brick):
    path = ev3_program(tmp_path, PINGPONG, "Ponger",
                       {"MQTT_HOST": "127.0.0.1", "MQTT_PORT": str(broker.port)})
    program = load_program(path, "ponger_queue")
    program.setup()
    until(lambda: connected(program), program.loop)
    settle(program.loop)
    link = program.mqtt_link()
    assert link.topics == ["pingpong/ponger"]      # subscribing twice is harmless
    listener = Listener(broker.port)
    try:
        for n in range(40):
            listener.publish("pingpong/ponger", f"m{n}")
        until(lambda: "m39" in link.queue, link.poll)
        assert len(link.queue) == 32 and link.queue[0] == "m8"   # the oldest were dropped
        listener.publish("pingpong/ponger", "m39")
        until(lambda: list(link.queue).count("m39") == 2, link.poll)
        assert program.ReceivedMessage("m39") is True
        assert list(link.queue).count("m39") == 1
        assert program.ReceivedMessage("nothing") is False
    finally:
        listener.close()


def test_two_generated_robots_play_ping_pong_without_losing_a_message(
        tmp_path, broker, brick, capsys):
    defines = {"MQTT_HOST": "127.0.0.1", "MQTT_PORT": str(broker.port)}
    ponger = load_program(ev3_program(tmp_path, PINGPONG, "Ponger", defines), "pp_ponger")
    pinger = load_program(ev3_program(tmp_path, PINGPONG, "Pinger", defines), "pp_pinger")
    ponger.setup()
    until(lambda: connected(ponger), ponger.loop)
    settle(ponger.loop)
    pinger.setup()
    until(lambda: connected(pinger), pinger.loop)

    def both():
        pinger.loop()
        ponger.loop()

    until(lambda: pinger.rounds >= 50, both, seconds=20)
    out = capsys.readouterr().out.splitlines()
    assert [line for line in out if line.startswith("round ")][:50] == \
        [f"round {n}" for n in range(1, 51)]
