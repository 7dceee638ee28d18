"""The WiFi Shield-Bot (commonlang/platforms/arduino/robots/ESP8266ShieldBot.xml) against a real mosquitto.

No ESP toolchain is packaged, so the sketch that the installed colc builds is
compiled with the host g++ (address and undefined-behaviour sanitizers on)
against the stand-in in tests/mqtt/host_esp/ (Arduino core, ESP8266WiFi, and
PubSubClient on libmosquitto) and runs as a process. paho-mqtt 2.x plays the
rest of the fleet; the servo pulses come from the stand-in's pin log.
"""

from __future__ import annotations

import os
import re
import subprocess
import threading
import time
import xml.etree.ElementTree as ET
from collections import Counter
from itertools import pairwise
from pathlib import Path

import paho.mqtt.client as mqtt
import pytest
from colc_testing import run_colc, SHIPPED_ROBOTS

HERE = Path(__file__).resolve().parent
HOST_ESP = HERE / "host_esp"
FOLLOWER = HERE / "fixtures" / "WiFiFollower.commonlang"
WHISKERS = HERE / "fixtures" / "WiFiWhiskers.commonlang"
KIND_FILE = SHIPPED_ROBOTS / "ESP8266ShieldBot.xml"
CXX = ["g++", "-std=gnu++17", "-g", "-O0", "-Wall", "-Wextra", "-Werror",
       "-fsanitize=address,undefined", "-fno-sanitize-recover=all", f"-I{HOST_ESP}"]

# ShieldBotWiFi1: servo pins, calibration, limits
LEFT_SERVO, RIGHT_SERVO, LEFT_WHISKER = 14, 12, 5
STOP, FAST_CW, FAST_CCW = 1500, 1700, 1300
TURN_RIGHT_90 = (90 * 7 + 19) // 20          # 20 ms frames of a 630 ms pivot
PAYLOAD_LIMIT, QUEUE_LIMIT = 128, 8


def compile_or_fail(args):
    result = subprocess.run(CXX + args, check=False, capture_output=True, text=True, timeout=120)
    if result.returncode != 0:
        pytest.fail(f"g++ {' '.join(args)} failed:\n{result.stderr[-4000:]}")


@pytest.fixture(scope="module")
def stand_in(tmp_path_factory):
    """The stand-in's own sources, compiled once for the module."""
    folder = tmp_path_factory.mktemp("host_esp")
    objects = []
    for source in ("main.cpp", "PubSubClient.cpp"):
        obj = folder / f"{source}.o"
        compile_or_fail(["-c", str(HOST_ESP / source), "-o", str(obj)])
        objects.append(str(obj))
    return objects


def build(tmp_path, script, defines):
    """colc build with -D NAME=VALUE for each define; the CompletedProcess and the output folder."""
    out = tmp_path / "build"
    args = ["build", script, "-o", out]
    for name, value in defines.items():
        args += ["-D", f"{name}={value}"]
    return run_colc(*args), out


def robot_program(tmp_path, stand_in, script, defines):
    """Build the script for the WiFi Shield-Bot and link it with the stand-in."""
    result, out = build(tmp_path, script, defines)
    assert result.returncode == 0, result.stderr
    sketch = next(out.glob("ESP8266ShieldBot/*/*.ino"))
    obj, program = tmp_path / "sketch.o", tmp_path / "robot"
    compile_or_fail(["-x", "c++", "-include", "Arduino.h", "-c", str(sketch), "-o", str(obj)])
    compile_or_fail([str(obj), *stand_in, "-lmosquitto", "-o", str(program)])
    return program


def follower(tmp_path, stand_in, port, **defines):
    return robot_program(tmp_path, stand_in, FOLLOWER,
                         {"WIFI_SSID": "test", "MQTT_HOST": "127.0.0.1", "MQTT_PORT": port,
                          **defines})


def until(condition, seconds=6.0, what="condition"):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.01)
    pytest.fail(f"{what}: not reached in {seconds} s")


class Robot:
    """The linked sketch running as a process; Serial (stdout) and the stand-in's
    notes (stderr) are collected while it runs."""

    def __init__(self, program, folder, env=None):
        self.stop_file = folder / "stop"
        self.pin_log = folder / "pins.log"
        full_env = dict(os.environ, COLC_HOST_RUN_MS="25000", COLC_HOST_STOP_FILE=str(self.stop_file),
                        COLC_HOST_PIN_LOG=str(self.pin_log), ASAN_OPTIONS="detect_leaks=0",
                        **(env or {}))
        self.out, self.err = [], []
        self.process = subprocess.Popen([str(program)], stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, env=full_env)
        self.readers = [threading.Thread(target=self._read, args=(pipe, lines), daemon=True)
                        for pipe, lines in ((self.process.stdout, self.out),
                                            (self.process.stderr, self.err))]
        for reader in self.readers:
            reader.start()

    @staticmethod
    def _read(pipe, lines):
        for raw in pipe:
            lines.append(raw.decode("utf-8", "replace").rstrip("\r\n"))

    def said(self, fragment):
        """How many Serial lines contain fragment."""
        return sum(fragment in line for line in list(self.out))

    def stop(self):
        """Stop the robot at the end of a loop; fails unless it exits cleanly."""
        self.stop_file.touch()
        try:
            code = self.process.wait(10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
            pytest.fail("the robot did not stop within 10 s")
        for reader in self.readers:
            reader.join(5)
        assert code == 0, "\n".join(self.err[-40:])

    def kill(self):
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()

    def frames(self):
        """(left, right) pulse widths in microseconds of every servo frame, in order."""
        rise, pulses = {}, {LEFT_SERVO: [], RIGHT_SERVO: []}
        for line in self.pin_log.read_text().splitlines():
            t_ms, pin, level = line.split()
            pin = int(pin)
            if pin not in pulses:
                continue
            if level == "1":
                rise[pin] = float(t_ms)
            elif pin in rise:
                pulses[pin].append(round((float(t_ms) - rise.pop(pin)) * 1000))
        return list(zip(pulses[LEFT_SERVO], pulses[RIGHT_SERVO]))

    def rises(self, pin):
        """The times (ms on the sketch's clock) the pin went HIGH."""
        return [float(t) for t, p, level in (line.split() for line in
                                             self.pin_log.read_text().splitlines())
                if int(p) == pin and level == "1"]


@pytest.fixture
def robots():
    started = []

    def start(program, folder, env=None):
        started.append(Robot(program, folder, env))
        return started[-1]

    yield start
    for robot in started:
        robot.kill()


class Fleet:
    """A paho-mqtt 2.x client: publishes commands, records robot/status."""

    def __init__(self, port):
        self.received = []
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        ready = threading.Event()
        self.client.on_subscribe = lambda *args: ready.set()
        self.client.on_message = lambda c, u, m: self.received.append(m.payload)
        self.client.connect("127.0.0.1", port)
        self.client.loop_start()
        self.client.subscribe("robot/status")
        if not ready.wait(5):
            pytest.fail("the test's own MQTT client could not subscribe")

    def publish(self, payload, topic="robot/cmd"):
        self.client.publish(topic, payload).wait_for_publish(2)

    def count(self, payload):
        return list(self.received).count(payload)

    def wait_for(self, payload, count=1, seconds=6.0):
        until(lambda: self.count(payload) >= count, seconds, f"{count} x {payload!r}")

    def handshake(self):
        """Ping until the robot answers: it is connected and its subscriptions are
        in place; then let every stray ping be answered and forget the answers."""
        deadline = time.monotonic() + 8
        while self.count(b"pong") == 0:
            if time.monotonic() > deadline:
                pytest.fail("the robot never answered Ping")
            self.publish(b"Ping")
            until_or_none(lambda: self.count(b"pong") > 0, 0.3)
        time.sleep(0.3)
        self.received.clear()

    def close(self):
        self.client.disconnect()
        self.client.loop_stop()


def until_or_none(condition, seconds):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and not condition():
        time.sleep(0.01)


@pytest.fixture
def fleets():
    opened = []

    def open_fleet(port):
        opened.append(Fleet(port))
        return opened[-1]

    yield open_fleet
    for fleet in opened:
        fleet.close()


def turns(frames):
    """Lengths of the runs of full-speed clockwise frames (a right pivot); every
    other frame must be a stop frame."""
    runs, current = [], 0
    for frame in frames:
        if frame == (FAST_CW, FAST_CW):
            current += 1
            continue
        assert frame == (STOP, STOP), f"unexpected servo frame {frame}"
        if current:
            runs.append(current)
        current = 0
    return runs + ([current] if current else [])


# ----- building ---------------------------------------------------------------------

def test_building_without_mqtt_host_fails_naming_the_parameter(tmp_path):
    result, out = build(tmp_path, FOLLOWER, {"WIFI_SSID": "test"})
    assert result.returncode == 1
    assert re.search(r"ESP8266ShieldBot\.xml:\d+: error\[E0505\]: robot kind "
                     r"'ESP8266ShieldBot' needs "
                     r"the parameter 'MQTT_HOST': build with -D MQTT_HOST=VALUE", result.stderr)
    assert "WIFI_SSID" not in result.stderr
    assert not out.exists()
    result, out = build(tmp_path, FOLLOWER, {"MQTT_HOST": "127.0.0.1"})
    assert result.returncode == 1 and "needs the parameter 'WIFI_SSID'" in result.stderr


def test_the_shipped_robot_files_hold_no_address_and_no_secret():
    kind = ET.parse(KIND_FILE).getroot()
    parameters = {p.get("name"): p for p in kind.iter("parameter")}
    assert set(parameters) == {"WIFI_SSID", "WIFI_PASSWORD", "MQTT_HOST", "MQTT_PORT",
                               "MQTT_CLIENT_ID", "MQTT_USERNAME", "MQTT_PASSWORD"}
    for name in ("WIFI_SSID", "MQTT_HOST"):
        assert parameters[name].get("required") == "true" and parameters[name].get("default") is None
    for name in ("WIFI_PASSWORD", "MQTT_USERNAME", "MQTT_PASSWORD"):
        assert parameters[name].get("default") is None
    assert parameters["MQTT_PORT"].get("type") == "int"
    configuration = ET.parse(SHIPPED_ROBOTS / "ShieldBotWiFi1.xml").getroot()
    assert not {a.get("name") for a in configuration.iter("assign")} & set(parameters)


# ----- messaging ------------------------------------------------------------------------

def test_follower_turns_right_on_command_and_reports_done(tmp_path, broker, stand_in, robots,
                                                          fleets):
    program = follower(tmp_path, stand_in, broker.port, WIFI_PASSWORD="wifi-for-tests",
                       MQTT_CLIENT_ID="follower-7", MQTT_USERNAME="robot",
                       MQTT_PASSWORD="broker-for-tests")
    fleet = fleets(broker.port)
    robot = robots(program, tmp_path, {"COLC_HOST_WIFI_SSID": "test",
                                       "COLC_HOST_WIFI_PASSWORD": "wifi-for-tests",
                                       "COLC_HOST_WIFI_JOIN_MS": "3000"})
    # setup() published ten messages before the WiFi was up: the newest ones were
    # kept, and sent in order once connected
    fleet.wait_for(b"hello 10")
    assert fleet.received == [f"hello {n}".encode() for n in range(11 - QUEUE_LIMIT, 11)]
    fleet.handshake()
    fleet.publish(b"TurnRight")
    fleet.wait_for(b"done")
    fleet.publish(b"TurnRight", topic="fleet/all")        # under the fleet/# subscription
    fleet.wait_for(b"done", 2)
    fleet.publish(b"TurnRight", topic="elsewhere/cmd")    # not subscribed: never arrives
    time.sleep(0.5)
    robot.stop()
    assert fleet.received == [b"done", b"done"]   # robot/cmd subscribed twice, one message each
    assert robot.said("turned right") == 2
    assert turns(robot.frames()) == [TURN_RIGHT_90, TURN_RIGHT_90]
    assert robot.out[:2] == [
        "colc: MQTT: waiting for the WiFi network test (status 7)",
        (f"colc: MQTT: connected to 127.0.0.1:{broker.port} as follower-7, subscribed to 2 "
         f"topics, sending {QUEUE_LIMIT} kept messages")]
    assert re.search(r"New client connected from \S+ as follower-7 \(p\d, c1, k15, u'robot'\)",
                     broker.log.read_text())


def test_broker_restart_mid_run_reconnects_and_subscribes_again(tmp_path, broker, stand_in,
                                                                robots, fleets):
    robot = robots(follower(tmp_path, stand_in, broker.port), tmp_path)
    fleet = fleets(broker.port)
    fleet.handshake()
    fleet.publish(b"TurnRight")
    fleet.wait_for(b"done")
    broker.restart()
    until(lambda: robot.said("colc: MQTT: connected to") == 2, 10, "reconnected")
    fleet = fleets(broker.port)
    fleet.handshake()                  # answers only if robot/cmd was subscribed again
    fleet.publish(b"TurnRight", topic="fleet/after-restart")
    fleet.wait_for(b"done")
    robot.stop()
    lost = [line for line in robot.out if "lost the broker" in line]
    assert len(lost) == 1 and re.fullmatch(
        rf"colc: MQTT: lost the broker 127\.0\.0\.1:{broker.port} \(state -3\); "
        r"retrying in 1\.[01] s", lost[0])
    assert robot.said("subscribed to 2 topics") == 2
    assert turns(robot.frames()) == [TURN_RIGHT_90, TURN_RIGHT_90]


def test_malformed_oversized_and_unexpected_payloads(tmp_path, broker, stand_in, robots, fleets):
    # what the EV3 robots make of these (Python's decode with "replace"); the
    # script answers "replaced" to "\ufffd\ufffd go", and so must this robot
    assert b"\xff\xfe go".decode("utf-8", "replace") == "\ufffd\ufffd go"
    assert b"\xe0\x80 go".decode("utf-8", "replace") == "\ufffd\ufffd go"
    assert b"\xf0\x9f\x98 go".decode("utf-8", "replace") == "\ufffd go"
    robot = robots(follower(tmp_path, stand_in, broker.port), tmp_path)
    fleet = fleets(broker.port)
    fleet.handshake()
    for payload in (b"\xff\xfe go", b"\xe0\x80 go", b"\xf0\x9f\x98 go",   # not UTF-8
                    b"TurnRight\x00", b"TurnRight\xff",                   # a command, and more
                    b"",                                                  # empty: the text ""
                    b"a" * PAYLOAD_LIMIT,                                 # at the limit
                    b"a" * (PAYLOAD_LIMIT + 1),                           # over it: not cut
                    b"a" * 100000):                                       # over the packet buffer
        fleet.publish(payload)
    fleet.publish(b"TurnRight", topic="elsewhere/cmd")
    fleet.publish(b"TurnRight")
    fleet.wait_for(b"done")
    time.sleep(0.5)
    robot.stop()
    assert Counter(fleet.received) == {b"replaced": 2, b"empty": 1, b"long": 1, b"done": 1}
    ignored = [line for line in robot.out if "ignored a message" in line]
    assert ignored == [(f"colc: MQTT: ignored a message of {PAYLOAD_LIMIT + 1} bytes on "
                        f"robot/cmd (limit {PAYLOAD_LIMIT}), and will ignore such messages "
                        "silently")]
    assert turns(robot.frames()) == [TURN_RIGHT_90]


def test_received_message_takes_one_copy_and_a_full_queue_drops_the_oldest(
        tmp_path, broker, stand_in, robots, fleets):
    robot = robots(follower(tmp_path, stand_in, broker.port), tmp_path)
    fleet = fleets(broker.port)
    fleet.handshake()
    for payload in (b"x", b"x", b"Report"):
        fleet.publish(payload)
    fleet.wait_for(b"queue x=2")
    for n in range(1, 13):
        fleet.publish(f"m{n}".encode())
    fleet.publish(b"Report")
    until(lambda: len(fleet.received) == 2, what="the second report")
    robot.stop()
    # the queue holds the newest QUEUE_LIMIT messages: m6..m12 and the Report itself
    kept = " ".join(f"m{n}" for n in range(12 - QUEUE_LIMIT + 2, 13))
    assert fleet.received == [b"queue x=2", f"queue {kept} x=0".encode()]


def test_unreachable_broker_is_retried_with_backoff_while_the_robot_keeps_running(
        tmp_path, broker, stand_in, robots, fleets):
    port = broker.port
    broker.stop()
    robot = robots(follower(tmp_path, stand_in, port), tmp_path)
    at_most = re.compile(r"retrying in 3[0-3]\.\d s")     # 30 s, up to 10 % longer
    until(lambda: sum(bool(at_most.search(line)) for line in list(robot.out)) >= 2, 10,
          "backoff at its maximum")
    broker.start()
    until(lambda: robot.said("colc: MQTT: connected to") == 1, 10, "connected once the broker is up")
    fleet = fleets(port)
    fleet.handshake()
    robot.stop()
    # 1, 2, 4, 8, 16, 30, 30 ... s, each up to 10 % longer at random (said to 0.1 s)
    waits = [int(m.group(1)) * 1000 + int(m.group(2)) * 100 for line in robot.out
             if (m := re.search(r"cannot reach the broker 127\.0\.0\.1:\d+ \(state -2\); "
                                r"retrying in (\d+)\.(\d) s", line))]
    bases = [1000, 2000, 4000, 8000, 16000] + [30000] * (len(waits) - 5)
    assert len(waits) >= 7
    for wait, base in zip(waits, bases):
        assert base <= wait <= base * 1.1
    assert any(wait > base for wait, base in zip(waits, bases))    # the random part
    attempts = [int(m.group(1)) for line in robot.err
                if (m := re.search(r"t=(\d+) ms PubSubClient\.connect", line))]
    assert len(attempts) == len(waits) + 1
    for gap, wait in zip((b - a for a, b in pairwise(attempts)), waits):
        assert wait <= gap < wait + 300     # one attempt per interval, and on time
    # the loop never stalled: a servo frame every 20 ms, connection attempts or not
    rises = robot.rises(LEFT_SERVO)
    assert rises[-1] - rises[0] > sum(waits)
    assert max(b - a for a, b in pairwise(rises)) < 500


# ----- driving ------------------------------------------------------------------------

def test_without_messaging_it_needs_no_parameters_and_drives_like_a_shield_bot(
        tmp_path, stand_in, robots):
    result, _ = build(tmp_path / "check", WHISKERS, {})
    assert result.returncode == 0, result.stderr
    assert "metamethod 'Seeing' is not implemented by robot kind 'ESP8266ShieldBot'" \
        in result.stderr
    program = robot_program(tmp_path, stand_in, WHISKERS, {})
    assert "MqttLink" not in next((tmp_path / "build").glob("*/*/*.ino")).read_text()
    (tmp_path / "free").mkdir()
    free = robots(program, tmp_path / "free")
    time.sleep(0.3)
    free.stop()
    frames = free.frames()
    assert len(frames) > 50 and set(frames) == {(FAST_CW, FAST_CCW)}    # forward
    (tmp_path / "pressed").mkdir()
    pressed = robots(program, tmp_path / "pressed", {"COLC_HOST_LOW_PINS": str(LEFT_WHISKER)})
    time.sleep(0.3)
    pressed.stop()
    back, pivot = [(FAST_CCW, FAST_CW)] * 10, [(FAST_CW, FAST_CW)] * 11   # 200 ms, 210 ms
    frames = pressed.frames()
    cycles = len(frames) // 21                 # the robot stops between two loops
    assert cycles > 2 and frames == (back + pivot) * cycles
