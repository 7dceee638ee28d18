"""Runs one generated micro:bit program on CPython, in its own process
(`python -m colc_microbit.sim_runner < spec.json`), over the stand-in firmware
modules of microbit_standin.py and a virtual clock: the fast simulator, for
`--compare` runs that need no firmware and for fleets.

The spec (JSON on stdin, written by simulator.py) names the program, the
simulated duration, the pins' levels and the echo distances over time
(buggy_model.py). Records go to stdout as JSON arrays, one a line, as every
Python runner writes them (commonlang/platform/python_runner.py), plus
    ["i2c", t_ms, address, [bytes]]     a write to an I2C device (the motor driver)

In a fleet (`colc sim --fleet`) the spec holds "fleet": the runner speaks the
lockstep protocol of python_runner.FleetLink, the program's serial line goes
to colc bridge's stand-in (fleet_bridge.py) on the fleet's virtual broker, and its
radio reaches the fleet's other micro:bits (fleet_bridge.FleetRadio).
"""

import builtins
import json
import os
import sys
import types

from colc_microbit import microbit_standin
from colc_microbit.fleet_bridge import FleetBridge, FleetRadio
from commonlang.platform.python_runner import Output, TimeUp, join_fleet, run_program


class Clock:
    """Simulated milliseconds since the program started; in a fleet it stops at
    every step boundary of the lockstep (python_runner.FleetLink.reach)."""

    def __init__(self, end_ms, lockstep=None) -> None:
        self.now = 0.0
        self.end = end_ms
        self.over = False
        self.lockstep = lockstep

    def advance(self, ms: float) -> None:
        if self.over:
            return                    # the program's cleanup after the end costs nothing
        target = self.now + max(0.0, ms)
        if self.lockstep is not None:
            self.lockstep.reach(min(target, self.end), self._stand_at)
        self.now = max(self.now, target)
        if self.now >= self.end:
            self.now = self.end
            self.over = True
            raise TimeUp()

    def _stand_at(self, t_ms) -> None:
        self.now = max(self.now, t_ms)


def _int_keys(table):
    return {int(key): value for key, value in table.items()}


def main() -> None:
    spec = json.loads(sys.stdin.readline())
    # keep the real stdout for the records; the program's fd 1 goes to stderr
    results = os.fdopen(os.dup(1), "w", buffering=1 << 16)
    os.dup2(2, 1)
    output = Output(results)
    link = join_fleet(spec, output)
    clock = Clock(float(spec["duration_ms"]), link)
    board = microbit_standin.Board(clock, output, _int_keys(spec["levels"]),
                                   _int_keys(spec["echoes"]))
    sys.modules.update(microbit_standin.modules(board))
    if link is not None:
        # in a fleet: colc bridge on the program's serial line, to the fleet's broker
        link.clock = clock
        bridge = FleetBridge(link, board)
        # its radio reaches the fleet's other micro:bits (fleet_bridge.FleetRadio)
        radio = FleetRadio(bridge, spec["fleet"]["client"])
        # (the stand-in radio module's functions, in its namespace)
        vars(sys.modules["radio"]).update(config=radio.config, on=radio.on, send=radio.send,
                                          receive=radio.receive)
        console = builtins.print

        def serial_print(*args, **kwargs) -> None:
            text = kwargs.get("sep", " ").join(str(a) for a in args)
            if not bridge.handle(text):
                console(*args, **kwargs)

        builtins.print = serial_print
    # the tracing build imports the simulator's colc_trace and hands its hardware
    # to it: here the modules are stand-ins already, and the hooks run_program's
    sys.modules["colc_trace"] = types.ModuleType("colc_trace")
    # (a hook of the program's, on builtins as the firmware's colc_trace puts it)
    builtins._colc_hardware = lambda name, thing: thing  # type: ignore[attr-defined]
    reason, message, file, line = run_program(os.path.abspath(spec["program"]), clock,
                                              output,
                                              microbit_standin.COSTS_MS["line"])
    output.record("end", clock.now, reason, message, file, line)
    results.flush()
    os._exit(0)


if __name__ == "__main__":
    main()
