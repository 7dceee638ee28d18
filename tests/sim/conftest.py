"""Fixtures of the simulator tests: each example simulated once per session on
every target (the simavr harness and the Arduino core are built once, in the
session's cache), and `drive_phases`, which reads what the wheels did straight from
the actuator trace: servo pulse widths on the Shield-Bot's pins, motor attribute
writes on the EV3.

Nothing here skips: the simulator runs the real toolchains (avr-gcc, simavr,
python-ev3dev2), and a missing one must fail the tests.
"""

from __future__ import annotations

import pytest
from sim_testing import EXAMPLE_SCENARIOS, ROOT, SCENARIOS

from commonlang.sim.simulator import simulate

_runs = {}


@pytest.fixture(scope="session")
def example_runs():
    """example_runs(name) -> {run: SimRun} of examples/NAME.commonlang under its
    scenario, simulated once per session; a run is named by its configuration
    ('ShieldBot1'), or 'Script/Configuration' in a file of several scripts."""

    def get(name):
        if name not in _runs:
            runs = simulate(ROOT / "examples" / f"{name}.commonlang",
                            SCENARIOS / EXAMPLE_SCENARIOS[name])
            _runs[name] = {r.label.split(" (")[0]: r for r in runs}
        return _runs[name]

    return get
