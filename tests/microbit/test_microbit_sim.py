"""The fast micro:bit simulator: the same generated program on CPython over
stand-in `microbit`, `utime`, `machine` and `radio` modules on a virtual clock
(colc_microbit/sim_runner.py, microbit_standin.py), which `colc sim` runs with
COLC_MICROBIT_SIMULATOR=python: the examples with a micro:bit pair agree with the
EV3 and the Shield-Bot under `--compare` (test_microbit_firmware.py shows it
agrees with the firmware in QEMU)."""

from __future__ import annotations

import re

import pytest
from colc_testing import run_colc
from microbit_testing import SCENARIOS, agreeing, with_the_microbit


@pytest.mark.parametrize("example, scenario", [("MyScript", "whisker"),
                                               ("Patrol", "obstacle"),
                                               ("BumpCounter", "bumps")])
def test_the_examples_agree_with_the_ev3_and_the_shieldbot(microbit_env, tmp_path, example,
                                                           scenario):
    script = with_the_microbit(example, tmp_path)
    done = run_colc("sim", script, "--compare", "--scenario", SCENARIOS / f"{scenario}.toml",
                    env=dict(microbit_env, COLC_MICROBIT_SIMULATOR="python"), timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert len(agreeing(done.stdout)) == 1, done.stdout
    assert " differ " not in done.stdout


def test_the_wheels_follow_the_motor_drivers_writes(microbit_env, tmp_path):
    script = with_the_microbit("MyScript", tmp_path)
    trace = tmp_path / "run.trace"
    done = run_colc("sim", script, "--target", "Maqueen1", "--scenario",
                    SCENARIOS / "whisker.toml", "--trace", trace,
                    env=dict(microbit_env, COLC_MICROBIT_SIMULATOR="python"))
    assert done.returncode == 0, done.stderr
    events = trace.read_text().splitlines()
    # speed 128 of 255 forward, 77.2 rpm at full duty on 43 mm wheels: 87.2 mm/s
    assert any(re.fullmatch(r"\S+ wheel left 87\.2mm/s", e) for e in events)
    # the pivot of TurnLeft(90): left backward, right forward
    assert any(re.fullmatch(r"\S+ wheel left -87\.2mm/s", e) for e in events)
    assert "input bumper true (pin 5 LOW=true)" in done.stdout


def test_an_unknown_simulator_choice_is_said(microbit_env, tmp_path):
    script = with_the_microbit("MyScript", tmp_path)
    done = run_colc("sim", script, "--target", "Maqueen1", "--duration", "1s",
                    env=dict(microbit_env, COLC_MICROBIT_SIMULATOR="fast"))
    assert done.returncode == 1
    assert "COLC_MICROBIT_SIMULATOR='fast' is not one of qemu, python" in done.stderr
