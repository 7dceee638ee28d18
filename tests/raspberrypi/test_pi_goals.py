"""Goals at run time on the Raspberry Pi (docs/language.md#goals-at-run-time), for
real: the errand script of the EV3 and the Shield-Bot, built for the Pi, runs on the
real gpiozero's mock pins (real time) against a real mosquitto; `colc goal send`
sends it a goal, which it plans on board, drives (the motor driver's pins) and
answers as the others do, and a bad goal after it is answered with an error."""

from __future__ import annotations

import json
import queue
import signal
import subprocess
import sys
import threading

import paho.mqtt.client as mqtt
import pytest
from colc_testing import ROOT, run_colc
from pi_testing import TESTS

sys.path.insert(0, str(TESTS / "mqtt"))

from mqtt_broker import Broker

# the program under the real gpiozero on PWM-capable mock pins; Ctrl-C (SIGINT) ends
# it as on a Pi, and the pins' history is printed last
HARNESS = """\
import json, runpy, sys
from gpiozero import Device
from gpiozero.pins.mock import MockFactory, MockPWMPin
Device.pin_factory = MockFactory(pin_class=MockPWMPin)
try:
    runpy.run_path(sys.argv[1], run_name="__main__")
finally:
    states = {pin.info.name: [s.state for s in pin.states]
              for pin in Device.pin_factory.pins.values()}
    print(json.dumps(states), flush=True)
"""

GOALS = "robots/errand/goals"


@pytest.fixture
def broker(tmp_path):
    instance = Broker(tmp_path).start()
    yield instance
    instance.stop()


def _lines(stream, into):
    for line in stream:
        into.put(line.rstrip("\n"))


def test_the_pi_achieves_a_goal_sent_at_run_time(pi_env, broker, tmp_path):
    script = tmp_path / "Errand.commonlang"
    script.write_text((ROOT / "tests" / "fixtures" / "goals" / "Requests.commonlang")
                      .read_text().replace("targets (LegoMindstormsEV3, EV3_1)",
                                           "targets (RaspberryPi, ExampleRaspberryPiRobot)"))
    built = run_colc("build", script, "-o", tmp_path / "out", "-D", "MQTT_HOST=127.0.0.1",
                     "-D", f"MQTT_PORT={broker.port}", env=pi_env)
    assert built.returncode == 0, built.stderr
    program = tmp_path / "out" / "RaspberryPi" / "ErrandExampleRaspberryPiRobot.py"
    heard = queue.Queue()
    subscribed = queue.Queue()
    watcher = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
    watcher.on_message = lambda c, u, m: heard.put((m.topic, m.payload.decode()))
    watcher.on_subscribe = lambda c, u, mid, reasons, props: subscribed.put(mid)
    watcher.connect("127.0.0.1", broker.port)
    watcher.loop_start()
    _, mid = watcher.subscribe([("robots/errand/hello", 0), (GOALS + "/answers", 0)])
    assert subscribed.get(timeout=10) == mid
    robot = subprocess.Popen([sys.executable, "-c", HARNESS, str(program)], text=True,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    said = queue.Queue()
    threading.Thread(target=_lines, args=(robot.stdout, said), daemon=True).start()
    url = f"mqtt://127.0.0.1:{broker.port}"
    try:
        # its hello goes out after its subscription (the link subscribes first)
        assert heard.get(timeout=20) == ("robots/errand/hello", "ready")
        sent = run_colc("goal", "send", script, "placed(cup, office)", "--broker", url,
                        "--id", "p1", "--wait", "20s", env=pi_env, timeout=40)
        assert sent.returncode == 0, sent.stdout + sent.stderr
        assert sent.stdout.splitlines()[-1] == "achieved p1"
        assert heard.get(timeout=5) == (GOALS + "/answers", "achieved p1")
        watcher.publish(GOALS, "goal p2: placed(cup, garden)")
        assert heard.get(timeout=10) == (GOALS + "/answers", "error p2: unknown object garden")
    finally:
        robot.send_signal(signal.SIGINT)
        robot.wait(timeout=10)
        watcher.loop_stop()
    lines = []
    while not said.empty():
        lines.append(said.get())
    assert "colc goal received: goal p1: placed(cup, office)" in lines
    # the plan it made on board: to the kitchen, the cup, to the office, put down
    assert lines.index("colc goal answered: achieved p1") > lines.index(
        "colc replan 1: 4 step(s), next GoTo(hall, kitchen)")
    states = json.loads(lines[-1])
    # two legs driven at DRIVE_SPEED_PERCENT (50), stopped after each, between what
    # gpiozero's own set-up and close write (1.0, then 0.0)
    for pin in ("GPIO12", "GPIO13"):
        assert states[pin][2:6] == [0.5, 0.0, 0.5, 0.0], json.dumps(states)
        assert states[pin].count(0.5) == 2, json.dumps(states)
