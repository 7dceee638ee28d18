"""The differential-drive model: actuator commands -> wheel speeds -> path."""

from __future__ import annotations

import math

import pytest

from commonlang.platform.drive_model import (
    PULSE_HOLD_MS,
    integrate_path,
    motor_speeds,
    pose_at,
    servo_speeds,
)
from commonlang.platform.sim_robot import Wheel


def test_straight_line():
    poses = integrate_path([(0.0, 100.0)], [(0.0, 100.0)], 100.0, 1000.0, (0, 0, 90))
    end = poses[-1]
    assert (end.t_ms, end.x_mm, end.y_mm, end.heading_deg) == pytest.approx((1000, 0, 100, 90))
    assert len(poses) > 50                         # dense enough to draw


def test_pivot_quarter_turn():
    track, speed = 106.0, 131.3
    quarter = math.pi * track / 4 / speed * 1000.0
    poses = integrate_path([(0.0, -speed), (quarter, 0.0)], [(0.0, speed), (quarter, 0.0)],
                           track, 2000.0, (10, 20, 90))
    end = poses[-1]
    assert (end.x_mm, end.y_mm, end.heading_deg) == pytest.approx((10, 20, 180), abs=1e-6)


def test_arc_is_exact():
    # only the right wheel turns: a quarter circle about the left wheel
    track = 100.0
    t = math.pi * 2 * track / 4 / 100.0 * 1000.0
    end = integrate_path([], [(0.0, 100.0), (t, 0.0)], track, t, (0, 0, 0))[-1]
    assert (end.x_mm, end.y_mm, end.heading_deg) == pytest.approx((50, 50, 90), abs=1e-6)


def test_servo_response():
    wheel = Wheel("left", 1, pin=13, stop_us=1500, full_us=200)
    full = 38 / 60 * math.pi * 66
    pulses = [(0.0, 1.7, 1700.0), (20.0, 21.5, 1500.0), (40.0, 41.6, 1600.0),
              (60.0, 61.2, 1200.0)]
    speeds = servo_speeds(pulses, wheel, 38, 66)
    assert speeds == [(0.0, round(full, 1)), (20.0, 0.0),
                      (40.0, round(full * math.sin(math.pi / 4), 1)),
                      (60.0, -round(full, 1)), (61.2 + PULSE_HOLD_MS, 0.0)]
    mirrored = Wheel("right", -1, pin=12, stop_us=1500, full_us=200)
    assert servo_speeds([(0.0, 1.3, 1300.0)], mirrored, 38, 66)[0] == (0.0, round(full, 1))


def test_a_servo_stops_without_pulses():
    wheel = Wheel("left", 1, pin=13)
    pulses = [(0.0, 1.7, 1700.0), (20.0, 21.7, 1700.0), (300.0, 301.7, 1700.0)]
    times = [t for t, _ in servo_speeds(pulses, wheel, 38, 66)]
    assert times == [0.0, 21.7 + PULSE_HOLD_MS, 300.0, 301.7 + PULSE_HOLD_MS]


def test_motor_speed_in_mm():
    wheel = Wheel("left", 1, port="outA", count_per_rot=360)
    ((t, speed),) = motor_speeds([(5.0, 525.0)], wheel, 43.2)
    assert (t, speed) == (5.0, pytest.approx(525 / 360 * math.pi * 43.2))


def test_pose_at():
    poses = integrate_path([(0.0, 100.0)], [(0.0, 100.0)], 100.0, 100.0)
    assert pose_at(poses, 50.0).y_mm == pytest.approx(5.0)
    assert pose_at(poses, 1e9) == poses[-1]


def test_the_whisker_script_turns_both_robots_a_quarter_left(example_runs):
    for config, runs in example_runs("MyScript").items():
        poses = runs.path()
        after_turn = pose_at(poses, 1700.0)
        assert after_turn.heading_deg == pytest.approx(180, abs=12), config
        start, hit = poses[0], pose_at(poses, 500.0)
        assert hit.y_mm - start.y_mm > 40            # drove ahead (up) before the bump
