"""Simulating an EV3 target: the generated Python program runs against the real
python-ev3dev2 in a child process (ev3_runner.py) on a fake sysfs tree built from
the scenario and a virtual clock; its printed lines and every motor attribute write
come back as trace events, and the motors' speeds as wheel speeds.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from commonlang.devices.errors import firmware_error
from commonlang.sim.drive_model import motor_speeds
from commonlang.sim.robot_model import raw_value
from commonlang.sim.simulator_api import Simulator, finished, input_events, program_event
from commonlang.sim.trace import Event

# The virtual clock is far faster than this; a program slower than it is spinning
# without ever sleeping or touching a device (the clock cannot move then).
MIN_SPEED = 1.0
STARTUP_S = 30.0


def runner_spec(program_path, robot, inputs, duration_ms: float) -> dict:
    """The JSON spec ev3_runner.py reads: devices from the robot, value0 timelines
    from the scenario's bound `inputs`."""
    sensors = {}
    for sim_input in robot.inputs:
        sensor = sensors.setdefault(sim_input.port, {"port": sim_input.port,
                                                     "driver": sim_input.driver,
                                                     "modes": [], "values": {}})
        if sim_input.mode not in sensor["modes"]:
            sensor["modes"].append(sim_input.mode)
        sensor["values"][sim_input.mode] = {
            "decimals": sim_input.decimals,
            "points": [[t, raw_value(sim_input, v)] for t, v in inputs[sim_input.name]]}
    motors = [{"port": w.port, "driver": w.driver, "max_speed": w.max_speed,
               "count_per_rot": w.count_per_rot}
              for _, w in sorted(robot.wheels.items())]
    return {"program": str(program_path), "duration_ms": duration_ms,
            "sensors": list(sensors.values()), "motors": motors}


def run_ev3(output, robot, inputs, duration_ms: float):
    """Run one EV3 program (a pipeline Output, generated with trace=True).

    Returns (events, wheel speeds {side: [(t_ms, mm_per_s)]}).
    """
    events = input_events(robot, inputs, duration_ms)
    timeout = STARTUP_S + duration_ms / 1000.0 / MIN_SPEED
    with tempfile.TemporaryDirectory(prefix="colc-sim-") as folder:
        program = Path(folder) / Path(output.path).name
        program.write_text(output.text, encoding="utf-8")
        spec = runner_spec(program, robot, inputs, duration_ms)
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", PYTHONUNBUFFERED="1")
        try:
            done = subprocess.run([sys.executable, "-m", "commonlang.sim.ev3_runner"],
                                  input=json.dumps(spec), capture_output=True, text=True,
                                  errors="replace", timeout=timeout, env=env)
        except subprocess.TimeoutExpired:
            raise firmware_error(
                f"the EV3 program {Path(output.path).name} did not reach "
                f"{duration_ms / 1000:g} s of simulated time within {timeout:g} s",
                notes=["the virtual clock moves only when the program sleeps, waits for a "
                       "motor or uses a device: a loop doing none of these never ends"])
    records = [json.loads(line) for line in done.stdout.splitlines()
               if line.startswith("[")]
    return run_events(output, robot, records, events, done.stderr)


def run_events(output, robot, records, events, stderr=""):
    """(events, speeds) from the runner's records, after `events` (its inputs);
    ProgramFailed when the program failed."""
    if not records or records[-1][0] != "end":
        raise firmware_error(f"the EV3 simulation of {Path(output.path).name} failed",
                             notes=stderr.strip().splitlines()[-6:])
    port_side = {w.port: side for side, w in robot.wheels.items()}
    speed_changes = {side: [] for side in robot.wheels}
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
        elif kind == "write":
            source = "motor" if record[2] in port_side else "sensor"
            events.append(Event(t_ms, source, record[2], f"{record[3]}={record[4]}"))
        elif kind == "speed" and record[2] in port_side:
            speed_changes[port_side[record[2]]].append((t_ms, record[3]))
    speeds = {side: motor_speeds(changes, robot.wheels[side], robot.wheel_diameter_mm)
              for side, changes in speed_changes.items()}
    return finished(output, "the EV3 program", records[-1], events, speeds, fault)


def _require_ev3dev2():
    """Before the runner's process starts: without the library it would die with a
    traceback of its own."""
    from commonlang.extras import require

    require("ev3dev2", "colc sim of an ev3dev brick")


class Ev3devSimulator(Simulator):
    """ev3dev bricks: the program against the real python-ev3dev2 on a fake sysfs."""

    name = "ev3dev-sysfs"
    elements = frozenset({"sensor-input", "motor-wheel"})

    def run(self, output, robot, inputs, duration_ms):
        _require_ev3dev2()
        return run_ev3(output, robot, inputs, duration_ms)

    def fleet_member(self, output, robot, inputs, duration_ms, lockstep):
        from commonlang.sim.ev3_fleet import Ev3FleetMember

        _require_ev3dev2()
        return Ev3FleetMember(output, robot, inputs, duration_ms, lockstep)
