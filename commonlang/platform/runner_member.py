"""A fleet member for robots whose program runs in a runner child process (SDK).

RunnerFleetMember drives a runner that speaks the lockstep protocol of
python_runner.py (a Python program on a virtual clock: the EV3's and the Raspberry
Pi plug-in's runners are two) step by step over its stdin and stdout, one child
process per robot. Records other than the lockstep's are kept and read at the end
exactly as a single run's are. A subclass says which module runs, what its spec is,
how its records become events, and how an arena's input changes reach it.
"""

from __future__ import annotations

import json
import os
import select
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from commonlang.platform.errors import firmware_error
from commonlang.platform.sim_robot import InputValue, SimInput, SimRobot
from commonlang.platform.simulator import (
    Delivery,
    FleetMember,
    Inputs,
    Lockstep,
    RunnerRecord,
    Speeds,
    Traffic,
    input_events,
)
from commonlang.platform.trace import Event

if TYPE_CHECKING:
    from commonlang.driver import Output

# what the program believes its broker is: nothing resolves it, the stand-in ignores it
VIRTUAL_BROKER_HOST = "colc-sim-broker"
# The virtual clock is far faster than this; a program slower than it is spinning
# without ever sleeping or touching a device (the clock cannot move then).
MIN_SPEED = 1.0
STARTUP_S = 30.0


class RunnerFleetMember(FleetMember):
    """A robot whose runner is `python -m RUNNER_MODULE`, spec on its first stdin line."""

    runner_module = ""
    what = "the program"            # for messages: 'the EV3 program'
    startup_s = STARTUP_S
    min_speed = MIN_SPEED
    _wheel_records: int             # (set by __init__)

    def runner_spec(self, program: Path) -> dict[str, Any]:
        """The spec the runner reads from its first stdin line (a JSON object)."""
        raise NotImplementedError

    def run_events(self, records: list[RunnerRecord], events: list[Event],
                   stderr: str) -> tuple[list[Event], Speeds]:
        """(events, speeds) of the run from the runner's records (as Simulator.run)."""
        raise NotImplementedError

    def wheel_change(self, record: RunnerRecord) -> tuple[float, str, float] | None:
        """(t_ms, side, mm_per_s) if a runner record changed a wheel's speed."""
        return None

    def input_change(self, t_ms: float, sim_input: SimInput, value: InputValue) -> object:
        """The runner's form of an arena's input change (a `go` line's third part)."""
        raise NotImplementedError

    def wheels(self) -> list[tuple[float, str, float]]:
        changes = [self.wheel_change(r) for r in self.records[self._wheel_records:]]
        self._wheel_records = len(self.records)
        return [change for change in changes if change is not None]

    def sense(self, changes: Sequence[tuple[float, SimInput, InputValue]]) -> None:
        self._sensed += [self.input_change(t, i, v) for t, i, v in changes]

    def __init__(self, output: Output, robot: SimRobot, inputs: Inputs, duration_ms: float,
                 lockstep: Lockstep) -> None:
        self.output, self.robot, self.inputs = output, robot, inputs
        self.duration_ms, self.lockstep = duration_ms, lockstep
        self.records: list[RunnerRecord] = []
        self.ended_at: float | None = None
        self.process: subprocess.Popen[bytes] | None = None
        self._buffer = b""
        self._deadline = 0.0
        self._wheel_records = 0       # records wheels() has looked at
        self._sensed: list[object] = []   # input changes for the next go

    def start(self) -> None:
        self._folder = tempfile.TemporaryDirectory(prefix="colc-fleet-")
        program = Path(self._folder.name) / Path(self.output.path).name
        program.write_text(self.output.text, encoding="utf-8")
        spec = self.runner_spec(program)
        spec["fleet"] = {"step_ms": self.lockstep.step_ms, "seed": self.lockstep.seed,
                         "client": self.lockstep.client}
        # the broker's address comes from the environment, as on a brick (docs/mqtt.md)
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", PYTHONHASHSEED="0",
                   COLC_MQTT_HOST=VIRTUAL_BROKER_HOST, COLC_MQTT_PORT="1883")
        # the child's stderr outlives start(): finish() reads and closes it
        self._stderr = open(Path(self._folder.name) / "stderr.txt", "w+b")  # noqa: SIM115
        self.process = process = subprocess.Popen(
            [sys.executable, "-m", self.runner_module], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, stderr=self._stderr, env=env)
        assert process.stdin is not None             # (stdin=PIPE)
        process.stdin.write(json.dumps(spec).encode() + b"\n")
        process.stdin.flush()
        self._deadline = time.monotonic() + self.startup_s + \
            self.duration_ms / 1000.0 / self.min_speed

    def run_step(self) -> tuple[Traffic, float | None]:
        traffic: Traffic = []
        while True:
            line = self._read_line()
            if line is None:
                self.ended_at = self.duration_ms      # no end record: finish() says why
                return traffic, self.ended_at
            if not line.startswith(b"["):
                continue
            record = json.loads(line)
            kind = record[0]
            if kind == "sync":
                return traffic, None
            if kind == "mqtt":
                traffic.append((record[1], record[2], tuple(record[3:])))
                continue
            self.records.append(record)
            if kind == "end":
                self.ended_at = record[1]
                return traffic, self.ended_at

    def go(self, deliveries: Sequence[Delivery]) -> None:
        command: list[list[object]] = []
        for delivery in deliveries:
            if delivery.kind == "message":
                command.append([delivery.t_ms, "message", delivery.topic, delivery.payload])
            else:
                command.append([delivery.t_ms, delivery.kind])
        line = ["go", command] + ([self._sensed] if self._sensed else [])
        self._sensed = []
        assert self.process is not None and self.process.stdin is not None   # (started)
        try:
            self.process.stdin.write(json.dumps(line).encode() + b"\n")
            self.process.stdin.flush()
        except BrokenPipeError:              # it died: run_step reads why
            pass

    def finish(self) -> tuple[list[Event], Speeds]:
        self.stop()
        self._stderr.seek(0)
        stderr = self._stderr.read().decode("utf-8", "replace")
        self._stderr.close()
        self._folder.cleanup()
        events = input_events(self.robot, self.inputs, self.duration_ms)
        return self.run_events(self.records, events, stderr)

    def stop(self) -> None:
        stop_child(self.process)

    def _read_line(self) -> bytes | None:
        """The child's next line, or None at its end; a child that lets its virtual
        clock stand still for too long is an error, as in a single run."""
        assert self.process is not None and self.process.stdout is not None  # (started)
        while b"\n" not in self._buffer:
            left = self._deadline - time.monotonic()
            ready = select.select([self.process.stdout], [], [], max(left, 0))[0] \
                if left > 0 else []
            if not ready:
                self.process.kill()
                raise firmware_error(
                    f"{self.what} {Path(self.output.path).name} of "
                    f"{self.lockstep.client} did not reach "
                    f"{self.duration_ms / 1000:g} s of simulated time in time",
                    notes=["the virtual clock moves only when the program sleeps, waits "
                           "for a motor or uses a device: a loop doing none of these "
                           "never ends"], code="E0713")
            chunk = os.read(self.process.stdout.fileno(), 1 << 16)
            if not chunk:
                return None
            self._buffer += chunk
        line, self._buffer = self._buffer.split(b"\n", 1)
        return line


def stop_child(process: subprocess.Popen[bytes] | None) -> None:
    """End a fleet member's child process, if it still runs: its stdin closed (it then
    finishes its run and writes its last records), killed after 10 s."""
    if process is not None and process.poll() is None:
        try:
            if process.stdin is not None:
                process.stdin.close()
        except OSError:
            pass
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
