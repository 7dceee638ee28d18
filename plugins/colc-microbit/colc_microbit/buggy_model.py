"""What both micro:bit simulators know of the buggy around the micro:bit: the
scenario as the program's pins see it, and the Maqueen's motor driver, the one
chip neither QEMU nor CPython has: its I2C writes become wheel speeds.

The driver (DFRobot's documentation: I2C address 0x10) takes three bytes a
motor, [register, direction, speed]: register 0 is motor M1, 2 motor M2 (the
robot kind's <pwm-wheel channel="..."> says which wheel each is), direction 0
forward and 1 backward, speed 0..255; its duty cycle is speed / 255.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from commonlang.platform.drive_model import pwm_speeds

if TYPE_CHECKING:
    from commonlang.platform.sim_robot import SimRobot
    from commonlang.platform.simulator import Inputs


def pin_levels(robot: SimRobot, inputs: Inputs) -> dict[int, list[list[float]]]:
    """{pin: [[t_ms, level]]}: the scenario's boolean inputs as levels on their pins."""
    levels = {}
    for sim_input in robot.inputs:
        if sim_input.pin is None or sim_input.echo is not None:
            continue
        active = 0 if sim_input.active_low else 1
        levels[sim_input.pin] = [[t_ms, active if value else 1 - active]
                                 for t_ms, value in inputs[sim_input.name]]
    return levels


def echo_distances(robot: SimRobot, inputs: Inputs) -> dict[int, list[list[float]]]:
    """{echo pin: [[t_ms, cm]]}: what each echo distance sensor's scenario says."""
    return {sim_input.echo: [[t_ms, float(value)] for t_ms, value in inputs[sim_input.name]]
            for sim_input in robot.inputs if sim_input.echo is not None}


def motor_duty(robot: SimRobot, data: Iterable[int]) -> tuple[str, float] | None:
    """(side, duty -1..1) of one write to the driver, or None for another register."""
    data = list(data)
    sides = {wheel.channel: side for side, wheel in robot.wheels.items()}
    if len(data) < 3 or data[0] not in sides:
        return None
    share = min(255, data[2]) / 255.0
    return sides[data[0]], round(-share if data[1] else share, 6)


def wheel_speeds(robot, writes) -> dict:
    """{side: [(t_ms, mm_per_s)]} from the driver's writes [(t_ms, address, data)],
    a change only where a motor's duty changed."""
    duties: dict[str, list[tuple[float, float]]] = {side: [] for side in robot.wheels}
    last = dict.fromkeys(robot.wheels, 0.0)
    for t_ms, _address, data in writes:
        change = motor_duty(robot, data)
        if change is None or change[0] not in duties or change[1] == last[change[0]]:
            continue
        last[change[0]] = change[1]
        duties[change[0]].append((t_ms, change[1]))
    return {side: pwm_speeds(changes, robot.wheels[side], robot.pwm_full_rpm,
                             robot.wheel_diameter_mm)
            for side, changes in duties.items()}
