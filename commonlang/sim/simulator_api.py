"""The Simulator protocol: how `colc sim` runs one real generated program.

A simulator is registered under the entry-point group `colc.simulators`; a target's
target.toml names it (`simulator = "simavr"`). The simulator's flow (simulator.py)
compiles with trace=True, reads the robot's <simulation> sections into a SimRobot
(robot_model.py: only the elements this simulator says it reads), binds the
scenario's inputs, and calls `run`:

    elements                 the <simulation> element names of robot kind files it
                             reads (pin-input, servo-wheel, ...)
    run(output, robot, inputs, duration_ms) -> (events, speeds)
                             events: trace.Event by time, the last one `end`;
                             speeds: {side: [(t_ms, mm_per_s)]} for the drive model

A program that fails while it runs raises ProgramFailed with what it did until then.
"""

from __future__ import annotations

from commonlang.diagnostics import CompileError


class ProgramFailed(CompileError):
    """The program itself failed (an exception in a robot file's native code, a
    recursion too deep for Python): the diagnostics, and what it did until then."""

    def __init__(self, diagnostics, events, speeds):
        super().__init__(diagnostics)
        self.events, self.speeds = events, speeds


class Simulator:
    """Defaults for a simulator; the shipped ones extend it."""

    name = ""
    elements: frozenset = frozenset()

    def run(self, output, robot, inputs, duration_ms: float):
        raise NotImplementedError
