"""`colc fleet monitor`: a Uno's firmware in simavr on a pseudo-terminal (its USB
cable), reached through the bridge the monitor runs for it, an SSH robot's console
over a real sshd, and the traffic on a real mosquitto, side by side."""

from __future__ import annotations

import signal
import subprocess
import threading
import time

import paho.mqtt.client as mqtt
import pytest
from colc_testing import ROOT, colc_command, run_cache

from commonlang.platforms.arduino import compile_sketch
from commonlang.driver import CompileOptions, build

MESSAGES = ROOT / "examples" / "Messages.commonlang"


class Output:
    """A process's stdout and stderr, read line by line as the process writes them
    (the monitor flushes each line), so that a test can wait for one."""

    def __init__(self, process):
        self.process = process
        self.lines, self.errors = [], []
        self.readers = [threading.Thread(target=self._read, args=(pipe, into), daemon=True)
                        for pipe, into in ((process.stdout, self.lines),
                                           (process.stderr, self.errors))]
        for reader in self.readers:
            reader.start()

    @staticmethod
    def _read(pipe, into):
        for line in pipe:
            into.append(line.rstrip("\n"))

    def wait_until(self, condition, seconds=15.0):
        deadline = time.monotonic() + seconds
        while not condition() and time.monotonic() < deadline:
            time.sleep(0.01)

    def communicate(self, timeout):
        """(stdout, stderr) once the process has ended, as Popen.communicate gives."""
        self.process.wait(timeout)
        for reader in self.readers:
            reader.join(timeout)
        return ("".join(f"{line}\n" for line in self.lines),
                "".join(f"{line}\n" for line in self.errors))


@pytest.fixture(scope="module")
def follower_elf(tmp_path_factory):
    out = tmp_path_factory.mktemp("follower")
    result = build(MESSAGES, out, CompileOptions(only="ShieldBot1"))
    sketch = out / result.outputs[0].path
    return compile_sketch(sketch.parent, cache_dir=run_cache(tmp_path_factory) / "colc").elf


def test_monitor_shows_consoles_and_traffic_and_bridges_the_uno(
        tmp_path, broker, ssh_host, uart_pty_harness, follower_elf):
    board = subprocess.Popen([str(uart_pty_harness), str(follower_elf), "30000",
                              str(tmp_path / "pins.log")], stdout=subprocess.PIPE, text=True)
    pty = next(line.split()[1] for line in board.stdout if line.startswith("pty "))
    fleet = tmp_path / "fleet.toml"
    fleet.write_text(f"""\
[fleet]
script = "{MESSAGES}"

[broker]
url = "mqtt://127.0.0.1:{broker.port}"

[[robot]]
name = "uno"
target = "Follower/ShieldBot1"
port = "{pty}"

[[robot]]
name = "brick"
target = "Coordinator/EV3_1"
host = "ev3-a.test"
user = "{ssh_host.user}"
console = "echo hello from the brick; sleep 1; echo still here"
""")
    monitor = subprocess.Popen([colc_command(), "fleet", "monitor", str(fleet), "--seconds",
                                "30"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    output = Output(monitor)
    answers = []
    client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
    client.on_message = lambda c, u, m: answers.append(m.payload)
    client.connect("127.0.0.1", broker.port)
    client.subscribe("fleet/coordinator")
    client.loop_start()
    try:
        deadline = time.monotonic() + 12
        while b"done" not in answers and time.monotonic() < deadline:
            client.publish("fleet/follower", "go")      # until the Uno, bridged, answers
            output.wait_until(lambda: b"done" in answers, seconds=1.0)
        # the monitor shows the answer, and the brick's console has ended
        output.wait_until(lambda: {"mqtt  | fleet/coordinator done",
                                   "brick | [ssh] ended (exit status 0)"} <= set(output.lines))
        monitor.send_signal(signal.SIGINT)  # Ctrl-C: it closes everything and ends
        out, err = output.communicate(timeout=30)
    finally:
        client.loop_stop()
        client.disconnect()
        board.kill()
        board.wait()
        if monitor.poll() is None:
            monitor.kill()
    assert monitor.returncode == 0, err
    assert b"done" in answers, out
    lines = out.splitlines()
    # columns: the source, padded to the widest name, then a bar
    assert f"mqtt  | [watching every topic on mqtt://127.0.0.1:{broker.port}]" in lines
    assert "mqtt  | fleet/follower go" in lines
    assert "mqtt  | fleet/coordinator done" in lines           # the Uno answered
    assert any(line.startswith(f"uno   | [bridge] serial port {pty} open") for line in lines)
    assert any(line.startswith(f"uno   | [bridge] connected to 127.0.0.1:{broker.port}")
               for line in lines), out
    assert "brick | hello from the brick" in lines
    assert "brick | still here" in lines
    assert "brick | [ssh] ended (exit status 0)" in lines
    assert "Traceback" not in err


def test_serial_robots_need_a_broker(tmp_path):
    fleet = tmp_path / "fleet.toml"
    fleet.write_text(f"""\
[[robot]]
name = "uno"
script = "{MESSAGES}"
target = "Follower/ShieldBot1"
port = "/dev/ttyACM7"
""")
    result = subprocess.run([colc_command(), "fleet", "monitor", str(fleet), "--seconds", "1"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 1
    assert f"{fleet}:1:1: error[E0905]: the serial robots need a broker for their bridges" \
        in result.stderr


@pytest.mark.parametrize("password, shown", [
    ("right-one", "mqtt  | fleet/coordinator hello"),
    ("wrong-one", "mqtt  | [the broker refused the connection: not authorized]")])
def test_the_monitor_logs_in_with_the_credentials_the_environment_holds(
        tmp_path, password, shown):
    from mqtt_broker import Broker

    (tmp_path / "broker").mkdir()
    broker = Broker(tmp_path / "broker", users={"fleet": "right-one"}).start()
    fleet = tmp_path / "fleet.toml"
    fleet.write_text(f"""\
[broker]
url = "mqtt://127.0.0.1:{broker.port}"
username_env = "TEST_MQTT_USER"
password_env = "TEST_MQTT_PASSWORD"

[[robot]]
name = "brick"
script = "{MESSAGES}"
target = "Coordinator/EV3_1"
host = "nowhere.invalid"
console = "true"
""")
    env = dict(__import__("os").environ, TEST_MQTT_USER="fleet", TEST_MQTT_PASSWORD=password)
    monitor = subprocess.Popen([colc_command(), "fleet", "monitor", str(fleet), "--seconds",
                                "4"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, env=env)
    output = Output(monitor)
    try:
        # logged in and watching (its subscription in place), or refused and said so
        output.wait_until(lambda: broker.subscriptions("#") or any(
            "[the broker refused the connection" in line for line in output.lines))
        client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        client.username_pw_set("fleet", "right-one")
        client.connect("127.0.0.1", broker.port)
        client.publish("fleet/coordinator", "hello")
        client.loop(0.5)
        client.disconnect()
        out, err = output.communicate(timeout=30)
    finally:
        if monitor.poll() is None:
            monitor.kill()
        broker.stop()
    assert monitor.returncode == 0, err
    assert shown in out.splitlines(), out
    assert password not in out + err
