"""The differential-drive model: wheel speeds over time -> the robot's path.

Each runner reports what its actuators did in their own terms (a servo pulse of
1700 us, a motor's speed in tacho counts per second); this module turns that into
wheel surface speeds in mm/s using the geometry of the robot configuration, and
integrates them exactly (piecewise-constant speeds give straight lines and arcs).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass

from commonlang.platform.sim_robot import Wheel

# a wheel's speed changes: [(t_ms, mm_per_s)], each holding until the next
SpeedChanges = list[tuple[float, float]]

# A continuous-rotation servo keeps turning for a moment after its last pulse and
# then stops; the Shield-Bot's frames are 20 ms apart, so 30 ms without a pulse
# means the program stopped sending them.
PULSE_HOLD_MS = 30.0


@dataclass(frozen=True)
class Pose:
    t_ms: float
    x_mm: float
    y_mm: float
    heading_deg: float        # 0 = +x, counter-clockwise positive


def servo_speeds(pulses: Sequence[tuple[float, float, float]], wheel: Wheel,
                 full_speed_rpm: float, wheel_diameter_mm: float) -> SpeedChanges:
    """[(t_ms, mm_per_s)] of one servo wheel from its pulses [(start_ms, end_ms, us)].

    The speed follows the pulse's offset from stop-us along a quarter sine that
    reaches full speed at full-us and stays there: steep around stop, flat towards
    full speed, like the transfer curve of a Parallax continuous-rotation servo. The
    flat end matters: a pulse also carries the few microseconds digitalWrite takes,
    and a linear curve would turn that into a steady drift. The sign is the wheel's
    `forward`; a speed holds until the next pulse or PULSE_HOLD_MS after this one.
    """
    changes: SpeedChanges = []
    current = 0.0
    for index, (start, end, width) in enumerate(pulses):
        speed = servo_speed(width, wheel, full_speed_rpm, wheel_diameter_mm)
        if speed != current:
            changes.append((start, speed))
            current = speed
        following = pulses[index + 1][0] if index + 1 < len(pulses) else None
        if current != 0.0 and (following is None or following - end > PULSE_HOLD_MS):
            changes.append((end + PULSE_HOLD_MS, 0.0))
            current = 0.0
    return changes


def servo_speed(width_us: float, wheel: Wheel, full_speed_rpm: float,
                wheel_diameter_mm: float) -> float:
    """The wheel surface speed (mm/s) one pulse of width_us sets (see servo_speeds)."""
    full_mm_s = full_speed_rpm / 60.0 * math.pi * wheel_diameter_mm
    offset = max(-1.0, min(1.0, (width_us - wheel.stop_us) / float(wheel.full_us)))
    return round(math.sin(offset * math.pi / 2) * full_mm_s * wheel.forward, 1)


def motor_speeds(speed_changes: Sequence[tuple[float, float]], wheel: Wheel,
                 wheel_diameter_mm: float) -> SpeedChanges:
    """[(t_ms, mm_per_s)] of one motor wheel from its speeds [(t_ms, counts_per_s)]."""
    mm_per_count = math.pi * wheel_diameter_mm / wheel.count_per_rot
    return [(t, counts * mm_per_count * wheel.forward) for t, counts in speed_changes]


def pwm_speeds(duty_changes: Sequence[tuple[float, float]], wheel: Wheel,
               full_speed_rpm: float, wheel_diameter_mm: float) -> SpeedChanges:
    """[(t_ms, mm_per_s)] of one PWM wheel from its effective duty cycles
    [(t_ms, -1..1)] (sim_robot.py: enable times forward minus backward)."""
    full_mm_s = full_speed_rpm / 60.0 * math.pi * wheel_diameter_mm
    # + 0.0: a stopped wheel reads 0.0, never -0.0
    return [(t, round(duty * full_mm_s * wheel.forward, 1) + 0.0) for t, duty in duty_changes]


def integrate_path(left: Sequence[tuple[float, float]], right: Sequence[tuple[float, float]],
                   track_width_mm: float, end_ms: float,
                   start: tuple[float, float, float] = (0.0, 0.0, 90.0),
                   step_ms: float = 20.0) -> list[Pose]:
    """The path [Pose] for wheel speed changes `left`/`right` [(t_ms, mm_per_s)].

    Poses are given at every speed change and at least every `step_ms`, so a plot of
    the points shows arcs as arcs.
    """
    events = sorted({t for t, _ in left} | {t for t, _ in right} | {0.0, end_ms})
    events = [t for t in events if 0.0 <= t <= end_ms]
    x, y, heading = start[0], start[1], math.radians(start[2])
    poses = [Pose(0.0, x, y, start[2])]
    speeds = {"left": 0.0, "right": 0.0}
    left_at, right_at = dict(left), dict(right)
    t = 0.0
    for next_t in events:
        while t < next_t:
            dt_ms = min(step_ms, next_t - t)
            x, y, heading = advance_pose(x, y, heading, speeds["left"], speeds["right"],
                                     track_width_mm, dt_ms / 1000.0)
            t += dt_ms
            poses.append(Pose(t, x, y, math.degrees(heading)))
        if next_t in left_at:
            speeds["left"] = left_at[next_t]
        if next_t in right_at:
            speeds["right"] = right_at[next_t]
    return poses


def advance_pose(x: float, y: float, heading: float, v_left: float, v_right: float,
                 track: float, dt: float) -> tuple[float, float, float]:
    """The pose after dt seconds at constant wheel speeds (heading in radians)."""
    v = (v_left + v_right) / 2.0
    omega = (v_right - v_left) / track
    if abs(omega) < 1e-9:
        return x + v * dt * math.cos(heading), y + v * dt * math.sin(heading), heading
    # exact arc: the robot turns about a point v/omega to its left
    radius = v / omega
    new_heading = heading + omega * dt
    x += radius * (math.sin(new_heading) - math.sin(heading))
    y -= radius * (math.cos(new_heading) - math.cos(heading))
    return x, y, new_heading


def pose_at(poses: Sequence[Pose], t_ms: float) -> Pose:
    """The pose at t_ms, interpolated between the two poses around it (they are at
    most a step apart, so a straight line between them is close enough)."""
    times = [p.t_ms for p in poses]
    index = bisect.bisect_right(times, t_ms)
    if index == 0:
        return poses[0]
    if index == len(poses):
        return poses[-1]
    before, after = poses[index - 1], poses[index]
    share = (t_ms - before.t_ms) / (after.t_ms - before.t_ms)
    return Pose(t_ms, before.x_mm + share * (after.x_mm - before.x_mm),
                before.y_mm + share * (after.y_mm - before.y_mm),
                before.heading_deg + share * (after.heading_deg - before.heading_deg))
