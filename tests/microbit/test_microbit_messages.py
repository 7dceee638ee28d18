"""Messages from the micro:bit's real firmware in QEMU through the real `colc
bridge` to a real mosquitto: the program (the .hex `colc flash` writes) speaks the
Shield-Bot's line protocol on its UART, which QEMU puts on a pseudo-terminal for
the bridge. QEMU runs in real time here (no -icount): the bridge answers a poll
within the program's 50 ms on the host's clock.

examples/Messages.commonlang does not fit a micro:bit v1: its Coordinator and its
Follower need some 10 and 12 KB to load, which `colc build` refuses with the
figures; the ping-pong here is the messaging four in a program that fits."""

from __future__ import annotations

import re
import subprocess
import sys
import time

import paho.mqtt.client as mqtt
import pytest
from colc_testing import colc_command, run_colc
from microbit_testing import EXAMPLES, HAVE_QEMU, TESTS, with_the_microbit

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
def test_messages_on_the_microbit_is_refused_for_its_size(microbit_env, tmp_path, script):
    path = messages(tmp_path) if script == "Follower" else with_the_microbit("Messages",
                                                                             tmp_path)
    done = run_colc("build", path, "-o", tmp_path / "out", "-D", "MQTT_HOST=broker.local",
                    "--target", "Maqueen1", env=microbit_env)
    assert done.returncode == 1
    assert re.search(rf"{script}Maqueen1\.py: error\[E0808\]: "
                     rf"the program needs about \d{{4,5}} bytes "
                     r"of RAM to load", done.stderr), done.stderr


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


def test_pong_answers_through_the_bridge_and_mosquitto(microbit_env, tmp_path):
    (tmp_path / "Pong.commonlang").write_text(PONG)
    image = tmp_path / "pong.hex"
    done = run_colc("flash", tmp_path / "Pong.commonlang", "--target", "Maqueen1",
                    "--drive", image, cwd=tmp_path, env=microbit_env)
    assert done.returncode == 0, done.stderr
    broker = Broker(tmp_path).start()
    qemu = subprocess.Popen(["qemu-system-arm", "-M", "microbit", "-device",
                             f"loader,file={image}", "-nographic", "-serial", "pty",
                             "-monitor", "none"], stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    bridge = None
    answers = []
    try:
        said = qemu.stdout.readline()
        pty = re.search(r"(/dev/pts/\d+)", said)
        assert pty, said
        bridge = subprocess.Popen([colc_command(), "bridge", "--port", pty.group(1),
                                   "--broker", f"mqtt://127.0.0.1:{broker.port}",
                                   "--duration", "40"],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        client.on_message = lambda c, u, message: answers.append(message.payload.decode())
        client.connect("127.0.0.1", broker.port)
        client.subscribe("pong/answer")
        client.loop_start()
        # a ping a second until two pongs came back (one sent before the board
        # subscribed is lost, as MQTT loses it)
        deadline = time.monotonic() + 40
        while len(answers) < 2 and time.monotonic() < deadline:
            client.publish("pong/ask", "ping")
            time.sleep(1.0)
        client.loop_stop()
        client.disconnect()
    finally:
        if bridge is not None:
            bridge.terminate()
            output = bridge.communicate(timeout=10)[0]
        qemu.kill()
        qemu.wait()
        broker.stop()
    # counted on the board: each ping taken once, its answer published once
    assert answers[:2] == ["pong 1", "pong 2"], (answers, output)
    assert "Traceback" not in output
