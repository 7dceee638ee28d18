"""`colc sim` for micro:bit robots: one simulator, two ways to run a program.

By default the real generated program runs on the real firmware in QEMU
(qemu_simulator.py). `COLC_MICROBIT_SIMULATOR=python` runs it on CPython over the
stand-in firmware modules instead (sim_runner.py): many times faster, and what a
fleet uses (MicrobitFleetMember: its serial line behind colc bridge's stand-in). Both
read the same <simulation> elements of the robot kind (pin-input, echo-distance-input,
pwm-wheel) and the same buggy model (buggy_model.py), and the
tests check that they agree on the examples.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from colc_microbit import buggy_model
from colc_microbit.qemu_simulator import CHOICE, board_spec, run_qemu
from commonlang.platform.drive_model import pwm_speeds
from commonlang.platform.errors import firmware_error
from commonlang.platform.runner_member import RunnerFleetMember
from commonlang.platform.simulator import Simulator, finished, input_events, program_event

if TYPE_CHECKING:
    from commonlang.platform.deployer import Output
    from commonlang.platform.sim_robot import InputValue, SimInput, SimRobot
    from commonlang.platform.simulator import FleetMember, Inputs, Lockstep, RunnerRecord, Speeds
    from commonlang.platform.trace import Event

STARTUP_S = 30.0
MIN_SPEED = 1.0
WHAT = "the micro:bit program"


def chosen() -> str:
    """'qemu' (the default) or 'python', from the environment."""
    choice = os.environ.get(CHOICE, "qemu")
    if choice not in ("qemu", "python"):
        raise firmware_error(f"{CHOICE}={choice!r} is not one of qemu, python", code="E0713")
    return choice


def run_python(output: Output, robot: SimRobot, inputs: Inputs, duration_ms: float
               ) -> tuple[list[Event], Speeds]:
    """(events, speeds) of one run on CPython over the stand-in modules."""
    events = input_events(robot, inputs, duration_ms)
    with tempfile.TemporaryDirectory(prefix="colc-sim-") as folder:
        program = Path(folder) / Path(output.path).name
        program.write_text(output.text, encoding="utf-8")
        spec = dict(board_spec(robot, inputs, duration_ms), program=str(program))
        timeout = STARTUP_S + duration_ms / 1000.0 / MIN_SPEED
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", PYTHONUNBUFFERED="1")
        try:
            done = subprocess.run([sys.executable, "-m", "colc_microbit.sim_runner"],
                                  input=json.dumps(spec), capture_output=True, text=True,
                                  errors="replace", timeout=timeout, env=env, check=False)
        except subprocess.TimeoutExpired:
            raise firmware_error(f"{WHAT} {Path(output.path).name} did not reach "
                                 f"{duration_ms / 1000:g} s of simulated time within "
                                 f"{timeout:g} s",
                                 notes=["the virtual clock moves only when the program "
                                        "waits or uses the hardware"], code="E0708") from None
    records = [json.loads(line) for line in done.stdout.splitlines() if line.startswith("[")]
    return run_records(output, robot, records, events, done.stderr)


def run_records(output: Output, robot: SimRobot, records: Sequence[RunnerRecord],
                events: list[Event], stderr: str = "") -> tuple[list[Event], Speeds]:
    """(events, speeds) from the CPython runner's records, after `events`."""
    if not records or records[-1][0] != "end":
        raise firmware_error(f"the CPython simulation of {Path(output.path).name} failed",
                             notes=stderr.strip().splitlines()[-6:], code="E0713")
    writes, fault = [], None
    for record in records[:-1]:
        if record[0] == "i2c":
            writes.append((record[1], record[2], record[3]))
            continue
        event = program_event(output, record)
        if event is None:
            continue
        if record[0] == "fault":
            if fault is not None:
                continue
            fault = event
        events.append(event)
    return finished(output, WHAT, records[-1], events,
                    buggy_model.wheel_speeds(robot, writes), fault)


class MicrobitSimulator(Simulator):
    """micro:bit robots: the real firmware in QEMU, or CPython over stand-in modules."""

    name = "microbit"
    elements = frozenset({"pin-input", "echo-distance-input", "pwm-wheel"})

    def run(self, output: Output, robot: SimRobot, inputs: Inputs,
            duration_ms: float) -> tuple[list[Event], Speeds]:
        if chosen() == "python":
            return run_python(output, robot, inputs, duration_ms)
        return run_qemu(output, robot, inputs, duration_ms)

    def fleet_member(self, output: Output, robot: SimRobot, inputs: Inputs,
                     duration_ms: float, lockstep: Lockstep) -> FleetMember | None:
        return MicrobitFleetMember(output, robot, inputs, duration_ms, lockstep)


class MicrobitFleetMember(RunnerFleetMember):
    """A micro:bit in `colc sim --fleet`: the CPython runner in the lockstep, its
    serial line behind colc bridge's stand-in on the fleet's virtual broker (the
    firmware in QEMU keeps no lockstep)."""

    runner_module = "colc_microbit.sim_runner"
    what = WHAT
    startup_s = STARTUP_S
    min_speed = MIN_SPEED

    def runner_spec(self, program: Path) -> dict[str, Any]:
        return dict(board_spec(self.robot, self.inputs, self.duration_ms), program=str(program))

    def run_events(self, records: list[RunnerRecord], events: list[Event],
                   stderr: str) -> tuple[list[Event], Speeds]:
        return run_records(self.output, self.robot, records, events, stderr)

    def wheel_change(self, record):
        if record[0] != "i2c":
            return None
        change = buggy_model.motor_duty(self.robot, record[3])
        if change is None:
            return None
        side, duty = change
        [(t_ms, speed)] = pwm_speeds([(record[1], duty)], self.robot.wheels[side],
                                     self.robot.pwm_full_rpm, self.robot.wheel_diameter_mm)
        return t_ms, side, speed

    def input_change(self, t_ms: float, sim_input: SimInput, value: InputValue) -> object:
        return [t_ms, "pin", sim_input.pin, bool(value)]
