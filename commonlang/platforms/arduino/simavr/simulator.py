"""Simulating an Arduino target: the generated sketch, compiled with the real core
(commonlang.platforms.arduino.compile_sketch), runs as firmware in simavr (avr.py) with the
scenario's inputs on its pins; Serial lines, pin changes and servo pulses come back
as trace events, and the servo pulses as wheel speeds.
"""

from __future__ import annotations

import tempfile
from typing import TYPE_CHECKING

from commonlang.platform.simulator import Simulator

# simavr runs a little over 2x real time here at worst; anything far slower is stuck
from commonlang.platforms.arduino.simavr.firmware_run import (
    _MIN_SPEED,
    build_firmware,
    prepare,
    run_events,
)
from commonlang.platforms.arduino.simavr.fleet_member import ArduinoFleetMember
from commonlang.platforms.arduino.simavr.harness import run_firmware

if TYPE_CHECKING:
    from commonlang.platform.deployer import Output
    from commonlang.platform.sim_robot import SimRobot
    from commonlang.platform.simulator import FleetMember, Inputs, Lockstep, RobotKind, Speeds
    from commonlang.platform.trace import Event


def run_arduino(output: Output, robot: SimRobot, inputs: Inputs, duration_ms: float
                ) -> tuple[list[Event], Speeds]:
    """Run one Arduino program (a pipeline Output, generated with trace=True).

    `inputs` is {input name: ((t_ms, value), ...)} from sim_robot.bind_inputs.
    Returns (events, wheel speeds {side: [(t_ms, mm_per_s)]}).
    """
    board = prepare(output, robot, inputs, duration_ms)
    with tempfile.TemporaryDirectory(prefix="colc-sim-") as folder:
        firmware = build_firmware(output, board, folder)
        run = run_firmware(firmware.elf, board.profile.mcu, board.profile.clock_hz,
                           board.end_cycle, board.schedule,
                           timeout=30 + duration_ms / 1000.0 / _MIN_SPEED)
    return run_events(output, robot, board, run)


class SimavrSimulator(Simulator):
    """AVR boards: the sketch compiled with the real core, run as firmware in simavr."""

    name = "simavr"
    elements = frozenset({"pin-input", "servo-wheel"})

    def run(self, output: Output, robot: SimRobot, inputs: Inputs,
            duration_ms: float) -> tuple[list[Event], Speeds]:
        return run_arduino(output, robot, inputs, duration_ms)

    def refusal(self, kind: RobotKind) -> str | None:
        from commonlang.platforms.arduino.firmware.boards import board_names

        board = kind.board or "uno"
        if board not in board_names():
            return (f"simavr simulates AVR boards ({', '.join(board_names())}), and robot "
                    f"kind '{kind.name}' runs on board '{board}'")
        return None

    def fleet_member(self, output: Output, robot: SimRobot, inputs: Inputs,
                     duration_ms: float, lockstep: Lockstep) -> FleetMember | None:
        return ArduinoFleetMember(output, robot, inputs, duration_ms, lockstep)
