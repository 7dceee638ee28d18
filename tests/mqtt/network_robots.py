"""The three messaging runtimes, started against a broker port and watched through
their console, for tests/mqtt/test_network_faults.py and bench/bench_mqtt_network.py.

- `ev3`: fixtures/NetworkProbe.commonlang built for EV3_1 and run by ev3_runner.py
  (python-ev3dev2 on a fake sysfs, paho-mqtt) as a process; the broker comes from
  its environment.
- `esp`: the same script built for ShieldBotWiFi1 and compiled with the host g++
  against the stand-in in host_esp/ (address and undefined-behaviour sanitizers
  on), as a process; the broker's port and the login are built in, so each
  (port, login) is one build, made once.
- `bridge`: a `colc bridge` Bridge stepping in a thread of this process with no
  board (its serial port does not exist): the test gives it the topics a board
  would have asked for and reads what it keeps for the board (`inbox`).
  `start_bridge_command` starts the real `colc bridge` command instead.

`start()` returns a handle whose `lines` are the console lines, each with the
time.monotonic() it arrived; `probe(fleet)` checks end to end that the runtime
is connected and subscribed (a "Ping" answered, or seen by the bridge).
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import paho.mqtt.client as mqtt
from host_esp_sources import LIBRARIES, SOURCES
from mqtt_broker import free_port

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
PROBE = HERE / "fixtures" / "NetworkProbe.commonlang"
EV3_RUNNER = HERE / "ev3_runner.py"
HOST_ESP = HERE / "host_esp"
CONNECTED = r"connected to 127\.0\.0\.1:\d+"
CXX = ["g++", "-std=gnu++17", "-g", "-O1", "-Wall", "-Wextra", "-Werror",
       "-fsanitize=address,undefined", "-fno-sanitize-recover=all", f"-I{HOST_ESP}"]
ROBOT_TOPICS = ("probe/cmd", "probe/burst")


def lasting_port() -> int:
    """A free loopback port outside the kernel's ephemeral range: a runtime keeps it
    for many proxies one after the other (the Shield-Bot's is built into its
    sketch), and no outgoing connection can take it in between."""
    import random
    import socket

    try:
        low, high = map(int, Path("/proc/sys/net/ipv4/ip_local_port_range").read_text().split())
    except (OSError, ValueError):
        low, high = 32768, 60999
    candidates = [p for p in range(20000, 32000) if not low <= p <= high] or \
        [p for p in range(1024, 65536) if not low <= p <= high]
    for port in random.sample(candidates, min(200, len(candidates))):
        with socket.socket() as sock:
            try:
                sock.bind(("127.0.0.1", port))
            except OSError:
                continue
            return port
    return free_port()


def colc_command():
    exe = shutil.which("colc")
    if exe is None:
        raise RuntimeError("the colc command is not installed (pip install .)")
    return exe


class Watched:
    """Console lines with their arrival times, and waiting for them."""

    def __init__(self):
        self.lines = []           # (time.monotonic(), text)
        self.started_at = time.monotonic()

    def add(self, text):
        self.lines.append((time.monotonic(), text))

    def texts(self, pattern=None):
        return [text for _, text in list(self.lines)
                if pattern is None or re.search(pattern, text)]

    def count(self, pattern):
        return len(self.texts(pattern))

    def wait_for(self, pattern, count=1, seconds=10.0):
        """The arrival time of the count-th line matching pattern, or None."""
        deadline = time.monotonic() + seconds
        while True:
            times = [t for t, text in list(self.lines) if re.search(pattern, text)]
            if len(times) >= count:
                return times[count - 1]
            if time.monotonic() > deadline:
                return None
            time.sleep(0.005)

    def tail(self, n=30):
        return "\n".join(self.texts()[-n:])


class Process(Watched):
    """A runtime as a process; stdout and stderr are both its console."""

    def __init__(self, args, folder, env=None, stop_signal=None):
        super().__init__()
        folder.mkdir(parents=True, exist_ok=True)
        self.stop_file = folder / "stop"
        self.stop_signal = stop_signal
        self.process = subprocess.Popen([str(a) for a in args], stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, env=dict(os.environ, **(env or {})))
        self.readers = [threading.Thread(target=self._read, args=(pipe,), daemon=True)
                        for pipe in (self.process.stdout, self.process.stderr)]
        for reader in self.readers:
            reader.start()

    def _read(self, pipe):
        for raw in pipe:
            self.add(raw.decode("utf-8", "replace").rstrip("\r\n"))

    def alive(self):
        return self.process.poll() is None

    def stop(self, seconds=10):
        """Stop it the way its user would (stop file, or Ctrl-C); its exit status."""
        if self.stop_signal is not None:
            self.process.send_signal(self.stop_signal)
        else:
            self.stop_file.touch()
        try:
            code = self.process.wait(seconds)
        except subprocess.TimeoutExpired:
            self.process.kill()
            code = self.process.wait()
        for reader in self.readers:
            reader.join(5)
        return code

    def kill(self):
        if self.alive():
            self.process.kill()
            self.process.wait()


class Ev3Runtime:
    name, queue_limit = "ev3", 32

    def __init__(self, folder: Path, python_path: str | None = None):
        from commonlang.driver import CompileOptions, compile_file

        folder.mkdir(parents=True, exist_ok=True)
        result = compile_file(PROBE, CompileOptions(only="EV3_1"))
        self.program = folder / "NetworkProbe.py"
        self.program.write_text(result.outputs[0].text)
        self.python_path = python_path      # e.g. a folder holding paho-mqtt 1.x
        self.proxy_port = lasting_port()

    def start(self, port, folder, username="", password=""):
        env = {"COLC_MQTT_HOST": "127.0.0.1", "COLC_MQTT_PORT": str(port),
               "COLC_MQTT_USERNAME": username, "COLC_MQTT_PASSWORD": password}
        if self.python_path:
            env["PYTHONPATH"] = os.pathsep.join([self.python_path,
                                                 os.environ.get("PYTHONPATH", "")])
        folder.mkdir(parents=True, exist_ok=True)
        robot = Process([sys.executable, "-u", EV3_RUNNER, self.program, folder, "--seconds", "600",
                         "--stop-file", folder / "stop"], folder, env)
        robot.probe = lambda fleet, seconds=8: fleet.ping(seconds)
        return robot


class EspRuntime:
    name, queue_limit = "esp", 8

    def __init__(self, folder: Path):
        self.folder = folder
        self.folder.mkdir(parents=True, exist_ok=True)
        self.builds = {}
        self.stand_in = None
        self.proxy_port = lasting_port()

    def _compile(self, args):
        result = subprocess.run(CXX + [str(a) for a in args], capture_output=True, text=True,
                                timeout=180, check=False)
        if result.returncode != 0:
            raise RuntimeError(f"g++ failed:\n{result.stderr[-4000:]}")

    def program(self, port, username="", password=""):
        """The probe built for this broker port and login (built once)."""
        key = (port, username, password)
        if key in self.builds:
            return self.builds[key]
        if self.stand_in is None:
            objects = []
            for source in SOURCES:
                objects.append(self.folder / f"{source}.o")
                self._compile(["-c", HOST_ESP / source, "-o", objects[-1]])
            self.stand_in = objects
        out = self.folder / f"build{len(self.builds)}"
        args = [colc_command(), "build", PROBE, "-o", out, "-D", "WIFI_SSID=test",
                "-D", "MQTT_HOST=127.0.0.1", "-D", f"MQTT_PORT={port}"]
        if username:
            args += ["-D", f"MQTT_USERNAME={username}", "-D", f"MQTT_PASSWORD={password}"]
        result = subprocess.run([str(a) for a in args], capture_output=True, text=True,
                                timeout=120, check=False)
        if result.returncode != 0:
            raise RuntimeError(f"colc build failed:\n{result.stderr}")
        sketch = next(out.glob("ESP8266ShieldBot/*/*.ino"))
        self._compile(["-x", "c++", "-include", "Arduino.h", "-c", sketch, "-o", out / "sketch.o"])
        self._compile([out / "sketch.o", *self.stand_in, *LIBRARIES, "-o", out / "robot"])
        self.builds[key] = out / "robot"
        return self.builds[key]

    def start(self, port, folder, username="", password=""):
        program = self.program(port, username, password)
        folder.mkdir(parents=True, exist_ok=True)
        env = {"COLC_HOST_RUN_MS": "600000", "COLC_HOST_STOP_FILE": str(folder / "stop"),
               "COLC_HOST_REAL_TIME": "1", "ASAN_OPTIONS": "detect_leaks=0"}
        robot = Process([program], folder, env)
        robot.probe = lambda fleet, seconds=8: fleet.ping(seconds)
        return robot


class BridgeInProcess(Watched):
    """A Bridge with no board, stepping in a thread: `topics` are what a board asked
    for, `kept` what it published while the broker was away."""

    def __init__(self, port, folder, username="", password="", topics=ROBOT_TOPICS, kept=()):
        from commonlang.messaging.bridge import Bridge, BrokerAddress

        super().__init__()

        def no_board(name, baud):
            raise OSError("no board in this test")

        self.bridge = Bridge(str(folder / "no-board"),
                             BrokerAddress("127.0.0.1", port, username, password),
                             show=self.add, open_serial=no_board)
        self.bridge.topics = list(topics)
        self.bridge.outbox.extend(kept)
        self.running = True
        self.failure = None
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()
        self.probes = 0

    def _run(self):
        try:
            while self.running:
                self.bridge.step()
        except Exception as exc:          # a crash fails the test that reads it
            self.failure = exc
            self.add(f"bridge crashed: {exc!r}")
            raise

    def alive(self):
        return self.thread.is_alive()

    def probe(self, fleet, seconds=8):
        """Publish on probe/cmd until the bridge holds the message for the board."""
        self.probes += 1
        payload = f"Ping {self.probes}"
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            fleet.publish("probe/cmd", payload)
            for _ in range(30):
                if ("probe/cmd", payload) in list(self.bridge.inbox):
                    self.bridge.inbox.remove(("probe/cmd", payload))
                    return True
                time.sleep(0.01)
        return False

    def stop(self, seconds=10):
        self.running = False
        self.thread.join(seconds)
        self.bridge.close()
        return 0 if self.failure is None else 1

    def kill(self):
        if self.running:
            self.stop()


class BridgeRuntime:
    name, queue_limit = "bridge", 32

    def __init__(self):
        self.proxy_port = lasting_port()

    def start(self, port, folder, username="", password="", **options):
        folder.mkdir(parents=True, exist_ok=True)
        return BridgeInProcess(port, folder, username, password, **options)


def start_bridge_command(port, folder, seconds, username="", password=""):
    """The real `colc bridge` command, with no board, for `seconds`."""
    login = f"{username}:{password}@" if username else ""
    folder.mkdir(parents=True, exist_ok=True)
    return Process([colc_command(), "bridge", "--port", folder / "no-board", "--broker",
                    f"mqtt://{login}127.0.0.1:{port}", "--duration", seconds], folder,
                   stop_signal=signal.SIGINT)


class Fleet:
    """The rest of the fleet: a paho-mqtt 2.x client straight on the broker."""

    def __init__(self, port, topics=("probe/status", "probe/hello", "probe/out")):
        self.messages = []          # (topic, payload text)
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        self.client.reconnect_delay_set(0.2, 1)       # back soon after a broker restart
        ready = threading.Event()
        self.client.on_connect = lambda client, *args: client.subscribe(
            [(topic, 0) for topic in topics])
        self.client.on_subscribe = lambda *args: ready.set()
        self.client.on_message = lambda c, u, m: self.messages.append(
            (m.topic, m.payload.decode("utf-8", "replace")))
        self.client.connect("127.0.0.1", port)
        self.client.loop_start()
        if not ready.wait(5):
            raise RuntimeError("the fleet's own MQTT client could not subscribe")

    def publish(self, topic, payload):
        self.client.publish(topic, payload).wait_for_publish(2)

    def received(self, topic):
        return [payload for t, payload in list(self.messages) if t == topic]

    def wait_for(self, topic, predicate, seconds=10.0):
        """The first payload on topic for which predicate holds, or None."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            for payload in self.received(topic):
                if predicate(payload):
                    return payload
            time.sleep(0.01)
        return None

    def ping(self, seconds=8):
        """Publish "Ping" until the robot answers "pong" (it is connected and
        subscribed); then forget the answers."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            before = self.received("probe/status").count("pong")
            self.publish("probe/cmd", "Ping")
            limit = time.monotonic() + 0.4
            while time.monotonic() < limit:
                if self.received("probe/status").count("pong") > before:
                    time.sleep(0.3)        # let the answers to earlier pings arrive
                    self.messages[:] = [m for m in self.messages if m != ("probe/status", "pong")]
                    return True
                time.sleep(0.01)
        return False

    def close(self):
        self.client.disconnect()
        self.client.loop_stop()


def runtimes(folder: Path, python_path: str | None = None):
    """Every runtime, by name."""
    return {"ev3": Ev3Runtime(folder / "ev3", python_path), "bridge": BridgeRuntime(),
            "esp": EspRuntime(folder / "esp")}
