"""Same behaviour on the Pi: a slice of the edge-case scripts of tests/same_behaviour/
(faults, wrapping, evaluation order, escapes, sensors, durations), each with the Pi
in the Shield-Bot's place, through `colc sim --compare` against the EV3 with the
default tolerances. (The Shield-Bot's side of each is tests/sim/test_same_behaviour.py;
test_pi_sim.py compares all three robots on the examples.)"""

from __future__ import annotations

import pytest
from colc_testing import ROOT, run_colc

SAME = ROOT / "tests" / "same_behaviour"
SLICE = ["divzero_in_method", "overflow_compound", "eval_order_args", "eval_order_sensors",
         "escape_meta_injection", "string_equality", "timing_move_turn", "timing_idle_delay"]


def on_the_pi(text):
    return text.replace("(ArduinoShieldBot, ShieldBot1)",
                        "(RaspberryPi, ExampleRaspberryPiRobot)").replace(
        "ShieldBot1", "ExampleRaspberryPiRobot").replace("ArduinoShieldBot", "RaspberryPi")


@pytest.mark.parametrize("name", SLICE)
def test_the_pi_behaves_as_the_ev3(pi_env, tmp_path, name):
    script = tmp_path / f"{name}.commonlang"
    script.write_text(on_the_pi((SAME / f"{name}.commonlang").read_text()))
    assert "(RaspberryPi, ExampleRaspberryPiRobot)" in script.read_text()
    arguments = ["sim", script, "--compare"]
    scenario = SAME / f"{name}.toml"
    if scenario.exists():
        (tmp_path / scenario.name).write_text(on_the_pi(scenario.read_text()))
        arguments += ["--scenario", tmp_path / scenario.name]
    done = run_colc(*arguments, env=pi_env, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    verdict = done.stdout.splitlines()[-1]
    assert "EV3_1 (LegoMindstormsEV3) and ExampleRaspberryPiRobot (RaspberryPi)" in verdict
    assert " agree: " in verdict or " differ as expected " in verdict, verdict
