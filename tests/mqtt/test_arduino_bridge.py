"""The Shield-Bot firmware (real avr-gcc + Arduino core) runs in simavr with its UART
on a pseudo-terminal; the real `colc bridge` relays it to a real mosquitto broker.

avr_uart_pty.c is the test's stand-in for the USB cable of a real board.
"""

from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

import paho.mqtt.client as mqtt
import pytest
import serial

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from colc_testing import colc_command, run_cache  # noqa: E402

from commonlang.platforms.arduino import compile_sketch  # noqa: E402
from commonlang.messaging.bridge import Bridge, BrokerAddress, escape, frame, unescape  # noqa: E402
from commonlang.driver import CompileOptions, build  # noqa: E402

MESSAGES = ROOT / "examples" / "Messages.commonlang"
POLL = re.compile(rb"@mqtt poll (\d+) (\d+) (\d+) \*[0-9A-F]{6}\n")


@pytest.fixture(scope="module")
def follower_elf(tmp_path_factory):
    out = tmp_path_factory.mktemp("follower")
    result = build(MESSAGES, out, CompileOptions(only="ShieldBot1"))
    sketch = out / result.outputs[0].path
    firmware = compile_sketch(sketch.parent, cache_dir=run_cache(tmp_path_factory) / "colc")
    return firmware.elf


class Board:
    """The firmware running in simavr; `pty` is its serial line."""

    def __init__(self, harness, elf, folder, run_ms=20000):
        self.pin_log = folder / "pins.log"
        self.process = subprocess.Popen([str(harness), str(elf), str(run_ms), str(self.pin_log)],
                                        stdout=subprocess.PIPE, text=True)
        for line in self.process.stdout:
            if line.startswith("pty "):
                self.pty = line.split()[1]
                break
        else:
            pytest.fail("the harness did not start")

    def pulses(self, pin, since_us=0):
        """Widths (us) of the high pulses on `pin` that started after since_us."""
        widths, rose = [], None
        for line in self.pin_log.read_text().splitlines():
            t, p, level = map(int, line.split())
            if p != pin:
                continue
            if level:
                rose = t
            elif rose is not None:
                if rose >= since_us:
                    widths.append(t - rose)
                rose = None
        return widths

    def now_us(self):
        lines = self.pin_log.read_text().splitlines()
        return int(lines[-1].split()[0]) if lines else 0

    def stop(self):
        self.process.kill()
        self.process.wait()


def near(widths, expected, tolerance=40):
    return [w for w in widths if abs(w - expected) <= tolerance]


class Listener:
    def __init__(self, port, topic):
        self.messages = []
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        self.client.on_message = lambda c, u, m: self.messages.append(m.payload)
        self.client.connect("127.0.0.1", port)
        self.client.subscribe(topic)
        self.client.loop_start()
        self.port = port

    def publish_until_answered(self, topic, payload, answer=b"done", seconds=15):
        start = len(self.messages)
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.client.publish(topic, payload)
            for _ in range(10):
                time.sleep(0.1)
                if answer in self.messages[start:]:
                    return
        pytest.fail(f"no '{answer.decode()}' after publishing {payload!r}")

    def close(self):
        self.client.loop_stop()
        self.client.disconnect()


def start_bridge(pty, port, seconds=40):
    return subprocess.Popen([colc_command(), "bridge", "--port", pty, "--broker",
                             f"mqtt://127.0.0.1:{port}", "--duration", str(seconds)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def test_firmware_receives_turn_right_through_the_bridge_and_its_servos_turn(
        harness, follower_elf, tmp_path, broker):
    board = Board(harness, follower_elf, tmp_path)
    bridge = start_bridge(board.pty, broker.port)
    listener = Listener(broker.port, "fleet/coordinator")
    try:
        before = board.now_us()
        listener.publish_until_answered("fleet/follower", "TurnRight")
        # TurnRight: both wheels at 1500 + 200 us (a pivot clockwise)
        assert len(near(board.pulses(13, before), 1700)) >= 10
        assert len(near(board.pulses(12, before), 1700)) >= 10
        assert not near(board.pulses(12, before), 1300)

        broker.restart()                 # mid-run: bridge and board must recover
        listener.close()
        listener = Listener(broker.port, "fleet/coordinator")
        before = board.now_us()
        listener.publish_until_answered("fleet/follower", "go", seconds=20)
        # go: forward, left wheel 1700 us and right wheel 1300 us
        assert len(near(board.pulses(13, before), 1700)) >= 10
        assert len(near(board.pulses(12, before), 1300)) >= 10
    finally:
        listener.close()
        bridge.terminate()
        output = bridge.communicate(timeout=10)[0]
        board.stop()
    assert "connected to 127.0.0.1" in output
    assert re.search(r"lost the broker 127\.0\.0\.1:\d+; retrying in 1\.[01] s", output)
    assert "Traceback" not in output


def test_board_protocol_escapes_limits_and_unexpected_topics(harness, follower_elf, tmp_path):
    """The test plays the bridge on the pty itself, to send what a bridge never would."""
    board = Board(harness, follower_elf, tmp_path)
    line = serial.serial_for_url(board.pty, baudrate=115200, timeout=0)
    received = everything = b""

    def read_for(seconds, until=None):
        """Collect what the board sends for `seconds`, or until `until` arrives
        (then waiting up to 20 s: simavr runs slower than the wall clock on a
        loaded machine)."""
        nonlocal received, everything
        deadline = time.monotonic() + (20 if until else seconds)
        while time.monotonic() < deadline:
            data = line.read(1000)
            received += data
            everything += data
            if until and until in received:
                return
            time.sleep(0.02)

    def answer(reply, then_expect=None):
        """Wait for the board's next poll and answer it like a bridge would; the
        poll's fields (epoch, last message taken, topics)."""
        nonlocal received, everything
        # answer at once, well within the board's 50 ms (MQTT_ANSWER_MS): a late
        # answer would be taken by the board's next poll, not this one
        deadline = time.monotonic() + 20
        while not POLL.search(received) and time.monotonic() < deadline:
            data = line.read(1000)
            received += data
            everything += data
            time.sleep(0.001)
        polls = POLL.findall(received)
        assert polls, received
        received = b""
        line.write(reply)
        if then_expect:
            read_for(0, until=then_expect)
            assert then_expect in received
        return tuple(map(int, polls[-1]))

    try:
        assert answer(frame("up 77"), then_expect=frame("sub fleet/follower")) == (0, 0, 1)
        too_long = frame("msg 3 fleet/follower " + "x" * 120)
        assert answer(too_long) == (77, 0, 1)               # over the board's line limit
        assert answer(frame("msg 4 other/topic go")) == (77, 0, 1)    # never subscribed
        assert answer(frame("msg 5 fleet/follower go\\q")) == (77, 4, 1)  # bad escape
        damaged = frame("msg 6 fleet/follower go").replace(b"go", b"Go")
        assert answer(b"noise before \xff" + frame("idle")) == (77, 5, 1)
        assert answer(damaged) == (77, 5, 1)
        assert answer(frame("idle")) == (77, 5, 1)          # the damaged one was not taken
        assert frame("pub fleet/coordinator done") not in everything
        before = board.now_us()
        # noise with a line start in it, then the line: the board starts over at '@'
        answer(b"@mq\x07" + frame("msg 6 fleet/follower go"),
               then_expect=frame("pub fleet/coordinator done"))
        assert len(near(board.pulses(12, before), 1300)) >= 10
        assert answer(frame("msg 6 fleet/follower go")) == (77, 6, 1)   # a repeat...
        assert answer(frame("idle")) == (77, 6, 1)
        assert answer(frame("up 78"), then_expect=frame("sub fleet/follower")) == (77, 6, 1)
        assert answer(frame("idle")) == (78, 0, 1)          # a fresh bridge: numbers anew
        assert everything.count(frame("pub fleet/coordinator done")) == 1  # no repeat obeyed
    finally:
        line.close()
        board.stop()


def test_bridge_without_its_serial_port_says_so_and_keeps_trying(tmp_path, broker):
    result = subprocess.run([colc_command(), "bridge", "--port", str(tmp_path / "ttyNone"),
                             "--broker", f"mqtt://127.0.0.1:{broker.port}", "--duration", "2.5"],
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == 0
    assert result.stdout.count(f"cannot open serial port {tmp_path / 'ttyNone'}") == 1
    assert "connected to 127.0.0.1" in result.stdout
    assert "Traceback" not in result.stdout + result.stderr


def test_bridge_with_an_unreachable_broker_keeps_the_board_informed(tmp_path):
    from mqtt_broker import free_port

    sent = []

    class FakeSerial:
        """Stand-in for the board's serial line: records what the bridge sends."""

        def __init__(self):
            self.inbox = frame("poll 0 0 1") + frame("sub a\\sb") + frame("pub x y")

        def read(self, n):
            data, self.inbox = self.inbox, b""
            return data

        def write(self, data):
            sent.append(data)

        def close(self):
            pass

    notes = []
    bridge = Bridge("fake", BrokerAddress("127.0.0.1", free_port()), show=notes.append,
                    open_serial=lambda name, baud: FakeSerial())
    for _ in range(20):
        bridge.step(0.01)
    assert frame("down") in sent and not any(b"@mqtt up" in s for s in sent)
    assert bridge.topics == ["a b"]
    assert any("unreachable" in n for n in notes)
    assert list(bridge.outbox) == [("x", "y")]      # kept for when the broker is back
    assert sum("unreachable" in n for n in notes) == 1


def test_bridge_drops_what_the_board_cannot_take():
    sent, notes = [], []

    class Message:
        def __init__(self, topic, payload):
            self.topic, self.payload = topic, payload

    bridge = Bridge("fake", BrokerAddress("127.0.0.1", 1), show=notes.append,
                    open_serial=lambda name, baud: None)
    bridge.serial = type("S", (), {"write": lambda self, d: sent.append(d)})()
    bridge.topics = ["fleet/#"]
    bridge.broker_up, bridge.fresh, bridge.epoch, bridge.next_seq = True, False, 9, 1
    bridge._on_message(None, None, Message("fleet/a", b"x" * 33))
    bridge._on_message(None, None, Message("fleet/a", b"\xff"))
    bridge._on_message(None, None, Message("other/a", b"go"))
    bridge._on_message(None, None, Message("fleet/a b", b"line\none \\ two"))
    assert sent == []                       # nothing until the board polls
    bridge._board_line(frame("poll 9 0 0")[:-1])
    bridge._board_line(frame("poll 9 1 0")[:-1])       # took message 1
    assert sent == [frame("msg 1 fleet/a\\sb line\\none \\\\ two"), frame("idle")]
    assert any("longer than the board takes" in n for n in notes)
    assert any("not UTF-8" in n for n in notes)


def test_escaping_round_trips():
    for text in ["plain", "a b", "back\\slash", "new\nline", "cr\r", "\\n literal", "a@b"]:
        assert unescape(escape(text, topic=True)) == text
        assert unescape(escape(text)) == text
    with pytest.raises(ValueError):
        unescape("bad\\q")
    with pytest.raises(ValueError):
        unescape("trailing\\")
