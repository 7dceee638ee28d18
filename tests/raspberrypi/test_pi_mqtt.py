"""The Pi's MQTT over paho, for real: the Messages example's follower, built for the
Pi, runs on the real gpiozero's mock pins (real time) against a real mosquitto on a
loopback port; told "go", it drives forward and answers "done", as the EV3 does
(tests/mqtt/test_ev3_mqtt.py)."""

from __future__ import annotations

import json
import queue
import re
import signal
import subprocess
import sys
import threading
import time

import paho.mqtt.client as mqtt
import pytest
from colc_testing import ROOT, run_colc
from pi_testing import TESTS

sys.path.insert(0, str(TESTS / "mqtt"))

from mqtt_broker import Broker  # noqa: E402

# The program under the real gpiozero on PWM-capable mock pins; Ctrl-C (SIGINT) ends
# it the way it ends on a Pi, and the pins' history is printed last.
HARNESS = """\
import json, runpy, sys
from gpiozero import Device
from gpiozero.pins.mock import MockFactory, MockPWMPin
Device.pin_factory = MockFactory(pin_class=MockPWMPin)
runpy.run_path(sys.argv[1], run_name="__main__")
states = {pin.info.name: [s.state for s in pin.states] for pin in Device.pin_factory.pins.values()}
print(json.dumps(states), flush=True)
"""


@pytest.fixture
def broker(tmp_path):
    instance = Broker(tmp_path).start()
    yield instance
    instance.stop()


def lines_of(stream, into):
    for line in stream:
        into.put(line.rstrip("\n"))


def wait_for(lines, pattern, seconds=10.0):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        try:
            line = lines.get(timeout=0.1)
        except queue.Empty:
            continue
        if re.search(pattern, line):
            return line
    raise AssertionError(f"no line like {pattern!r} within {seconds} s")


def test_the_follower_obeys_go_and_answers_done(pi_env, broker, tmp_path):
    script = tmp_path / "Messages.commonlang"
    script.write_text((ROOT / "examples" / "Messages.commonlang").read_text().replace(
        "script Follower targets (ArduinoShieldBot, ShieldBot1)",
        "script Follower targets (RaspberryPi, ExampleRaspberryPiRobot)"))
    done = run_colc("build", script, "-o", tmp_path / "out", "-D", "MQTT_HOST=127.0.0.1",
                    "-D", f"MQTT_PORT={broker.port}", env=pi_env)
    assert done.returncode == 0, done.stderr
    program = tmp_path / "out" / "RaspberryPi" / "FollowerExampleRaspberryPiRobot.py"
    answers = queue.Queue()
    listener = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
    listener.on_message = lambda client, userdata, message: answers.put(message.payload)
    listener.connect("127.0.0.1", broker.port)
    listener.subscribe("fleet/coordinator")
    listener.loop_start()
    robot = subprocess.Popen([sys.executable, "-c", HARNESS, str(program)], text=True,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    said = queue.Queue()
    threading.Thread(target=lines_of, args=(robot.stderr, said), daemon=True).start()
    try:
        assert "connected to 127.0.0.1" in wait_for(said, r"colc: MQTT: connected")
        # retained: the broker hands it over when the robot's subscription arrives,
        # or at once if it is there already -- once either way, with no wait for it
        listener.publish("fleet/follower", "go", retain=True)
        assert answers.get(timeout=5) == b"done"
        listener.publish("fleet/follower", b"", retain=True)     # the broker forgets it
    finally:
        robot.send_signal(signal.SIGINT)
        out, _ = robot.communicate(timeout=10)
        listener.loop_stop()
    states = json.loads(out.splitlines()[-1])
    # "go": MoveForward(500) at DRIVE_SPEED_PERCENT on both enable pins, then stopped
    assert states["GPIO12"] == [0.0, 0.5, 0.0] and states["GPIO13"] == [0.0, 0.5, 0.0]
    assert states["GPIO22"] == [0.0, 1.0, 0.0] and states["GPIO23"] == [0.0, 1.0, 0.0]
