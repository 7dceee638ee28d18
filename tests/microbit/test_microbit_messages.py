"""Messages from the micro:bit's real firmware in QEMU through the real `colc
bridge` to a real mosquitto: the program (the .hex `colc flash` writes) speaks the
Shield-Bot's line protocol on its UART, which QEMU puts on a pseudo-terminal for
the bridge. QEMU runs in real time here (no -icount): the bridge answers a poll
within the program's 50 ms on the host's clock.

examples/Messages.commonlang runs on a micro:bit v1: its programs load in pieces
(colc_microbit/program_pieces.py; as one main.py its Coordinator and Follower
needed some 10 and 12 KB to compile, more than the heap has). The Follower here is
the .hex `colc flash` writes, answering a coordinator played by a paho client;
the ping-pong is the messaging four in the smallest program."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import threading
import time
import tty

import paho.mqtt.client as mqtt
import pytest
from colc_testing import colc_command, run_colc
from microbit_testing import EXAMPLES, HAVE_QEMU, TESTS, with_the_microbit

FIRMWARE = "/usr/share/firmware-microbit-micropython/firmware.hex"
sys.path.insert(0, str(TESTS / "mqtt"))
from mqtt_broker import Broker  # noqa: E402


@pytest.fixture(autouse=True)
def _need_qemu():
    # a missing emulator fails, as a missing avr-gcc does: a skip would hide a lost
    # install step
    if not HAVE_QEMU:
        pytest.fail("qemu-system-arm and firmware-microbit-micropython are not installed "
                    "(tests/install-toolchain.sh installs them)")

def messages(folder):
    """A copy of examples/Messages.commonlang whose Follower is the micro:bit."""
    text = (EXAMPLES / "Messages.commonlang").read_text()
    follower = "script Follower targets (ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1)"
    assert follower in text
    text = text.replace(follower, "script Follower targets (MicrobitMaqueen, Maqueen1)")
    path = folder / "Messages.commonlang"
    path.write_text(text)
    return path


@pytest.mark.parametrize("script", ["Coordinator", "Follower"])
def test_messages_builds_for_the_microbit(microbit_env, tmp_path, script):
    path = messages(tmp_path) if script == "Follower" else with_the_microbit("Messages",
                                                                             tmp_path)
    done = run_colc("build", path, "-o", tmp_path / "out", "-D", "MQTT_HOST=broker.local",
                    "--target", "Maqueen1", env=microbit_env)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "out" / "MicrobitMaqueen" / f"{script}Maqueen1.py").is_file()


PONG = """\
script Pong targets (MicrobitMaqueen, Maqueen1) {
    int pongs = 0;
    void setup() {
        StartConnection();
        Subscribe("pong/ask");
    }
    void loop() {
        StartConnection();
        if (ReceivedMessage("ping")) {
            pongs++;
            Publish("pong/answer", "pong " + pongs);
        }
        Delay(20);
    }
}
metamethodscollection {
    meta void StartConnection();
    meta void Subscribe(string topic);
    meta void Publish(string topic, string message);
    meta boolean ReceivedMessage(string message);
    meta void Delay(int time);
}
"""


class HalvedLines:
    """A serial line between the bridge and the board that hands each line the
    bridge writes to the board over in two halves, `gap_s` apart, as a USB serial
    adapter does whose latency timer ends a packet in the middle of a line (an
    FTDI's is 16 ms): the board reads half a line first. The other way is passed
    on as it comes. `path` is the end the bridge opens."""

    def __init__(self, board_pty: str, gap_s: float) -> None:
        self.master, self._slave = os.openpty()
        self.path = os.ttyname(self._slave)
        self.board = os.open(board_pty, os.O_RDWR | os.O_NOCTTY)
        tty.setraw(self.board)
        self.gap_s = gap_s
        for pump in (self._to_board, self._to_bridge):
            threading.Thread(target=pump, daemon=True).start()

    def _to_board(self) -> None:
        pending = b""
        try:                    # until close() takes the descriptors away
            while True:
                pending += os.read(self.master, 512)
                while b"\n" in pending:
                    line, pending = pending.split(b"\n", 1)
                    half = len(line) // 2
                    os.write(self.board, line[:half])
                    time.sleep(self.gap_s)
                    os.write(self.board, line[half:] + b"\n")
        except OSError:
            return

    def _to_bridge(self) -> None:
        try:
            while True:
                os.write(self.master, os.read(self.board, 512))
        except OSError:
            return

    def close(self) -> None:
        for fd in (self.master, self._slave, self.board):
            os.close(fd)


def run_on_the_bridge(image, folder, topics, talk, seconds=40, halved_s=None):
    """The .hex in QEMU (in real time, its UART on a pty) behind the real `colc
    bridge` and a real mosquitto; `talk(client, answers)` plays the rest of the
    fleet with a paho client subscribed to `topics` until it returns. With
    `halved_s`, the lines to the board arrive in halves that far apart
    (HalvedLines). (answers, the bridge's output)."""
    broker = Broker(folder).start()
    qemu = subprocess.Popen(["qemu-system-arm", "-M", "microbit", "-device",
                             f"loader,file={image}", "-nographic", "-serial", "pty",
                             "-monitor", "none"], stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    bridge, relay, output, answers = None, None, "", []
    try:
        said = qemu.stdout.readline()
        pty = re.search(r"(/dev/pts/\d+)", said)
        assert pty, said
        port = pty.group(1)
        if halved_s is not None:
            relay = HalvedLines(port, halved_s)
            port = relay.path
        bridge = subprocess.Popen([colc_command(), "bridge", "--port", port,
                                   "--broker", f"mqtt://127.0.0.1:{broker.port}",
                                   "--duration", f"{seconds}s"],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        client.on_message = lambda c, u, message: answers.append(message.payload.decode())
        client.connect("127.0.0.1", broker.port)
        for topic in topics:
            client.subscribe(topic)
        client.loop_start()
        talk(client, answers, time.monotonic() + seconds)
        client.loop_stop()
        client.disconnect()
    finally:
        if bridge is not None:
            bridge.terminate()
            output = bridge.communicate(timeout=10)[0]
        qemu.kill()
        qemu.wait()
        if relay is not None:
            relay.close()
        broker.stop()
    return answers, output


def until(client, answers, deadline, topic, message, count):
    """Publish the message until `count` answers came, again on each answer or after
    a second without one (one sent before the board subscribed is lost, as MQTT
    loses it)."""
    while len(answers) < count and time.monotonic() < deadline:
        client.publish(topic, message)
        before, again = len(answers), time.monotonic() + 1.0
        while len(answers) == before and time.monotonic() < again:
            time.sleep(0.01)


def test_pong_answers_through_the_bridge_and_mosquitto(microbit_env, tmp_path):
    (tmp_path / "Pong.commonlang").write_text(PONG)
    image = tmp_path / "pong.hex"
    done = run_colc("flash", tmp_path / "Pong.commonlang", "--target", "Maqueen1",
                    "--drive", image, cwd=tmp_path, env=microbit_env)
    assert done.returncode == 0, done.stderr
    answers, output = run_on_the_bridge(
        image, tmp_path, ["pong/answer"],
        lambda client, answers, deadline: until(client, answers, deadline, "pong/ask",
                                                "ping", 2))
    # counted on the board: each ping taken once, its answer published once
    assert answers[:2] == ["pong 1", "pong 2"], (answers, output)
    assert "Traceback" not in output


def test_a_line_that_reaches_the_board_in_two_halves_is_read_whole(microbit_env, tmp_path):
    # the board reads what its UART has: with every line to it cut in two, 20 ms
    # apart (well inside its 50 ms wait for an answer), the first half alone is no
    # line; a board that dropped it never heard "up" and never subscribed
    (tmp_path / "Pong.commonlang").write_text(PONG)
    image = tmp_path / "pong.hex"
    done = run_colc("flash", tmp_path / "Pong.commonlang", "--target", "Maqueen1",
                    "--drive", image, cwd=tmp_path, env=microbit_env)
    assert done.returncode == 0, done.stderr
    answers, output = run_on_the_bridge(
        image, tmp_path, ["pong/answer"],
        lambda client, answers, deadline: until(client, answers, deadline, "pong/ask",
                                                "ping", 2), seconds=20, halved_s=0.02)
    assert answers[:2] == ["pong 1", "pong 2"], (answers, output)
    assert "did not take" not in output, output


def test_the_messages_follower_obeys_through_the_bridge_and_mosquitto(microbit_env, tmp_path):
    script = messages(tmp_path)
    image = tmp_path / "follower.hex"
    done = run_colc("flash", script, "--target", "Maqueen1", "--drive", image, cwd=tmp_path,
                    env=microbit_env)
    assert done.returncode == 0, done.stderr

    counted = {}

    def coordinate(client, answers, deadline):
        until(client, answers, deadline, "fleet/follower", "go", 1)
        # after "go" it drove for 500 ms and said done (a second "go" may have been
        # on its way: it obeys that too); once it is quiet, the turn
        time.sleep(2.0)
        counted["before"] = len(answers)
        client.publish("fleet/follower", "TurnRight")
        while len(answers) == counted["before"] and time.monotonic() < deadline:
            time.sleep(0.1)

    answers, output = run_on_the_bridge(image, tmp_path, ["fleet/coordinator"], coordinate)
    assert counted["before"] >= 1 and len(answers) == counted["before"] + 1, (answers, output)
    assert set(answers) == {"done"}
    assert "Traceback" not in output



def test_flash_over_serial_copies_the_pieces_onto_running_micropython(microbit_env,
                                                                       tmp_path):
    # the firmware alone (nothing of colc's) in QEMU, its UART on a pty: `colc flash
    # --serial` copies the Follower (loaded in pieces) with microfs and starts it,
    # and it speaks the bridge's protocol on that line
    import serial

    script = messages(tmp_path)
    qemu = subprocess.Popen(["qemu-system-arm", "-M", "microbit", "-device",
                             f"loader,file={FIRMWARE}", "-nographic", "-serial", "pty",
                             "-monitor", "none"], stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        pty = re.search(r"(/dev/pts/\d+)", qemu.stdout.readline())
        assert pty
        done = run_colc("flash", script, "--target", "Maqueen1", "--serial", pty.group(1),
                        cwd=tmp_path, env=microbit_env, timeout=300)
        assert done.returncode == 0, done.stdout + done.stderr
        assert re.search(r"copied FollowerMaqueen1\.py \((\d+) files\) to the micro:bit",
                         done.stdout + done.stderr), done.stdout + done.stderr
        assert "colc_piece0.py" in done.stdout + done.stderr
        line = serial.Serial(pty.group(1), 115200, timeout=0.5)
        said, deadline = b"", time.monotonic() + 20
        while b"@mqtt poll" not in said and time.monotonic() < deadline:
            said += line.read(256)
        line.close()
    finally:
        qemu.kill()
        qemu.wait()
    assert b"@mqtt poll" in said and b"Error" not in said, said[-400:]
