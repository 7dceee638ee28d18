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
from host_esp_sources import LIBRARIES, SOURCES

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
    for source in SOURCES:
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
    compile_or_fail([str(obj), *stand_in, *LIBRARIES, "-o", str(program)])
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

    def __init__(self, port, ca_file=None):
        self.received = []
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        if ca_file is not None:
            self.client.tls_set(ca_certs=str(ca_file))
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

    def open_fleet(port, ca_file=None):
        opened.append(Fleet(port, ca_file))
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
                               "MQTT_CLIENT_ID", "MQTT_USERNAME", "MQTT_PASSWORD", "MQTT_TLS",
                               "MQTT_CA_FILE", "MQTT_CERT_FILE", "MQTT_KEY_FILE",
                               "MQTT_TLS_INSECURE", "NTP_SERVER"}
    for name in ("WIFI_SSID", "MQTT_HOST"):
        assert parameters[name].get("required") == "true" and parameters[name].get("default") is None
    for name in ("WIFI_PASSWORD", "MQTT_USERNAME", "MQTT_PASSWORD", "MQTT_CA_FILE",
                 "MQTT_CERT_FILE", "MQTT_KEY_FILE"):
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


# ----- TLS -------------------------------------------------------------------------------
# A TLS mosquitto on loopback with a certificate authority the test makes with openssl;
# the sketch's BearSSL::WiFiClientSecure is the stand-in's (OpenSSL for the handshake,
# libmosquitto's TLS for the connection). The robot connects by name (localhost):
# BearSSL checks a certificate's DNS names, never an address.

class TlsWorld:
    """Authorities (trusted, stranger), and brokers: TLS with a certificate the
    trusted authority signed for localhost, TLS for another host name, plain, TLS
    wanting a client certificate, and TLS with a self-signed certificate."""

    def __init__(self, folder):
        from mqtt_broker import Broker, make_authority, make_certificate

        self.pki = folder / "pki"
        self.trusted = make_authority(self.pki, "trusted")
        self.stranger = make_authority(self.pki, "stranger")
        server = make_certificate(self.pki, self.trusted, "server", "IP:127.0.0.1,DNS:localhost")
        elsewhere = make_certificate(self.pki, self.trusted, "elsewhere", "DNS:elsewhere.example")
        self.robot_cert, self.robot_key = make_certificate(self.pki, self.trusted, "robot",
                                                           "DNS:robot.example")
        # a broker's certificate signed by its own key, as test brokers have
        subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
                        "self-signed.key", "-out", "self-signed.crt", "-days", "2", "-subj",
                        "/CN=localhost", "-addext", "subjectAltName=IP:127.0.0.1,DNS:localhost"],
                       cwd=self.pki, check=True, capture_output=True)
        self.self_signed = self.pki / "self-signed.crt"
        os.chmod(self.self_signed.with_suffix(".key"), 0o644)
        self.brokers = {}
        for name, tls, client_ca in (("tls", server, None), ("elsewhere", elsewhere, None),
                                     ("plain", None, None), ("mutual", server, self.trusted),
                                     ("self-signed", (self.self_signed,
                                                      self.self_signed.with_suffix(".key")),
                                      None)):
            (folder / name).mkdir()
            self.brokers[name] = Broker(folder / name, tls=tls, client_ca=client_ca).start()

    def port(self, name):
        return self.brokers[name].port

    def stop(self):
        for broker in self.brokers.values():
            broker.stop()


@pytest.fixture
def tls_world(tmp_path):
    world = TlsWorld(tmp_path / "world")
    yield world
    world.stop()


def tls_follower(folder, stand_in, host, **defines):
    folder.mkdir()
    return robot_program(folder, stand_in, FOLLOWER,
                         {"WIFI_SSID": "test", "MQTT_HOST": host, **defines})


def said_until(robot, pattern, seconds=8.0):
    """The first Serial line matching pattern, waited for."""
    found = []

    def seen():
        found[:] = [line for line in list(robot.out) if re.search(pattern, line)]
        return bool(found)

    until(seen, seconds, f"a line matching {pattern!r} (said: {list(robot.out)[-5:]})")
    return found[0]


def test_tls_with_the_trusted_authority_connects_publishes_and_receives(
        tmp_path, tls_world, stand_in, robots, fleets):
    port = tls_world.port("tls")
    program = tls_follower(tmp_path / "good", stand_in, f"mqtts://localhost:{port}",
                           MQTT_CA_FILE=tls_world.trusted)
    fleet = fleets(port, tls_world.trusted)
    robot = robots(program, tmp_path / "good")
    fleet.wait_for(b"hello 10")                  # kept while connecting, sent over TLS
    fleet.handshake()
    fleet.publish(b"TurnRight")
    fleet.wait_for(b"done")
    robot.stop()
    assert turns(robot.frames()) == [TURN_RIGHT_90]
    assert robot.said(f"colc: MQTT: connected to localhost:{port} (TLS) as colc-robot, "
                      "subscribed to 2 topics") == 1
    assert not any("retrying" in line for line in robot.out)
    # the broker did TLS with it: mosquitto logs a plain client on a TLS port otherwise
    assert "New client connected" in tls_world.brokers["tls"].log.read_text()
    assert any('configTime("pool.ntp.org")' in line for line in robot.err)


def test_tls_names_a_stranger_authority_another_host_name_and_a_plain_port(
        tmp_path, tls_world, stand_in, robots):
    cases = [
        ("stranger", f"mqtts://localhost:{tls_world.port('tls')}", tls_world.stranger,
         rf"the certificate of the broker localhost:{tls_world.port('tls')} is not trusted "
         r"\(BearSSL error 62: Chain could not be linked to a trust anchor\.; MQTT_CA_FILE "
         r"names the authority that signed it\); retrying in 1\.[01] s"),
        ("name", f"mqtts://localhost:{tls_world.port('elsewhere')}", tls_world.trusted,
         rf"the certificate of the broker localhost:{tls_world.port('elsewhere')} is not for "
         r"that host name \(BearSSL error 56: Expected server name was not found in the "
         r"chain\.\); retrying in 1\.[01] s"),
        ("to-plain", f"mqtts://localhost:{tls_world.port('plain')}", tls_world.trusted,
         rf"the broker localhost:{tls_world.port('plain')} did not answer the TLS handshake: "
         r"is it a plain MQTT port \(mqtt://, usually 1883\)\?; retrying in 1\.[01] s"),
        ("to-tls", f"mqtt://localhost:{tls_world.port('tls')}", "",
         rf"the broker localhost:{tls_world.port('tls')} closed the connection without "
         r"answering: is it a TLS port \(mqtts://, usually 8883\)\? \(state -4\); "
         r"retrying in 1\.[01] s"),
    ]
    for name, host, ca_file, pattern in cases:
        program = tls_follower(tmp_path / name, stand_in, host, MQTT_CA_FILE=ca_file)
        robot = robots(program, tmp_path / name)
        said_until(robot, pattern)
        # and it goes on trying, with the usual backoff, saying the same again
        said_until(robot, pattern.replace(r"1\.[01] s", r"2\.[01] s"))
        robot.stop()
        assert not any("connected to" in line for line in robot.out), name


def test_tls_broker_given_by_address_has_its_chain_checked_not_its_name(
        tmp_path, tls_world, stand_in, robots):
    # BearSSL matches DNS names only: given an address, the robot checks no name
    # (a certificate for elsewhere.example passes), but still the authority
    port = tls_world.port("elsewhere")
    good = robots(tls_follower(tmp_path / "address", stand_in, f"mqtts://127.0.0.1:{port}",
                               MQTT_CA_FILE=tls_world.trusted), tmp_path / "address")
    said_until(good, rf"connected to 127\.0\.0\.1:{port} \(TLS\)")
    good.stop()
    stranger = robots(tls_follower(tmp_path / "stranger", stand_in, f"mqtts://127.0.0.1:{port}",
                                   MQTT_CA_FILE=tls_world.stranger), tmp_path / "stranger")
    said_until(stranger, r"is not trusted \(BearSSL error 62")
    stranger.stop()


def test_tls_client_certificate_is_shown_when_the_broker_wants_one(
        tmp_path, tls_world, stand_in, robots, fleets):
    port = tls_world.port("mutual")
    program = tls_follower(tmp_path / "with", stand_in, f"mqtts://localhost:{port}",
                           MQTT_CA_FILE=tls_world.trusted, MQTT_CERT_FILE=tls_world.robot_cert,
                           MQTT_KEY_FILE=tls_world.robot_key)
    # the key's text is in the sketch (the board has no file system), never in colc's output
    key_line = tls_world.robot_key.read_text().splitlines()[1]
    sketch = next((tmp_path / "with" / "build").glob("*/*/*.ino")).read_text()
    assert key_line in sketch
    robot = robots(program, tmp_path / "with")
    said_until(robot, rf"connected to localhost:{port} \(TLS\)")
    robot.stop()
    without = robots(tls_follower(tmp_path / "without", stand_in, f"mqtts://localhost:{port}",
                                  MQTT_CA_FILE=tls_world.trusted), tmp_path / "without")
    said_until(without, rf"the broker localhost:{port} refused the TLS handshake \(alert \d+: "
                        r"SSL received fatal alert - [^)]*\): does it want a client certificate")
    without.stop()


def test_tls_insecure_connects_to_a_self_signed_broker_and_says_once_it_checks_nothing(
        tmp_path, tls_world, stand_in, robots, fleets):
    port = tls_world.port("self-signed")
    robot = robots(tls_follower(tmp_path / "insecure", stand_in, f"mqtts://localhost:{port}",
                                MQTT_TLS_INSECURE="true"), tmp_path / "insecure")
    fleet = fleets(port, tls_world.self_signed)
    fleet.handshake()
    tls_world.brokers["self-signed"].restart()      # a second connection: still one note
    until(lambda: robot.said("colc: MQTT: connected to") == 2, 10, "reconnected")
    robot.stop()
    assert robot.said("colc: MQTT: TLS without checking the broker's certificate "
                      "(MQTT_TLS_INSECURE)") == 1
    assert not any("configTime" in line for line in robot.err)    # no dates to check
    # without the flag the same broker is a stranger
    checked = robots(tls_follower(tmp_path / "checked", stand_in, f"mqtts://localhost:{port}",
                                  MQTT_CA_FILE=tls_world.trusted), tmp_path / "checked")
    said_until(checked, r"is not trusted \(BearSSL error 62")
    checked.stop()


def test_tls_without_an_authority_says_so_and_never_connects(tmp_path, tls_world, stand_in,
                                                             robots):
    port = tls_world.port("tls")
    robot = robots(tls_follower(tmp_path / "none", stand_in, f"localhost:{port}",
                                MQTT_TLS="true"), tmp_path / "none")
    said_until(robot, r"TLS needs MQTT_CA_FILE \(the board has no authorities of its own\) "
                      r"or MQTT_TLS_INSECURE=true; not connecting")
    time.sleep(0.5)
    robot.stop()
    assert robot.said("TLS needs MQTT_CA_FILE") == 1
    assert not any("PubSubClient.connect" in line or "WiFiClientSecure.connect" in line
                   for line in robot.err)


def test_tls_files_are_checked_when_building_and_a_key_is_never_shown(tmp_path, tls_world):
    base = {"WIFI_SSID": "test", "MQTT_HOST": "mqtts://localhost"}
    result, out = build(tmp_path / "missing", FOLLOWER,
                        {**base, "MQTT_CA_FILE": tmp_path / "nowhere.pem"})
    assert result.returncode == 1 and not out.exists()
    assert re.search(r"WiFiFollower\.commonlang: error\[E0511\]: -D MQTT_CA_FILE=\S+nowhere\.pem: "
                     r"cannot read the file \(No such file or directory\)", result.stderr)
    # a key where a certificate belongs: located at its BEGIN line, never embedded
    result, out = build(tmp_path / "key-as-ca", FOLLOWER,
                        {**base, "MQTT_CA_FILE": tls_world.robot_key})
    assert result.returncode == 1 and not out.exists()
    assert re.search(r"robot\.key:1:1: error\[E0512\]: -D MQTT_CA_FILE=\S+: it holds a "
                     r"'PRIVATE KEY' block: only certificates go here", result.stderr)
    # a damaged key: its line is named, not shown
    damaged = tmp_path / "damaged.key"
    lines = tls_world.robot_key.read_text().splitlines()
    lines[3] = lines[3][:10] + "!" + lines[3][11:]
    damaged.write_text("\n".join(lines) + "\n")
    result, out = build(tmp_path / "damaged", FOLLOWER,
                        {**base, "MQTT_CA_FILE": tls_world.trusted,
                         "MQTT_CERT_FILE": tls_world.robot_cert, "MQTT_KEY_FILE": damaged})
    assert result.returncode == 1 and not out.exists()
    assert re.search(r"damaged\.key: error\[E0512\]: -D MQTT_KEY_FILE=\S+: line 4 of the "
                     r"'PRIVATE KEY' block is not base64", result.stderr)
    for line in lines[1:-1]:
        assert line[:20] not in result.stderr
    # a DER certificate
    der = tmp_path / "trusted.der"
    subprocess.run(["openssl", "x509", "-in", tls_world.trusted, "-outform", "der", "-out", der],
                   check=True)
    result, out = build(tmp_path / "der", FOLLOWER, {**base, "MQTT_CA_FILE": der})
    assert result.returncode == 1 and "error[E0512]" in result.stderr
    assert "it is not a PEM file" in result.stderr


def test_tls_waits_for_the_clock_before_checking_certificate_dates(tmp_path, tls_world,
                                                                   stand_in, robots):
    # COLC_HOST_NTP_MS: the stand-in's clock reads 1970 until 1.5 s after configTime()
    port = tls_world.port("tls")
    robot = robots(tls_follower(tmp_path / "ntp", stand_in, f"mqtts://localhost:{port}",
                                MQTT_CA_FILE=tls_world.trusted, NTP_SERVER="ntp.example.org"),
                   tmp_path / "ntp", {"COLC_HOST_NTP_MS": "1500"})
    said_until(robot, rf"connected to localhost:{port} \(TLS\)")
    robot.stop()
    assert robot.said("colc: MQTT: waiting for the clock (NTP from ntp.example.org) to check "
                      "the broker's certificate") == 1
    asked = [int(m.group(1)) for line in robot.err
             if (m := re.search(r'configTime\("ntp\.example\.org"\) at t=(\d+) ms', line))]
    attempts = [int(m.group(1)) for line in robot.err
                if (m := re.search(r"t=(\d+) ms WiFiClientSecure\.connect", line))]
    assert len(asked) == 1 and attempts
    assert attempts[0] >= asked[0] + 1500        # no handshake before the clock was set
    assert not any("retrying" in line for line in robot.out)   # waiting is not failing
    # meanwhile the loop ran: the servo frames went on every 20 ms
    rises = [t for t in robot.rises(LEFT_SERVO) if t < attempts[0]]
    assert len(rises) > 50 and max(b - a for a, b in pairwise(rises)) < 500
