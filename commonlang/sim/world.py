"""The shared world of a fleet run (`colc sim --fleet` with an [arena] in the
scenario): walls, box obstacles and every robot's body on one floor.

Each robot is a disc (its radius from the scenario's [start] tables, else 0.7 of its
track width) driven by the same differential-drive model as a single run's path
(drive_model.advance_pose), from the wheel speeds its program sets as the run goes.
A disc cannot enter a wall, an obstacle or another robot: its wheels slip, so it
stops at the contact while it still turns on the spot.

The world sees the robots' sensors that a scenario does not set for them:
- a bumper (a boolean input named, or shared as, `bumper`) is pressed while
  something touches the disc within its sector: the front ±60°, or for a whisker
  named left/right that side of the front;
- a distance sensor (a number input `distance_cm`) reads the distance along the
  heading from the disc's edge to the first wall, obstacle or robot, in whole cm, at
  most MAX_DISTANCE_CM;
- an infrared detector (a boolean shared as `obstacle`, left/right by its name:
  ±30°) sees anything within IR_RANGE_MM of the disc's edge in its direction;
- a gyro (a number input `gyro_angle`) reads the degrees the body turned since its
  start, clockwise positive as the EV3's gyro counts them.

The fleet's coordinator drives it in lockstep: after every step it hands each
robot's wheel speed changes in (`wheels`), moves everything to the boundary
(`advance`) and asks what the sensors see there (`sense`): the changes go to the
robots with the next step, so a sensor is at most one lockstep step late. Contacts
become `world` events of the robot's trace (`contact wall 2`, `clear robot X`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Container, Iterable, Iterator
from dataclasses import dataclass, field

from commonlang.platform.drive_model import Pose, advance_pose
from commonlang.platform.sim_robot import InputValue, SimInput, SimRobot
from commonlang.platform.trace import Event, value_text

SUBSTEP_MS = 5.0            # the longest move integrated in one piece
CONTACT_MM = 1.0            # a gap this small is a touch
MAX_DISTANCE_CM = 255.0     # what an EV3's ultrasonic sensor and the Pi's read at most
IR_RANGE_MM = 200.0
BUMPER_SECTOR_DEG = 60.0
WHISKER_SECTOR = {"left": (-5.0, 75.0), "right": (-75.0, 5.0)}
IR_ANGLE_DEG = {"left": 30.0, "right": -30.0}
BODY_SHARE_OF_TRACK = 0.7

# the point of a thing nearest to a centre (x, y), and the thing's own radius there
# (0 but for another robot's disc); called with x and y only (the rest are defaults
# that bind the thing)
Closest = Callable[..., tuple[float, float, float]]


@dataclass(frozen=True)
class Arena:
    """What stands on the floor: wall segments (x1, y1, x2, y2) and box obstacles
    (x_min, y_min, x_max, y_max), in mm; `names` say what each is in the trace."""

    walls: tuple[tuple[float, float, float, float], ...] = ()
    boxes: tuple[tuple[float, float, float, float], ...] = ()
    wall_names: tuple[str, ...] = ()
    box_names: tuple[str, ...] = ()


@dataclass
class Sensor:
    sim_input: SimInput
    role: str                  # bumper | distance | infrared
    low_deg: float = 0.0       # a bumper's sector, relative to the heading
    high_deg: float = 0.0
    angle_deg: float = 0.0     # where a distance or infrared sensor looks
    value: InputValue | None = None     # what it last reported


@dataclass
class Body:
    name: str
    x: float
    y: float
    heading: float             # radians, 0 = +x, counter-clockwise
    radius: float
    track: float
    sensors: list[Sensor]
    left: float = 0.0          # wheel surface speeds, mm/s
    right: float = 0.0
    changes: list[tuple[float, str, float]] = field(default_factory=list)  # (t_ms, side, mm/s)
    poses: list[Pose] = field(default_factory=list)
    touching: set[str] = field(default_factory=set)     # what it touches now
    events: list[Event] = field(default_factory=list)
    start_heading: float = 0.0


def sensors_of(robot: SimRobot, set_by_scenario: Container[str]) -> list[Sensor]:
    """The robot's inputs the world drives (see the module's doc): those the
    scenario leaves alone."""
    sensors = []
    for sim_input in robot.inputs:
        if sim_input.name in set_by_scenario:
            continue
        names = {sim_input.name} | {s.name for s in sim_input.shared}
        side = "left" if "left" in sim_input.name else \
            "right" if "right" in sim_input.name else ""
        if sim_input.type == "boolean" and "bumper" in names:
            low, high = WHISKER_SECTOR.get(side, (-BUMPER_SECTOR_DEG, BUMPER_SECTOR_DEG))
            sensors.append(Sensor(sim_input, "bumper", low, high, value=sim_input.default))
        elif sim_input.type == "boolean" and "obstacle" in names:
            sensors.append(Sensor(sim_input, "infrared", angle_deg=IR_ANGLE_DEG.get(side, 0.0),
                                  value=sim_input.default))
        elif sim_input.type == "number" and sim_input.name == "distance_cm":
            sensors.append(Sensor(sim_input, "distance", value=sim_input.default))
        elif sim_input.type == "number" and sim_input.name == "gyro_angle":
            sensors.append(Sensor(sim_input, "gyro", value=sim_input.default))
    return sensors


class World:
    def __init__(self, arena: Arena, bodies: list) -> None:
        self.arena = arena
        self.bodies = {body.name: body for body in bodies}
        self.now = 0.0
        for body in bodies:
            body.poses.append(_pose(0.0, body))
            body.start_heading = body.heading

    # ----- what the robots do -------------------------------------------------------

    def wheels(self, name: str, changes: Iterable[tuple[float, str, float]]) -> None:
        """Wheel speed changes [(t_ms, side, mm_per_s)] a robot made (by time)."""
        body = self.bodies[name]
        for t_ms, side, speed in changes:
            body.changes.append((max(t_ms, self.now), side, speed))
        body.changes.sort(key=lambda change: change[0])

    def stop(self, name: str, t_ms: float) -> None:
        """The robot's run ended: it stands still from then on."""
        self.wheels(name, [(t_ms, "left", 0.0), (t_ms, "right", 0.0)])

    def advance(self, until_ms: float) -> None:
        """Move every robot to until_ms, in pieces of at most SUBSTEP_MS that end at
        every speed change; robots move in the fleet's order within a piece."""
        while self.now < until_ms:
            due = [c[0] for b in self.bodies.values() for c in b.changes if c[0] > self.now]
            end = min([until_ms, self.now + SUBSTEP_MS] + due)
            for body in self.bodies.values():
                while body.changes and body.changes[0][0] <= self.now:
                    _, side, speed = body.changes.pop(0)
                    setattr(body, side, speed)
            dt_s = (end - self.now) / 1000.0
            for body in self.bodies.values():
                self._move(body, dt_s)
            self.now = end
            for body in self.bodies.values():
                if body.left or body.right or body.poses[-1].t_ms < self.now - 100:
                    body.poses.append(_pose(self.now, body))

    # ----- what the robots see ------------------------------------------------------

    def sense(self, t_ms: float) -> dict[str, list[tuple[float, SimInput, InputValue]]]:
        """{robot name: [(t_ms, SimInput, value)]}: the sensors whose reading changed
        since the last call; contacts that began or ended become `world` events."""
        changes: dict[str, list[tuple[float, SimInput, InputValue]]] = {}
        for body in self.bodies.values():
            touching = self._contacts(body)
            for what in sorted(set(touching) - body.touching):
                body.events.append(Event(t_ms, "world", "contact", what))
            for what in sorted(body.touching - set(touching)):
                body.events.append(Event(t_ms, "world", "clear", what))
            body.touching = set(touching)
            for sensor in body.sensors:
                value = self._reading(body, sensor, touching)
                if value != sensor.value:
                    sensor.value = value
                    changes.setdefault(body.name, []).append((t_ms, sensor.sim_input, value))
                    body.events.append(Event(t_ms, "input", sensor.sim_input.name,
                                             f"{value_text(value)} "
                                             f"({sensor.sim_input.binding()}, arena)"))
        return changes

    def _reading(self, body, sensor, touching):
        if sensor.role == "gyro":
            return float(round(-math.degrees(body.heading - body.start_heading))) + 0.0
        if sensor.role == "bumper":
            return any(sensor.low_deg <= _relative(body, angle) <= sensor.high_deg
                       for angle in touching.values())
        distance = self._ray(body, body.heading + math.radians(sensor.angle_deg)) - body.radius
        if sensor.role == "infrared":
            return distance <= IR_RANGE_MM
        return float(min(MAX_DISTANCE_CM, max(0.0, round(distance / 10.0))))

    # ----- geometry -----------------------------------------------------------------

    def obstacles(self, body: Body) -> Iterator[tuple[str, Closest]]:
        """(name, clearance function of a centre, direction function) of everything
        but `body`."""
        for name, (x1, y1, x2, y2) in zip(self.arena.wall_names, self.arena.walls):
            yield name, (lambda x, y, s=(x1, y1, x2, y2): _closest_on_segment(x, y, *s))
        for name, box in zip(self.arena.box_names, self.arena.boxes):
            yield name, (lambda x, y, b=box: _closest_in_box(x, y, *b))
        for other in self.bodies.values():
            if other is not body:
                yield f"robot {other.name}", (lambda x, y, o=other: _closest_on_disc(x, y, o))

    def _clearance(self, body, x, y):
        clearance = math.inf
        for _, closest in self.obstacles(body):
            px, py, extra = closest(x, y)
            clearance = min(clearance, math.hypot(px - x, py - y) - extra - body.radius)
        return clearance

    def _contacts(self, body):
        """{what: direction (radians)} of everything touching the body."""
        touching = {}
        for name, closest in self.obstacles(body):
            px, py, extra = closest(body.x, body.y)
            if math.hypot(px - body.x, py - body.y) - extra - body.radius <= CONTACT_MM:
                touching[name] = math.atan2(py - body.y, px - body.x)
        return touching

    def _move(self, body, dt_s) -> None:
        if not (body.left or body.right) or dt_s <= 0:
            return
        x, y, heading = advance_pose(body.x, body.y, body.heading, body.left, body.right,
                                     body.track, dt_s)
        before = self._clearance(body, body.x, body.y)
        if self._clearance(body, x, y) < min(0.0, before):
            # blocked: as far along the move as the disc fits (it may still turn)
            low, high = 0.0, 1.0
            for _ in range(16):
                middle = (low + high) / 2
                if self._clearance(body, body.x + middle * (x - body.x),
                                   body.y + middle * (y - body.y)) >= min(0.0, before):
                    low = middle
                else:
                    high = middle
            x, y = body.x + low * (x - body.x), body.y + low * (y - body.y)
        body.x, body.y, body.heading = x, y, heading

    def _ray(self, body, angle):
        """The distance from the body's centre along `angle` to the first thing hit."""
        dx, dy = math.cos(angle), math.sin(angle)
        best = MAX_DISTANCE_CM * 10.0 + body.radius
        segments = list(self.arena.walls)
        for x1, y1, x2, y2 in self.arena.boxes:
            segments += [(x1, y1, x2, y1), (x2, y1, x2, y2), (x2, y2, x1, y2), (x1, y2, x1, y1)]
        for x1, y1, x2, y2 in segments:
            hit = _ray_segment(body.x, body.y, dx, dy, x1, y1, x2, y2)
            if hit is not None:
                best = min(best, hit)
        for other in self.bodies.values():
            if other is not body:
                hit = _ray_disc(body.x, body.y, dx, dy, other.x, other.y, other.radius)
                if hit is not None:
                    best = min(best, hit)
        return best


def _pose(t_ms, body):
    return Pose(t_ms, body.x, body.y, math.degrees(body.heading))


def _relative(body, angle):
    """A direction relative to the body's heading, in degrees from -180 to 180."""
    return (math.degrees(angle - body.heading) + 180.0) % 360.0 - 180.0


def _closest_on_segment(x, y, x1, y1, x2, y2):
    dx, dy = x2 - x1, y2 - y1
    length = dx * dx + dy * dy
    share = 0.0 if length == 0 else max(0.0, min(1.0, ((x - x1) * dx + (y - y1) * dy) / length))
    return x1 + share * dx, y1 + share * dy, 0.0


def _closest_in_box(x, y, x_min, y_min, x_max, y_max):
    return min(max(x, x_min), x_max), min(max(y, y_min), y_max), 0.0


def _closest_on_disc(x, y, other):
    return other.x, other.y, other.radius


def _ray_segment(ox, oy, dx, dy, x1, y1, x2, y2):
    ex, ey = x2 - x1, y2 - y1
    denominator = dx * ey - dy * ex
    if abs(denominator) < 1e-12:
        return None
    t = ((x1 - ox) * ey - (y1 - oy) * ex) / denominator
    u = ((x1 - ox) * dy - (y1 - oy) * dx) / denominator
    return t if t >= 0 and 0 <= u <= 1 else None


def _ray_disc(ox, oy, dx, dy, cx, cy, radius):
    fx, fy = ox - cx, oy - cy
    b = fx * dx + fy * dy
    c = fx * fx + fy * fy - radius * radius
    disc = b * b - c
    if disc < 0:
        return None
    t = -b - math.sqrt(disc)
    return t if t >= 0 else None
