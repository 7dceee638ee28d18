"""An Arduino robot without network hardware (the Uno Shield-Bot) in a fleet: its
firmware in simavr (avr_harness.c in lockstep mode), and on the other end of its
virtual serial line the real `colc bridge` logic (messaging/bridge.py), whose MQTT
client is the fleet's network (paho_standin.module_for) instead of a socket.

The harness stops at every step boundary (SYNC) and after every intact poll line
(POLL) until the coordinator answers. Every line the board ends is handed to the
bridge at the cycle its newline left the UART, so its `sub` and `pub` lines reach
the broker when they would from a USB cable; a poll is answered by the bridge
then and there, with everything that reached the bridge from the broker by then.
"""

from __future__ import annotations

import os
import random
import select
import subprocess
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.platform import paho_standin
from commonlang.platform.bridge import Bridge, BrokerAddress
from commonlang.platform.drive_model import PULSE_HOLD_MS, servo_speed
from commonlang.platform.errors import firmware_error
from commonlang.platform.runner_member import stop_child
from commonlang.platform.simulator import Delivery, FleetMember
from commonlang.platform.trace import Event, string_literal
from commonlang.platforms.arduino.simavr.firmware_run import (
    _MIN_SPEED,
    build_firmware,
    prepare,
    run_events,
)
from commonlang.platforms.arduino.simavr.harness import _parse, harness_command

if TYPE_CHECKING:
    from commonlang.platform.simulator import Delivery, Traffic

VIRTUAL_BROKER = BrokerAddress("colc-sim-broker", 1883)
STARTUP_S = 60.0        # a first run builds the core and the harness


class VirtualSerial:
    """The bridge's end of the board's serial line."""

    def __init__(self) -> None:
        self.from_board = bytearray()
        self.to_board = bytearray()
        self.held = False          # while the bridge only serves its broker side

    def read(self, size: int = 4096) -> bytes:
        if self.held:
            return b""
        data = bytes(self.from_board[:size])
        del self.from_board[:size]
        return data

    def write(self, data: bytes) -> int:
        self.to_board += data
        return len(data)

    def close(self) -> None:
        pass

    def take(self) -> bytes:
        data = bytes(self.to_board)
        self.to_board.clear()
        return data


class BridgeNetwork:
    """The network under the bridge's paho stand-in: traffic at the board's time."""

    def __init__(self) -> None:
        self.now_ms = 0.0
        self.traffic: list[tuple[float, str, tuple[object, ...]]] = []
        self.pending: list[Delivery] = []      # by time

    def send(self, op: str, *args: object) -> None:
        self.traffic.append((self.now_ms, op, args))

    def due(self) -> list[tuple[str, ...]]:
        due = [d for d in self.pending if d.t_ms <= self.now_ms]
        self.pending = [d for d in self.pending if d.t_ms > self.now_ms]
        return [(d.kind, d.topic, d.payload) if d.kind == "message" else (d.kind,)
                for d in due]


class _ServoWatch:
    """One servo wheel's pulses as they come, for the arena."""

    def __init__(self, side, wheel) -> None:
        self.side, self.wheel = side, wheel
        self.rise = None
        self.last_end = None
        self.speed = 0.0

    def hold_until(self, t_ms):
        """The stop, if no pulse came within PULSE_HOLD_MS of the last one by t_ms."""
        if self.speed and self.rise is None and self.last_end is not None and \
                t_ms > self.last_end + PULSE_HOLD_MS:
            self.speed = 0.0
            return [(self.last_end + PULSE_HOLD_MS, self.side, 0.0)]
        return []


class ArduinoFleetMember(FleetMember):
    def __init__(self, output, robot, inputs, duration_ms, lockstep) -> None:
        self.output, self.robot, self.inputs = output, robot, inputs
        self.duration_ms, self.lockstep = duration_ms, lockstep
        self.process: subprocess.Popen[bytes] | None = None
        self.lines: list[str] = []         # the harness's output, for avr._parse at the end
        self.bridge_events: list[Event] = []
        self._buffer = b""
        self._sensed: list[str] = []       # schedule lines for the next GO (the arena)
        self._wheel_lines = 0      # lines wheels() has looked at
        self._synced_ms = 0.0

    def start(self) -> None:
        self.board = prepare(self.output, self.robot, self.inputs, self.duration_ms)
        self._folder = tempfile.TemporaryDirectory(prefix="colc-fleet-")
        firmware = build_firmware(self.output, self.board, self._folder.name)
        exe = harness_command()
        step_cycles = round(self.lockstep.step_ms * self.board.cycles_per_ms)
        self.network = BridgeNetwork()
        self.serial = VirtualSerial()
        state = random.getstate()
        # the bridge numbers its epochs and messages from random starts: the seed's
        random.seed(f"{self.lockstep.seed}/{self.lockstep.client}/bridge")
        # what the board takes, as `colc bridge --topic-limit --payload-limit` is told
        limits = {c.name: c.value for c in self.output.program.constants
                  if c.name in ("MQTT_TOPIC_LIMIT", "MQTT_PAYLOAD_LIMIT")
                  and isinstance(c.value, int)}
        try:
            self.bridge = Bridge(f"simavr:{self.lockstep.client}", VIRTUAL_BROKER,
                                 show=self._bridge_said,
                                 topic_limit=limits.get("MQTT_TOPIC_LIMIT", 31),
                                 payload_limit=limits.get("MQTT_PAYLOAD_LIMIT", 32),
                                 open_serial=lambda name, baud: self.serial,
                                 clock=lambda: self.network.now_ms / 1000.0,
                                 mqtt_module=paho_standin.module_for(self.network))
        finally:
            random.setstate(state)
        # the child's stderr outlives start(): finish() reads and closes it
        self._stderr = open(Path(self._folder.name) / "stderr.txt", "w+b")  # noqa: SIM115
        profile = self.board.profile
        self.process = subprocess.Popen(
            [str(exe), str(firmware.elf), profile.mcu, str(profile.clock_hz),
             str(self.board.end_cycle), str(step_cycles)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._stderr)
        schedule = "".join(f"{c} {p} {b} {level}\n"
                           for c, p, b, level in sorted(self.board.schedule))
        self._command(schedule + "GO\n")
        self._deadline = time.monotonic() + STARTUP_S + \
            self.duration_ms / 1000.0 / _MIN_SPEED

    def _bridge_said(self, text) -> None:
        if text.startswith("colc bridge: "):
            self.bridge_events.append(Event(self.network.now_ms, "net", "bridge",
                                            string_literal(text[len("colc bridge: "):])))

    def _command(self, text) -> None:
        assert self.process is not None and self.process.stdin is not None    # (started)
        try:
            self.process.stdin.write(text.encode())
            self.process.stdin.flush()
        except BrokenPipeError:           # it ended: run_step reads why
            pass

    def run_step(self) -> tuple[Traffic, float | None]:
        while True:
            line = self._read_line()
            if line is None:
                return self._traffic(), self.duration_ms
            parts = line.split()
            if parts[:1] == [b"U"] and len(parts) == 3:
                self.lines.append(line)
                self.serial.from_board.append(int(parts[2]))
                if int(parts[2]) == 10:
                    self._to_bridge(int(parts[1]))
            elif parts[:1] == [b"POLL"]:
                self._command("R " + self.serial.take().hex().upper() + "\n")
            elif parts[:1] == [b"SYNC"]:
                self._synced_ms = int(parts[1]) / self.board.cycles_per_ms
                return self._traffic(), None
            else:
                self.lines.append(line)
                if parts[:1] == [b"END"] and len(parts) == 3:
                    return self._traffic(), int(parts[1]) / self.board.cycles_per_ms

    def _to_bridge(self, cycle) -> None:
        """A line ended at `cycle`: the bridge first takes in what reached it from the
        broker by then, as a bridge that loops all the time would have, then reads it."""
        self.network.now_ms = cycle / self.board.cycles_per_ms
        self.serial.held = True
        self.bridge.step(0)
        self.serial.held = False
        self.bridge.step(0)

    def _traffic(self):
        traffic, self.network.traffic = self.network.traffic, []
        return traffic

    def go(self, deliveries: Sequence[Delivery]) -> None:
        self.network.pending.extend(deliveries)
        self.network.pending.sort(key=lambda d: d.t_ms)
        lines, self._sensed = "".join(self._sensed), []
        self._command(lines + "GO\n")

    def sense(self, changes) -> None:
        for t_ms, sim_input, value in changes:
            port, bit = self.board.pins.port_bit(sim_input.pin, self.robot.kind_file)
            # active low: true drives the pin LOW, as in arduino.prepare
            level = int(bool(value) != sim_input.active_low)
            self._sensed.append(f"{round(t_ms * self.board.cycles_per_ms)} {port} {bit} "
                                f"{level}\n")

    def wheels(self):
        """The servo wheels' speed changes in the lines since the last call: a pulse
        sets its speed when it ends, PULSE_HOLD_MS without one stops the wheel."""
        if not hasattr(self, "_servos"):
            self._servos = {}
            for side, wheel in self.robot.wheels.items():
                port, bit = self.board.pins.port_bit(wheel.pin, self.robot.kind_file)
                self._servos[f"{port}{bit}".encode()] = _ServoWatch(side, wheel)
        changes = []
        new, self._wheel_lines = self.lines[self._wheel_lines:], len(self.lines)
        for line in new:
            parts = line.split()
            if parts[:1] != [b"P"] or len(parts) != 4 or parts[2] not in self._servos:
                continue
            watch = self._servos[parts[2]]
            t_ms = int(parts[1]) / self.board.cycles_per_ms
            if parts[3] == b"1":
                changes += watch.hold_until(t_ms)
                watch.rise = t_ms
            elif watch.rise is not None:
                speed = servo_speed((t_ms - watch.rise) * 1000.0, watch.wheel,
                                    self.robot.servo_full_rpm, self.robot.wheel_diameter_mm)
                if speed != watch.speed:
                    changes.append((watch.rise, watch.side, speed))
                    watch.speed = speed
                watch.rise, watch.last_end = None, t_ms
        for watch in self._servos.values():
            changes += watch.hold_until(self._synced_ms)
        return sorted(changes, key=lambda change: change[0])

    def finish(self):
        self.stop()
        self._stderr.seek(0)
        stderr = self._stderr.read().decode("utf-8", "replace")
        self._stderr.close()
        self._folder.cleanup()
        text = b"\n".join(self.lines).decode("utf-8", "replace")
        run = _parse(text, stderr)
        if not any(line.startswith(b"END ") for line in self.lines):
            raise firmware_error(f"simavr could not run {Path(self.output.path).name} in "
                                 f"the fleet", notes=stderr.strip().splitlines()[-4:], code="E0713")
        events, speeds = run_events(self.output, self.robot, self.board, run)
        return events[:-1] + self.bridge_events + events[-1:], speeds

    def stop(self) -> None:
        stop_child(self.process)

    def _read_line(self):
        while b"\n" not in self._buffer:
            left = self._deadline - time.monotonic()
            ready = select.select([self.process.stdout], [], [], left)[0] if left > 0 else []
            if not ready:
                self.process.kill()
                raise firmware_error(f"simavr did not finish {self.duration_ms / 1000:g} s "
                                     f"of simulated time for {self.lockstep.client} in time",
                                     code="E0713")
            chunk = os.read(self.process.stdout.fileno(), 1 << 16)
            if not chunk:
                return None
            self._buffer += chunk
        line, self._buffer = self._buffer.split(b"\n", 1)
        return line
