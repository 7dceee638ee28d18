"""The EV3 runner's side of a run, as the simulator sees it: the spec runner.py reads
(devices and sensor timelines) and its records read back as trace events and wheel
speeds. simulator.py uses them for a run alone, fleet_member.py in a fleet."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from commonlang.platform.drive_model import motor_speeds
from commonlang.platform.errors import firmware_error
from commonlang.platform.sim_robot import raw_value
from commonlang.platform.simulator import finished, program_event
from commonlang.platform.trace import Event

if TYPE_CHECKING:
    from commonlang.platform.deployer import Output
    from commonlang.platform.sim_robot import SimRobot
    from commonlang.platform.simulator import Inputs, RunnerRecord, Speeds


def runner_spec(program_path: str | Path, robot: SimRobot, inputs: Inputs, duration_ms: float
                ) -> dict[str, Any]:
    """The JSON spec runner.py reads: devices from the robot, value0 timelines
    from the scenario's bound `inputs`."""
    sensors: dict[str | None, dict[str, Any]] = {}     # by port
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


def run_events(output: Output, robot: SimRobot, records: Sequence[RunnerRecord],
               events: list[Event], stderr: str = "") -> tuple[list[Event], Speeds]:
    """(events, speeds) from the runner's records, after `events` (its inputs);
    ProgramFailed when the program failed."""
    if not records or records[-1][0] != "end":
        raise firmware_error(f"the EV3 simulation of {Path(output.path).name} failed",
                             notes=stderr.strip().splitlines()[-6:], code="E0713")
    port_side = {w.port: side for side, w in robot.wheels.items()}
    speed_changes: dict[str, list[tuple[float, float]]] = {side: [] for side in robot.wheels}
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
