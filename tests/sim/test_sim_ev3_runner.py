"""The EV3 runner: python-ev3dev2 itself on the fake sysfs and the virtual clock.
Programs here are written by hand to reach the parts of the library the shipped
robot kind does not use (timed and positioned runs wait on `state` through poll,
sensor modes with decimals), and the failures a program can have."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
import time
from types import SimpleNamespace

import pytest

from commonlang.diagnostics import CompileError
from commonlang.platforms.ev3dev import simulator as ev3
from commonlang.platform.sim_robot import SimInput, SimRobot, Wheel

LIBRARY_TOUR = """\
from time import monotonic, sleep
from ev3dev2.motor import LargeMotor, MoveTank, SpeedPercent
from ev3dev2.sensor.lego import ColorSensor, GyroSensor, UltrasonicSensor
t0 = monotonic()
tank = MoveTank("outA", "outB")
tank.on_for_seconds(SpeedPercent(50), SpeedPercent(-50), 1.5)
print("timed", round(monotonic() - t0, 2))
motor = LargeMotor("outA")
start = motor.position
motor.on_for_degrees(SpeedPercent(25), 90)
print("degrees", motor.position - start)
gyro, sonar, colour = GyroSensor("in3"), UltrasonicSensor("in2"), ColorSensor("in4")
while sonar.distance_centimeters > 20:
    sleep(0.05)
print("near", round(monotonic() - t0, 2), sonar.distance_centimeters, gyro.angle,
      colour.color_name, colour.reflected_light_intensity)
while True:
    sleep(1)
"""

MOTORS = [{"port": port, "driver": "lego-ev3-l-motor", "max_speed": 1050, "count_per_rot": 360}
          for port in ("outA", "outB")]


def run_runner(program_path, duration_ms, sensors=()):
    spec = {"program": str(program_path), "duration_ms": duration_ms,
            "sensors": list(sensors), "motors": MOTORS}
    done = subprocess.run([sys.executable, "-m", "commonlang.platforms.ev3dev.runner"],
                          input=json.dumps(spec), capture_output=True, text=True, timeout=60)
    return [json.loads(line) for line in done.stdout.splitlines()]


def test_the_library_on_the_virtual_clock(tmp_path):
    program = tmp_path / "tour.py"
    program.write_text(LIBRARY_TOUR)
    sensors = [
        {"port": "in2", "driver": "lego-ev3-us", "modes": ["US-DIST-CM"],
         "values": {"US-DIST-CM": {"decimals": 1, "points": [[0, 2550], [4000, 123]]}}},
        {"port": "in3", "driver": "lego-ev3-gyro", "modes": ["GYRO-ANG"],
         "values": {"GYRO-ANG": {"decimals": 0, "points": [[0, 0], [3000, -45]]}}},
        {"port": "in4", "driver": "lego-ev3-color", "modes": ["COL-REFLECT", "COL-COLOR"],
         "values": {"COL-REFLECT": {"decimals": 0, "points": [[0, 42]]},
                    "COL-COLOR": {"decimals": 0, "points": [[0, 5]]}}}]
    started = time.perf_counter()
    records = run_runner(program, 60_000, sensors)
    wall = time.perf_counter() - started
    lines = [r[2] for r in records if r[0] == "line"]
    assert lines == ["timed 1.5", "degrees 90", "near 4.01 12.3 -45 Red 42"]
    speeds = [(round(r[1]), r[2], r[3]) for r in records if r[0] == "speed"]
    assert speeds[:4] == [(1, "outA", 525.0), (1, "outB", -525.0), (1501, "outA", 0.0),
                          (1501, "outB", 0.0)]
    assert speeds[4][1:] == ("outA", 262.0)                  # 25 % of 1050, to 90 degrees
    assert speeds[5][0] == pytest.approx(1502 + 90 / 262 * 1000, abs=2)
    writes = [(r[2], r[3], r[4]) for r in records if r[0] == "write"]
    assert ("outA", "time_sp", "1500") in writes and ("outA", "command", "run-timed") in writes
    assert ("in4", "mode", "COL-COLOR") in writes
    assert records[-1][:3] == ["end", 60000.0, "time"]
    assert wall < 10                       # a minute of robot time; typically 0.2 s


def test_a_program_that_fails_points_at_its_line(tmp_path):
    output = SimpleNamespace(path="Kind/Broken.py", text=textwrap.dedent("""\
        from ev3dev2.sensor.lego import TouchSensor
        print("start")
        TouchSensor("in4").is_pressed
        """))
    robot = SimRobot("Kind", "Bot", "k.xml", "b.xml", inputs=[
        SimInput("touch", "boolean", False, (), 1, port="in1", driver="lego-ev3-touch",
                 mode="TOUCH")], wheels={}, wheel_diameter_mm=40, track_width_mm=100)
    with pytest.raises(CompileError) as caught:
        ev3.run_ev3(output, robot, {"touch": ((0.0, False),)}, 1000.0)
    (diag,) = caught.value.diagnostics
    assert (diag.file, diag.line) == ("Kind/Broken.py", 3)
    assert "DeviceNotFound" in diag.message and "stopped at 0 ms" in diag.message


def test_a_program_that_never_lets_time_pass(tmp_path, monkeypatch):
    monkeypatch.setattr(ev3, "STARTUP_S", 3.0)
    output = SimpleNamespace(path="Kind/Spin.py", text="while True:\n    pass\n")
    robot = SimRobot("Kind", "Bot", "k.xml", "b.xml", inputs=[],
                     wheels={"left": Wheel("left", 1, port="outA")},
                     wheel_diameter_mm=40, track_width_mm=100)
    with pytest.raises(CompileError) as caught:
        ev3.run_ev3(output, robot, {}, 100.0)
    (diag,) = caught.value.diagnostics
    assert diag.message.startswith("the EV3 program Spin.py did not reach 0.1 s of simulated "
                                   "time within 3.1 s")
    assert "virtual clock moves only when" in diag.notes[0]
