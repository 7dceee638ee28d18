"""The fleet's side of the shared world (world.py): which robot gets which body,
and the two calls of each lockstep step: what a robot's wheels did in it
(`world_takes`), what every robot's sensors see at its boundary (`world_senses`).

A fleet member tells its wheel speed changes through `wheels()` and takes sensor
readings through `sense(changes)` (commonlang.platform.simulator.FleetMember); one that offers
neither stands still at its start and sees only its scenario.
"""

from __future__ import annotations

import math
from collections.abc import Container, Mapping, Sequence
from typing import TYPE_CHECKING, Protocol

from commonlang.platform.sim_robot import inputs_set_by
from commonlang.sim.world import BODY_SHARE_OF_TRACK, CONTACT_MM, Body, World, sensors_of

if TYPE_CHECKING:
    from commonlang.driver import Output
    from commonlang.platform.sim_robot import SimRobot, Timeline
    from commonlang.platform.simulator import FleetMember
    from commonlang.sim.scenario import Scenario


class _FleetRobot(Protocol):
    # what this module reads of sim.fleet's FleetRobot and FleetPlan (fleet.py
    # imports this module, so it cannot be imported here)
    @property
    def name(self) -> str: ...
    @property
    def output(self) -> Output: ...
    @property
    def robot(self) -> SimRobot: ...
    @property
    def inputs(self) -> dict[str, Timeline]: ...
    @property
    def start(self) -> tuple[float, float, float]: ...
    @property
    def radius_mm(self) -> float | None: ...


class _FleetPlan(Protocol):
    @property
    def scenario(self) -> Scenario: ...
    @property
    def robots(self) -> Sequence[_FleetRobot]: ...


def body_radius(fleet_robot: _FleetRobot) -> float:
    """A robot's body in the arena: its [start] radius_mm, else 0.7 of its track."""
    return fleet_robot.radius_mm or BODY_SHARE_OF_TRACK * fleet_robot.robot.track_width_mm


def arena_world(plan: _FleetPlan) -> World | None:
    """The World of a fleet plan whose scenario has an [arena], else None."""
    arena = plan.scenario.arena
    if arena is None:
        return None
    bodies = []
    for fleet_robot in plan.robots:
        robot = fleet_robot.robot
        x_mm, y_mm, heading_deg = fleet_robot.start
        radius = body_radius(fleet_robot)
        set_by_scenario = inputs_set_by(plan.scenario, robot, fleet_robot.output.script)
        bodies.append(Body(fleet_robot.name, x_mm, y_mm, math.radians(heading_deg), radius,
                           robot.track_width_mm, sensors_of(robot, set_by_scenario)))
    return World(arena, bodies)


def initial_inputs(world: World | None, plan: _FleetPlan) -> dict[str, dict[str, Timeline]]:
    """{robot name: its bound inputs}, where the arena drives an input its reading
    at the start instead of the input's default (before any program runs)."""
    inputs = {r.name: dict(r.inputs) for r in plan.robots}
    if world is None:
        return inputs
    for name, changes in world.sense(0.0).items():
        for _, sim_input, value in changes:
            inputs[name][sim_input.name] = ((0.0, value),)
    for body in world.bodies.values():
        # the start is told by the inputs' own events (commonlang.platform.simulator.input_events)
        body.events = [e for e in body.events if e.source != "input"]
    return inputs


def overlaps(plan: _FleetPlan) -> list[tuple[str, str]]:
    """(robot name, what) for each robot whose body starts inside a wall, an
    obstacle or another robot (it can only drive out of it)."""
    world = arena_world(plan)
    if world is None:
        return []
    found = []
    for body in world.bodies.values():
        for name, closest in world.obstacles(body):
            px, py, extra = closest(body.x, body.y)
            if math.hypot(px - body.x, py - body.y) - extra - body.radius < -CONTACT_MM:
                found.append((body.name, name))
    return found


def world_takes(world: World, name: str, member: FleetMember, ended_at: float | None) -> None:
    """After a robot's step: its wheel speed changes into the world."""
    changes = member.wheels() if hasattr(member, "wheels") else None
    if changes:
        world.wheels(name, changes)
    if ended_at is not None:
        world.stop(name, ended_at)


def world_senses(world: World, members: Mapping[str, FleetMember], ended: Container[str],
                 boundary: float) -> None:
    """At a step boundary: move the world there, and hand every running robot what
    its sensors see now, to go with its next step."""
    world.advance(boundary)
    for name, changes in world.sense(boundary).items():
        member = members[name]
        if name not in ended and hasattr(member, "sense"):
            member.sense(changes)
