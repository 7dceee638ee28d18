"""`colc fleet monitor`: every robot's console and the broker's traffic, live, one
line each, prefixed with where it comes from.

    serial robots   the board's serial line, through the serial-MQTT bridge it
                    needs anyway (messaging/bridge.py): its own lines are its
                    console, the bridge's notes are marked [bridge]
    SSH robots      `ssh USER@HOST COMMAND`: the fleet file's `console` command,
                    else the deployed program itself, started as `colc flash
                    --run` starts it; its output is the console
    mqtt            one client subscribed to '#' on the fleet's broker: every
                    message any robot (or anyone else) publishes

Everything runs in this one process: the bridges and the MQTT client are stepped
in turn, the ssh consoles are read by one thread each (a pipe cannot be polled the
same way everywhere), and lines reach `show(source, text)` from this thread only.
"""

from __future__ import annotations

import queue
import subprocess
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING, Any

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.messaging.bridge import Bridge, BrokerAddress
from commonlang.messaging.line import escape
from commonlang.platform.errors import firmware_error

if TYPE_CHECKING:
    from commonlang.fleet.fleet_file import Credentials, Fleet, FleetRobot

STEP_S = 0.005
CONNECT_TIMEOUT_S = 10


@dataclass(frozen=True)
class SshConsole:
    """Where an SSH robot's console comes from."""

    robot: str
    argv: tuple[str, ...]


def ssh_console(robot: FleetRobot, program_name: str = "", default_user: str = "robot",
                default_remote_dir: str = "/home/robot") -> SshConsole:
    """The ssh command whose output is the robot's console."""
    from commonlang.platform.ssh.deploy import deploy_commands
    from commonlang.platform.toolchain import find_tools

    ssh = find_tools("ssh")["ssh"]
    user = robot.user or default_user
    command = robot.console
    if not command:
        if not program_name:
            raise firmware_error(f"robot '{robot.name}': no program to start and no "
                                 f"console command in the fleet file", code="E0902")
        plan = deploy_commands(program_name, robot.host, user,
                               robot.remote_dir or default_remote_dir, run=True)
        command = plan.remote_path
    else:
        deploy_commands("console", robot.host, user)      # the host and user are usable
    return SshConsole(robot.name, (ssh, "-o", "BatchMode=yes", "-o",
                                   f"ConnectTimeout={CONNECT_TIMEOUT_S}",
                                   f"{user}@{robot.host}", command))


class FleetMonitor:
    def __init__(self, fleet: Fleet, robots: Sequence[FleetRobot], credentials: Credentials,
                 show: Callable[[str, str], None], consoles: Iterable[SshConsole] = (),
                 mqtt_module: ModuleType | None = None) -> None:
        """`consoles`: SshConsole of the SSH robots; `show(source, text)` prints."""
        self.show = show
        self.lines: queue.Queue[tuple[str, str]] = queue.Queue()     # (source, text)
        self.bridges: list[Bridge] = []
        self.processes: list[tuple[str, subprocess.Popen[bytes]]] = []   # (robot, its ssh)
        self.client: Any = None     # a paho-mqtt Client, when there is a broker
        broker = fleet.broker
        address = BrokerAddress(broker.host, broker.port, credentials.username,
                                credentials.password, broker.tls, broker.ca_file,
                                broker.cert_file, broker.key_file,
                                broker.insecure) if broker else None
        serial = [robot for robot in robots if robot.serial]
        if serial and address is None:
            raise CompileError([Diagnostic(
                Severity.ERROR, "the serial robots need a broker for their bridges: add "
                "[broker] url = \"mqtt://HOST\" to the fleet file", fleet.file,
                serial[0].place.line, serial[0].place.col, serial[0].place.length, code="E0905")])
        for robot in serial:
            assert address is not None      # (refused above otherwise)
            self.bridges.append(Bridge(robot.port, address, baud=robot.baud,
                                       show=self._bridge_line(robot.name),
                                       mqtt_module=mqtt_module))
        if address is not None:
            self.client = _traffic_client(address, self._message, mqtt_module)
            self.client.on_note = lambda text: self.show("mqtt", text)
            self.address = address
        for console in consoles:
            self._start(console)

    # ----- sources ------------------------------------------------------------------

    def _bridge_line(self, name: str) -> Callable[[str], None]:
        def show(line: str) -> None:
            if line.startswith("robot: "):
                self.show(name, line[len("robot: "):])
            elif line.startswith("colc bridge: "):
                self.show(name, "[bridge] " + line[len("colc bridge: "):])
            else:
                self.show(name, line)
        return show

    def _message(self, topic: str, payload: bytes) -> None:
        text = payload.decode("utf-8", "replace")
        self.show("mqtt", f"{escape(topic, topic=True)} {escape(text)}")

    def _start(self, console: SshConsole) -> None:
        try:
            process = subprocess.Popen(list(console.argv), stdout=subprocess.PIPE,
                                       stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        except OSError as exc:
            self.show(console.robot, f"[ssh] cannot run {console.argv[0]}: {exc.strerror}")
            return
        self.processes.append((console.robot, process))

        def read() -> None:
            assert process.stdout is not None       # (stdout=PIPE)
            for raw in process.stdout:
                self.lines.put((console.robot, raw.decode("utf-8", "replace").rstrip("\r\n")))
            self.lines.put((console.robot, f"[ssh] ended (exit status {process.wait()})"))

        threading.Thread(target=read, daemon=True).start()

    # ----- running ------------------------------------------------------------------

    def step(self) -> None:
        for bridge in self.bridges:
            bridge.step(wait=0)
        if self.client is not None:
            try:
                self.client.loop(STEP_S)
            except (OSError, ValueError):
                time.sleep(STEP_S)
        else:
            time.sleep(STEP_S)
        while True:
            try:
                source, text = self.lines.get_nowait()
            except queue.Empty:
                break
            self.show(source, text)

    def run(self, seconds: float | None = None) -> None:
        """Show everything until `seconds` have passed (forever when None)."""
        if self.client is not None:
            self.show("mqtt", f"[watching every topic on "
                              f"mqtt://{self.address.host}:{self.address.port}]")
        end = None if seconds is None else time.monotonic() + seconds
        while end is None or time.monotonic() < end:
            self.step()

    def close(self) -> None:
        for bridge in self.bridges:
            bridge.close()
        for _, process in self.processes:
            if process.poll() is None:
                process.terminate()
                try:
                    process.wait(5)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()
        if self.client is not None:
            try:
                self.client.disconnect()
            except Exception:
                pass
        self.step_lines()

    def step_lines(self) -> None:
        """What the consoles said before they were stopped."""
        while True:
            try:
                source, text = self.lines.get(timeout=0.2)
            except queue.Empty:
                return
            self.show(source, text)


class _TrafficClient:
    """An MQTT client on '#' that keeps trying to connect, for the traffic column."""

    def __init__(self, address: BrokerAddress, on_message: Callable[[str, bytes], None],
                 mqtt: ModuleType) -> None:
        self.address, self.mqtt = address, mqtt
        try:
            self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        except AttributeError:
            self.client = mqtt.Client()
        if address.username:
            self.client.username_pw_set(address.username, address.password or None)
        from commonlang.messaging.broker_socket import tls_context

        context = tls_context(address)
        if context is not None:
            self.client.tls_set_context(context)
        self.client.on_connect = self._connected
        self.client.on_message = lambda client, userdata, message: on_message(
            message.topic, message.payload)
        self.retry_at = 0.0
        self.connected = False
        self.said_unreachable = self.said_refused = False
        self.on_note = lambda text: None

    def _connected(self, client: Any, userdata: object, flags: object, reason: Any,
                   *rest: object) -> None:
        if int(getattr(reason, "value", reason)) == 0:
            client.subscribe("#")
            self.said_refused = False
        elif not self.said_refused:          # paho tries again; say it once
            self.said_refused = True
            self.on_note(f"[the broker refused the connection: {str(reason).lower()}]")

    def loop(self, wait: float) -> None:
        now = time.monotonic()
        if not self.connected and now >= self.retry_at:
            try:
                self.client.connect(self.address.host, self.address.port, 30)
                self.connected = True
                self.said_unreachable = False
            except (OSError, ValueError) as exc:
                self.retry_at = now + 1.0
                if not self.said_unreachable:     # once until it works again
                    self.said_unreachable = True
                    self.on_note(f"[cannot reach mqtt://{self.address.host}:"
                                 f"{self.address.port} ({exc}); retrying every second]")
        if self.client.loop(wait) != 0:
            self.connected = False
            time.sleep(wait)

    def disconnect(self) -> None:
        self.client.disconnect()


def _traffic_client(address: BrokerAddress, on_message: Callable[[str, bytes], None],
                    mqtt_module: ModuleType | None = None) -> _TrafficClient:
    if mqtt_module is None:
        import paho.mqtt.client

        mqtt_module = paho.mqtt.client
    return _TrafficClient(address, on_message, mqtt_module)
