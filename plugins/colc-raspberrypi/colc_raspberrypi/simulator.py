"""`colc sim` for the python_pi target: the real generated program runs against the
real gpiozero on mock pins and a virtual clock, in a child process (sim_runner.py);
its printed lines and metamethod calls come back as trace events, every output pin
change as a `pin` event, and the wheels' effective duty cycles as wheel speeds.

It reads the generic <simulation> elements of colc's schema: pin-input (the bumper),
echo-distance-input (the HC-SR04) and pwm-wheel (the motor driver's channels).
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

from commonlang.platform.drive_model import pwm_speeds
from commonlang.platform.errors import firmware_error
from commonlang.platform.runner_member import RunnerFleetMember
from commonlang.platform.simulator import Simulator, finished, input_events, program_event
from commonlang.platform.trace import Event

if TYPE_CHECKING:
    from commonlang.platform.deployer import Output
    from commonlang.platform.sim_robot import InputValue, SimInput, SimRobot
    from commonlang.platform.simulator import FleetMember, Inputs, Lockstep, RunnerRecord, Speeds

# the virtual clock is far faster; a program slower than this spins without sleeping
MIN_SPEED = 1.0
STARTUP_S = 30.0


def runner_spec(program_path: str | Path, robot: SimRobot, inputs: Inputs, duration_ms: float
                ) -> dict[str, Any]:
    """The JSON spec sim_runner.py reads."""
    pins, echoes = [], []
    for sim_input in robot.inputs:
        points = [[t, v] for t, v in inputs[sim_input.name]]
        if sim_input.echo is not None:
            echoes.append({"trigger": sim_input.trigger, "echo": sim_input.echo,
                           "points": points})
        elif sim_input.pin is not None and sim_input.pin >= 0:
            pins.append({"pin": sim_input.pin, "active_low": sim_input.active_low,
                         "points": points})
    wheels = [{"side": side, "enable": w.enable_pin, "forward": w.forward_pin,
               "backward": w.backward_pin} for side, w in sorted(robot.wheels.items())]
    return {"program": str(program_path), "duration_ms": duration_ms, "inputs": pins,
            "echoes": echoes, "wheels": wheels}


def _run_child(output, spec, duration_ms):
    timeout = STARTUP_S + duration_ms / 1000.0 / MIN_SPEED
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", PYTHONUNBUFFERED="1")
    try:
        return subprocess.run([sys.executable, "-m", "colc_raspberrypi.sim_runner"],
                              input=json.dumps(spec), capture_output=True, text=True,
                              errors="replace", timeout=timeout, env=env, check=False)
    except subprocess.TimeoutExpired:
        raise firmware_error(
            f"the Raspberry Pi program {Path(output.path).name} did not reach "
            f"{duration_ms / 1000:g} s of simulated time within {timeout:g} s",
            notes=["the virtual clock moves only when the program sleeps or uses a pin: "
                   "a loop doing neither never ends"]) from None


def need_gpiozero() -> None:
    if importlib.util.find_spec("gpiozero") is None:
        raise firmware_error("colc sim runs Raspberry Pi programs on gpiozero's mock pins, "
                             "and gpiozero is not installed",
                             notes=["pip install 'colc-raspberrypi[sim]' (or: pip install "
                                    "gpiozero)"])


def run_pi(output: Output, robot: SimRobot, inputs: Inputs, duration_ms: float
           ) -> tuple[list[Event], Speeds]:
    """Run one Pi program (a pipeline Output generated with trace=True); returns
    (events, wheel speeds {side: [(t_ms, mm_per_s)]})."""
    need_gpiozero()
    events = input_events(robot, inputs, duration_ms)
    with tempfile.TemporaryDirectory(prefix="colc-sim-") as folder:
        program = Path(folder) / Path(output.path).name
        program.write_text(output.text, encoding="utf-8")
        done = _run_child(output, runner_spec(program, robot, inputs, duration_ms),
                          duration_ms)
    records = [json.loads(line) for line in done.stdout.splitlines() if line.startswith("[")]
    return run_events(output, robot, records, events, done.stderr)


def run_events(output, robot, records, events, stderr=""):
    """(events, speeds) from the runner's records, after `events` (its inputs);
    ProgramFailed when the program failed."""
    if not records or records[-1][0] != "end":
        raise firmware_error(f"the Raspberry Pi simulation of {Path(output.path).name} failed",
                             notes=stderr.strip().splitlines()[-6:])
    duties = {side: [] for side in robot.wheels}
    fault = None
    for record in records[:-1]:
        kind, t_ms = record[0], record[1]
        event = program_event(output, record)
        if event is not None:
            if kind == "fault":
                if fault is not None:
                    continue            # the first fault is the one that stopped the run
                fault = event
            events.append(event)
        elif kind == "pin":
            events.append(Event(t_ms, "pin", f"GPIO{record[2]}", f"{record[3]:g}"))
        elif kind == "duty" and record[2] in duties:
            duties[record[2]].append((t_ms, record[3]))
    speeds = {side: pwm_speeds(changes, robot.wheels[side], robot.pwm_full_rpm,
                               robot.wheel_diameter_mm)
              for side, changes in duties.items()}
    return finished(output, "the Raspberry Pi program", records[-1], events, speeds, fault)


class GpiozeroMockSimulator(Simulator):
    """Raspberry Pi robots: the program against the real gpiozero on mock pins."""

    name = "gpiozero-mock"
    elements = frozenset({"pin-input", "echo-distance-input", "pwm-wheel"})

    def run(self, output: Output, robot: SimRobot, inputs: Inputs,
            duration_ms: float) -> tuple[list[Event], Speeds]:
        return run_pi(output, robot, inputs, duration_ms)

    def fleet_member(self, output: Output, robot: SimRobot, inputs: Inputs,
                     duration_ms: float, lockstep: Lockstep) -> FleetMember | None:
        need_gpiozero()
        return PiFleetMember(output, robot, inputs, duration_ms, lockstep)


class PiFleetMember(RunnerFleetMember):
    """A Pi robot in `colc sim --fleet`: sim_runner.py in the EV3 runner's lockstep
    protocol, its paho-mqtt the fleet's virtual broker."""

    runner_module = "colc_raspberrypi.sim_runner"
    what = "the Raspberry Pi program"
    startup_s = STARTUP_S
    min_speed = MIN_SPEED

    def runner_spec(self, program: Path) -> dict[str, Any]:
        return runner_spec(program, self.robot, self.inputs, self.duration_ms)

    def run_events(self, records: list[RunnerRecord], events: list[Event],
                   stderr: str) -> tuple[list[Event], Speeds]:
        return run_events(self.output, self.robot, records, events, stderr)

    def wheel_change(self, record):
        if record[0] != "duty" or record[2] not in self.robot.wheels:
            return None
        [(t_ms, speed)] = pwm_speeds([(record[1], record[3])], self.robot.wheels[record[2]],
                                     self.robot.pwm_full_rpm, self.robot.wheel_diameter_mm)
        return t_ms, record[2], speed

    def input_change(self, t_ms: float, sim_input: SimInput, value: InputValue) -> object:
        if sim_input.echo is not None:
            return [t_ms, "echo", sim_input.trigger, float(value)]
        return [t_ms, "pin", sim_input.pin, bool(value)]
