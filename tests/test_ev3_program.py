"""The EV3 program of examples/MyScript.commonlang, run against the real
python-ev3dev2 on a fake brick (tests/fixtures/fake_ev3_sysfs.py).

MyScript: when the touch sensor is pressed, back up for 500 ms and pivot left by 90
degrees (630 ms with EV3_1's calibration of 7 ms a degree); otherwise drive forward for 100 ms. The
assertions are on what the library wrote to the motors' sysfs attributes, with the
virtual time of each write: speed_sp and the run-forever/stop commands.
"""

from __future__ import annotations

import runpy
import sys

import pytest
from colc_testing import FIXTURES, ROOT

from commonlang.driver import compile_file

sys.path.insert(0, str(FIXTURES))
from fake_ev3_sysfs import MAX_SPEED, FakeBrick, Run, load_program

MY_SCRIPT = ROOT / "examples" / "MyScript.commonlang"
SPEED = MAX_SPEED * 50 // 100       # EV3_1 drives at DRIVE_SPEED_PERCENT = 50
LEFT, RIGHT = "outA", "outB"        # EV3_1's LEFT_MOTOR_PORT, RIGHT_MOTOR_PORT


@pytest.fixture(scope="module")
def program_text():
    outputs = [o for o in compile_file(MY_SCRIPT).outputs if o.target.name == "python_ev3"]
    assert [(o.kind, o.config) for o in outputs] == [("LegoMindstormsEV3", "EV3_1")]
    return outputs[0].text


@pytest.fixture
def program_path(program_text, tmp_path):
    path = tmp_path / "MyScriptEV3_1.py"
    path.write_text(program_text)
    return path


@pytest.fixture
def brick(tmp_path):
    fake = FakeBrick(tmp_path / "sys-class")
    with fake.installed():
        yield fake


@pytest.fixture
def program(brick, program_path):
    """The program imported on the fake brick, setup() done."""
    module = load_program(program_path)
    module.setup()
    return module


def approx_runs(*runs):
    return [Run(r.speed_sp, pytest.approx(r.start), pytest.approx(r.stop)) for r in runs]


def test_setup_alone_moves_nothing(brick, program):
    assert [w for w in brick.writes if w.attribute in ("command", "speed_sp")] == []
    assert brick.clock.now == 0


def test_released_touch_sensor_drives_both_motors_forward(brick, program):
    for _ in range(3):
        program.loop()
    forward = approx_runs(Run(SPEED, 0.0, 0.1), Run(SPEED, 0.1, 0.2), Run(SPEED, 0.2, 0.3))
    assert brick.runs(LEFT) == forward
    assert brick.runs(RIGHT) == forward
    assert brick.clock.now == pytest.approx(0.3)


def test_each_forward_step_is_run_forever_then_stop(brick, program):
    program.loop()
    for port in (LEFT, RIGHT):
        commands = [w.value for w in brick.writes_to(port, "command")]
        assert commands == ["reset", "run-forever", "stop"], port
        assert [w.value for w in brick.writes_to(port, "speed_sp")] == [str(SPEED)]
        # the recorder truncates, so the file holds exactly the last command
        assert brick.read(port, "command") == "stop"


def test_pressed_touch_sensor_backs_up_then_pivots_left(brick, program):
    brick.set_value("in1", "value0", 1)
    program.loop()
    assert brick.runs(LEFT) == approx_runs(Run(-SPEED, 0.0, 0.5), Run(-SPEED, 0.5, 1.13))
    assert brick.runs(RIGHT) == approx_runs(Run(-SPEED, 0.0, 0.5), Run(SPEED, 0.5, 1.13))
    assert brick.clock.now == pytest.approx(1.13)


def test_sensor_is_read_again_on_every_loop(brick, program):
    program.loop()                              # released: forward until 0.1
    brick.set_value("in1", "value0", 1)
    program.loop()                              # pressed: back 0.1-0.6, pivot 0.6-1.23
    brick.set_value("in1", "value0", 0)
    program.loop()                              # released again: forward 1.23-1.33
    assert brick.runs(LEFT) == approx_runs(Run(SPEED, 0.0, 0.1), Run(-SPEED, 0.1, 0.6),
                                           Run(-SPEED, 0.6, 1.23), Run(SPEED, 1.23, 1.33))
    assert brick.runs(RIGHT) == approx_runs(Run(SPEED, 0.0, 0.1), Run(-SPEED, 0.1, 0.6),
                                            Run(SPEED, 0.6, 1.23), Run(SPEED, 1.23, 1.33))


def test_running_as_a_program_stops_the_motors_on_ctrl_c(brick, program_path):
    """Run the file as __main__ (setup, loop forever); Ctrl-C during a forward step
    must end the program normally with both motors stopped."""
    brick.clock.interrupt_at = 0.45         # inside the fifth 100 ms forward step
    runpy.run_path(str(program_path), run_name="__main__")
    for port in (LEFT, RIGHT):
        runs = brick.runs(port)
        assert len(runs) == 5 and all(r.speed_sp == SPEED for r in runs), runs
        assert runs[-1].stop is not None, f"{port} left running"
        assert brick.read(port, "command") == "stop"
