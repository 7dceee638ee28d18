"""An EV3 robot in a fleet: its runner (runner.py) in lockstep mode, through the
SDK's RunnerFleetMember; records become events as in a single run
(records.run_events)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from commonlang.platform.drive_model import motor_speeds
from commonlang.platform.runner_member import RunnerFleetMember
from commonlang.platform.sim_robot import raw_value
from commonlang.platforms.ev3dev.records import run_events, runner_spec

if TYPE_CHECKING:
    from commonlang.platform.sim_robot import InputValue, SimInput
    from commonlang.platform.simulator import RunnerRecord, Speeds
    from commonlang.platform.trace import Event


class Ev3FleetMember(RunnerFleetMember):
    runner_module = "commonlang.platforms.ev3dev.runner"
    what = "the EV3 program"

    def runner_spec(self, program: Path) -> dict[str, Any]:
        return runner_spec(program, self.robot, self.inputs, self.duration_ms)

    def run_events(self, records: list[RunnerRecord], events: list[Event],
                   stderr: str) -> tuple[list[Event], Speeds]:
        return run_events(self.output, self.robot, records, events, stderr)

    def wheel_change(self, record: RunnerRecord) -> tuple[float, str, float] | None:
        if record[0] != "speed":
            return None
        for side, wheel in self.robot.wheels.items():
            if wheel.port == record[2]:
                [(t_ms, speed)] = motor_speeds([(record[1], record[3])], wheel,
                                               self.robot.wheel_diameter_mm)
                return t_ms, side, speed
        return None

    def input_change(self, t_ms: float, sim_input: SimInput, value: InputValue) -> object:
        return [t_ms, sim_input.port, sim_input.mode, raw_value(sim_input, value)]
