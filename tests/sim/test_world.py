"""The arena's geometry (sim/world.py) without any robot program: bodies driven by
wheel speeds, stopped by walls, boxes and each other; bumpers by their sectors,
distance and infrared sensors by their rays."""

from __future__ import annotations

import math

import pytest

from commonlang.platform.sim_robot import Shared, SimInput
from commonlang.sim.world import Arena, Body, World, sensors_of

BUMPER = SimInput("touch", "boolean", False, (Shared("bumper"),), 1)
LEFT = SimInput("left_whisker", "boolean", False, (Shared("bumper"),), 1)
RIGHT = SimInput("right_whisker", "boolean", False, (Shared("bumper"),), 1)
DISTANCE = SimInput("distance_cm", "number", 255.0, (Shared("obstacle", 10.0, 255.0),), 1)
LEFT_IR = SimInput("left_ir", "boolean", False, (Shared("obstacle"),), 1)
BOX = Arena(walls=((0.0, 0.0, 1000.0, 0.0), (1000.0, 0.0, 1000.0, 500.0),
                   (1000.0, 500.0, 0.0, 500.0), (0.0, 500.0, 0.0, 0.0)),
            wall_names=("edge south", "edge east", "edge north", "edge west"))


class Robot:
    def __init__(self, *inputs):
        self.inputs = list(inputs)


def body(name, x, y, heading_deg, *inputs, radius=50.0):
    return Body(name, x, y, math.radians(heading_deg), radius, 100.0,
                sensors_of(Robot(*inputs), set()))


def readings(world, t_ms=0.0):
    return {(name, i.name): v for name, changes in world.sense(t_ms).items()
            for _, i, v in changes}


def test_a_robot_drives_to_the_wall_and_stops_there():
    world = World(BOX, [body("A", 500, 250, 0, BUMPER, DISTANCE)])
    assert readings(world) == {("A", "distance_cm"): 45.0}     # 500 mm less its body
    world.wheels("A", [(0.0, "left", 200.0), (0.0, "right", 200.0)])
    world.advance(1000.0)
    a = world.bodies["A"]
    assert (a.x, a.y) == pytest.approx((700.0, 250.0))
    world.advance(3000.0)
    assert a.x == pytest.approx(950.0, abs=0.01)             # the disc against the wall
    assert readings(world, 3000.0) == {("A", "touch"): True, ("A", "distance_cm"): 0.0}
    assert [(e.name, e.detail) for e in a.events if e.source == "world"] == \
        [("contact", "edge east")]
    # backing off clears it
    world.wheels("A", [(3000.0, "left", -200.0), (3000.0, "right", -200.0)])
    world.advance(3100.0)
    assert readings(world, 3100.0) == {("A", "touch"): False, ("A", "distance_cm"): 2.0}
    assert [e.name for e in a.events if e.source == "world"][-1] == "clear"


def test_turning_against_a_wall_is_allowed():
    world = World(BOX, [body("A", 950, 250, 0, BUMPER)])
    world.wheels("A", [(0.0, "left", 100.0), (0.0, "right", -100.0)])
    world.advance(500.0)
    a = world.bodies["A"]
    assert (a.x, a.y) == pytest.approx((950.0, 250.0))
    assert math.degrees(a.heading) == pytest.approx(-57.3, abs=0.1)


def test_a_gyro_counts_the_turn_clockwise():
    gyro = SimInput("gyro_angle", "number", 0.0, (), 1)
    world = World(BOX, [body("A", 500, 250, 90, gyro)])
    assert readings(world) == {}                         # 0 at the start, its default
    world.wheels("A", [(0.0, "left", 100.0), (0.0, "right", -100.0)])
    world.advance(500.0)                                 # 1 rad clockwise
    assert readings(world, 500.0) == {("A", "gyro_angle"): 57.0}


def test_whiskers_by_side_and_robots_in_the_way():
    # B stands ahead and to the left of A: only A's left whisker touches it
    a = body("A", 300, 250, 0, LEFT, RIGHT, LEFT_IR)
    b = body("B", 300 + 100 * math.cos(math.radians(40)),
             250 + 100 * math.sin(math.radians(40)), 180, DISTANCE)
    world = World(Arena(), [a, b])
    found = readings(world)
    assert found[("A", "left_whisker")] is True
    assert ("A", "right_whisker") not in found            # still its default, false
    assert found[("A", "left_ir")] is True                 # B is within 200 mm, 30° left
    # B looks west along y = 314, 64 mm off A's centre: past A's 50 mm body, and no
    # wall: its default, 255 cm, stays
    assert ("B", "distance_cm") not in found
    # turned to face A's centre, it reads the gap between the bodies
    b.heading = math.atan2(250 - b.y, 300 - b.x)
    assert readings(world, 10.0)[("B", "distance_cm")] == 0.0


def test_two_robots_meet_head_on_and_neither_passes():
    a, b = body("A", 100, 250, 0, BUMPER), body("B", 600, 250, 180, BUMPER)
    world = World(BOX, [a, b])
    world.wheels("A", [(0.0, "left", 300.0), (0.0, "right", 300.0)])
    world.wheels("B", [(0.0, "left", 300.0), (0.0, "right", 300.0)])
    world.advance(2000.0)
    assert b.x - a.x == pytest.approx(100.0, abs=0.01)
    assert readings(world, 2000.0) == {("A", "touch"): True, ("B", "touch"): True}


def test_a_box_and_a_late_speed_change():
    world = World(Arena(boxes=((400.0, 200.0, 500.0, 300.0),),
                        box_names=("obstacle 1",)), [body("A", 100, 250, 0, BUMPER)])
    world.advance(100.0)
    # a change the robot reports after the world moved past it applies from now
    world.wheels("A", [(50.0, "left", 500.0), (50.0, "right", 500.0)])
    world.advance(600.0)
    assert world.bodies["A"].x == pytest.approx(350.0, abs=0.01)
    world.sense(600.0)
    assert world.bodies["A"].events[0].detail == "obstacle 1"
