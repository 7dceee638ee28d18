"""Simulating an EV3 target: the generated Python program runs against the real
python-ev3dev2 in a child process (runner.py) on a fake sysfs tree built from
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
from typing import TYPE_CHECKING

from commonlang.platform.errors import firmware_error
from commonlang.platform.simulator import Simulator, input_events
from commonlang.platforms.ev3dev.fleet_member import Ev3FleetMember
from commonlang.platforms.ev3dev.records import run_events, runner_spec

if TYPE_CHECKING:
    from commonlang.platform.deployer import Output
    from commonlang.platform.sim_robot import SimRobot
    from commonlang.platform.simulator import FleetMember, Inputs, Lockstep, Speeds
    from commonlang.platform.trace import Event

# The virtual clock is far faster than this; a program slower than it is spinning
# without ever sleeping or touching a device (the clock cannot move then).
MIN_SPEED = 1.0
STARTUP_S = 30.0


def run_ev3(output: Output, robot: SimRobot, inputs: Inputs, duration_ms: float
            ) -> tuple[list[Event], Speeds]:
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
            done = subprocess.run([sys.executable, "-m", "commonlang.platforms.ev3dev.runner"],
                                  input=json.dumps(spec), capture_output=True, text=True,
                                  errors="replace", timeout=timeout, env=env)
        except subprocess.TimeoutExpired:
            raise firmware_error(
                f"the EV3 program {Path(output.path).name} did not reach "
                f"{duration_ms / 1000:g} s of simulated time within {timeout:g} s",
                notes=["the virtual clock moves only when the program sleeps, waits for a "
                       "motor or uses a device: a loop doing none of these never ends"],
                code="E0713")
    records = [json.loads(line) for line in done.stdout.splitlines()
               if line.startswith("[")]
    return run_events(output, robot, records, events, done.stderr)


def _require_ev3dev2() -> None:
    """Before the runner's process starts: without the library it would die with a
    traceback of its own (colc[sim] brings it)."""
    from commonlang.platform.extras import require

    require("ev3dev2", "colc sim of an ev3dev brick")


class Ev3devSimulator(Simulator):
    """ev3dev bricks: the program against the real python-ev3dev2 on a fake sysfs."""

    name = "ev3dev-sysfs"
    elements = frozenset({"sensor-input", "motor-wheel"})

    def run(self, output: Output, robot: SimRobot, inputs: Inputs,
            duration_ms: float) -> tuple[list[Event], Speeds]:
        _require_ev3dev2()
        return run_ev3(output, robot, inputs, duration_ms)

    def fleet_member(self, output: Output, robot: SimRobot, inputs: Inputs,
                     duration_ms: float, lockstep: Lockstep) -> FleetMember | None:
        _require_ev3dev2()
        return Ev3FleetMember(output, robot, inputs, duration_ms, lockstep)
