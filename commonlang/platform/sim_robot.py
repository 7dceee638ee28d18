"""What the simulator knows of one robot, read from the <simulation> sections of its
robot kind and robot configuration files.

The kind says which inputs a scenario can drive (a digital pin, a mode of an EV3
sensor port, an echo distance sensor on two pins), under which names (its own, e.g.
left_whisker, and shared ones, e.g. bumper), and which actuators turn the wheels; pins and ports are
written as the configuration's constants, exactly as the native code uses them. The
configuration gives the geometry (wheel diameter, track width) and, for servo
and PWM wheels, the full speed. `bind_inputs` then turns a scenario into the timelines of
this robot's own inputs.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from commonlang.diagnostics import CompileError, Diagnostic, Severity, as_fields
from commonlang.robots.files import load_xml
from commonlang.robots.model import RobotConfiguration

if TYPE_CHECKING:
    from commonlang.middle.ir import Program

# an element of a robot file as lxml reads it (lxml ships no type information)
XmlElement = Any
# what an input reads at a time: true/false, a number, a colour (a name or its code)
InputValue = bool | int | float | str
# an input's timeline, bound for one robot: ((t_ms, value), ...) from t = 0
Timeline = tuple[tuple[float, InputValue], ...]


class ElementReader(Protocol):
    """What loading asks of the simulator that will run the robot (a Simulator):
    its name and the <simulation> elements it reads."""

    @property
    def name(self) -> str: ...
    @property
    def elements(self) -> frozenset[str]: ...


class ScenarioTimeline(Protocol):
    """One input's changes as a scenario file sets them (sim.scenario.Timeline)."""

    @property
    def name(self) -> str: ...
    @property
    def line(self) -> int: ...
    @property
    def points(self) -> Sequence[tuple[float, object]]: ...


class ScenarioInputs(Protocol):
    """What binding reads of a scenario (sim.scenario.Scenario): its file, and the
    timelines of each [inputs...] section by scope ("" for [inputs])."""

    @property
    def file(self) -> str: ...
    @property
    def inputs(self) -> Mapping[str, Mapping[str, ScenarioTimeline]]: ...
    @property
    def scope_lines(self) -> Mapping[str, int]: ...

# ColorSensor.color codes, so a scenario may write colour = "red"
COLOUR_CODES = ("none", "black", "blue", "green", "yellow", "red", "white", "brown")
_PORT_LITERAL = re.compile(r"^[a-z][A-Za-z0-9:._-]*$")


@dataclass(frozen=True)
class Shared:
    """A shared input name and, for a number input, what true/false mean."""

    name: str
    when_true: InputValue | None = None
    when_false: InputValue | None = None


@dataclass(frozen=True)
class SimInput:
    """One input a scenario can drive."""

    name: str
    type: str                       # boolean, number, colour
    default: InputValue
    shared: tuple[Shared, ...]
    line: int
    # Arduino: the pin and the level that means true
    pin: int | None = None
    active_low: bool = True
    # EV3: the sensor port, its driver and the mode whose value0 this input is
    port: str | None = None
    driver: str | None = None
    mode: str | None = None
    decimals: int = 0
    # an echo distance sensor (HC-SR04 and kin): the trigger and echo pins
    trigger: int | None = None
    echo: int | None = None

    def binding(self) -> str:
        """Where the input goes, for trace lines: 'pin 7 LOW=true', 'in1 TOUCH',
        'echo pin 18 (trigger 17)'."""
        if self.pin is not None:
            return f"pin {self.pin} {'LOW' if self.active_low else 'HIGH'}=true"
        if self.echo is not None:
            return f"echo pin {self.echo} (trigger {self.trigger})"
        return f"{self.port} {self.mode}"


@dataclass(frozen=True)
class Wheel:
    side: str                       # left, right
    forward: int                    # +1 / -1
    # servo wheels (Arduino)
    pin: int | None = None
    stop_us: int = 1500
    full_us: int = 200
    # motor wheels (EV3)
    port: str | None = None
    driver: str = "lego-ev3-l-motor"
    max_speed: int = 1050
    count_per_rot: int = 360
    # PWM wheels (a DC motor behind a motor driver): None where a pin is left out
    enable_pin: int | None = None
    forward_pin: int | None = None
    backward_pin: int | None = None
    # a motor of a driver chip that takes speeds as commands (I2C): which of its
    # motors, as the chip numbers them (since SDK 1.1)
    channel: int | None = None

    @property
    def pwm(self) -> bool:
        return self.channel is not None or any(
            p is not None for p in (self.enable_pin, self.forward_pin, self.backward_pin))


@dataclass
class SimRobot:
    """One target pair as the simulator sees it."""

    kind: str
    config: str
    kind_file: str
    config_file: str
    inputs: list[SimInput] = field(default_factory=list)
    wheels: dict[str, Wheel] = field(default_factory=dict)      # by side
    wheel_diameter_mm: float = 0.0
    track_width_mm: float = 0.0
    servo_full_rpm: float | None = None
    pwm_full_rpm: float | None = None

    def input_names(self) -> list[str]:
        """Every name a scenario may use for this robot: own names, then shared ones."""
        names = [i.name for i in self.inputs]
        for sim_input in self.inputs:
            names += [s.name for s in sim_input.shared if s.name not in names]
        return names


def _error(message: str, file: str, line: int | None = 0,
           notes: Sequence[str] = ()) -> CompileError:
    # every problem of a robot file's <simulation> section is one kind of problem
    return CompileError([Diagnostic(Severity.ERROR, message, str(file), line or 0,
                                    notes=tuple(notes), code="E0707")])


class _Constants:
    """Resolves a <simulation> attribute: a configuration constant or a literal."""

    def __init__(self, config: RobotConfiguration) -> None:
        self.values = {c.name: c.value for c in config.constants}
        self.config = config

    def integer(self, text: str, element: XmlElement, attribute: str, file: str) -> int:
        if re.fullmatch(r"-?\d+", text):
            return int(text)
        value = self.values.get(text)
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        raise self._missing(text, "int", element, attribute, file)

    def port(self, text: str, element: XmlElement, attribute: str, file: str) -> str:
        value = self.values.get(text)
        if isinstance(value, str):
            return value
        if _PORT_LITERAL.match(text):
            return text
        raise self._missing(text, "string", element, attribute, file)

    def _missing(self, text: str, what: str, element: XmlElement, attribute: str,
                 file: str) -> CompileError:
        return _error(f"<{element.tag} {attribute}=\"{text}\">: robot configuration "
                      f"'{self.config.name}' has no {what} constant '{text}'", file,
                      element.sourceline,
                      notes=[f"constants of {self.config.name}: "
                             f"{', '.join(sorted(self.values)) or 'none'}"])


def load_robot(program: Program, simulator: ElementReader) -> SimRobot:
    """The SimRobot of one generated program (ir.Program), as `simulator` (its
    target's, commonlang/platform/simulator.py) will run it: an element it does not read is an
    error. Raises CompileError pointing into the XML files."""
    kind, config = program.kind, program.config
    robot = SimRobot(kind.name, config.name, kind.file, config.file)
    kind_sim = load_xml(Path(kind.file)).find("simulation")
    if kind_sim is None:
        raise _error(f"robot kind '{kind.name}' has no <simulation> section, so colc sim "
                     f"cannot drive its inputs or read its wheels", kind.file,
                     notes=["see docs/simulator.md, 'Robot files'"])
    config_sim = load_xml(Path(config.file)).find("simulation")
    if config_sim is None:
        raise _error(f"robot configuration '{config.name}' has no <simulation> section "
                     f"with the robot's <geometry>", config.file,
                     notes=["see docs/simulator.md, 'Robot files'"])
    constants = _Constants(config)
    for element in kind_sim:
        if not isinstance(element.tag, str):
            continue                                    # comments
        _need_reader(simulator, program, element, kind.file)
        if element.tag == "pin-input":
            robot.inputs.append(_pin_input(element, constants, kind.file))
        elif element.tag == "sensor-input":
            robot.inputs.append(_sensor_input(element, constants, kind.file))
        elif element.tag == "servo-wheel":
            robot.wheels[element.get("side")] = Wheel(
                element.get("side"), int(element.get("forward")),
                pin=constants.integer(element.get("pin"), element, "pin", kind.file),
                stop_us=constants.integer(element.get("stop-us"), element, "stop-us",
                                          kind.file),
                full_us=constants.integer(element.get("full-us"), element, "full-us",
                                          kind.file))
        elif element.tag == "echo-distance-input":
            robot.inputs.append(_echo_distance_input(element, constants, kind.file))
        elif element.tag == "pwm-wheel":
            robot.wheels[element.get("side")] = _pwm_wheel(element, constants, kind.file)
        elif element.tag == "motor-wheel":
            robot.wheels[element.get("side")] = Wheel(
                element.get("side"), int(element.get("forward", "1")),
                port=constants.port(element.get("port"), element, "port", kind.file),
                driver=element.get("driver", "lego-ev3-l-motor"),
                max_speed=int(element.get("max-speed", "1050")),
                count_per_rot=int(element.get("count-per-rot", "360")))
    _check_ports(robot)
    geometry = config_sim.find("geometry")
    robot.wheel_diameter_mm = float(geometry.get("wheel-diameter-mm"))
    robot.track_width_mm = float(geometry.get("track-width-mm"))
    response = config_sim.find("servo-response")
    if response is not None:
        robot.servo_full_rpm = float(response.get("full-speed-rpm"))
    if any(w.pin is not None for w in robot.wheels.values()) and robot.servo_full_rpm is None:
        raise _error(f"robot configuration '{config.name}' drives servo wheels but its "
                     f"<simulation> has no <servo-response full-speed-rpm=\"...\"/>",
                     config.file, config_sim.sourceline)
    response = config_sim.find("pwm-response")
    if response is not None:
        robot.pwm_full_rpm = float(response.get("full-speed-rpm"))
    if any(w.pwm for w in robot.wheels.values()) and robot.pwm_full_rpm is None:
        raise _error(f"robot configuration '{config.name}' drives PWM wheels but its "
                     f"<simulation> has no <pwm-response full-speed-rpm=\"...\"/>",
                     config.file, config_sim.sourceline)
    return robot


def _need_reader(simulator: ElementReader, program: Program, element: XmlElement,
                 file: str) -> None:
    if element.tag not in simulator.elements:
        raise _error(f"<{element.tag}> is not read by the simulator '{simulator.name}' of "
                     f"target '{program.kind.target}' (it reads: "
                     f"{', '.join(sorted(simulator.elements)) or 'nothing'})", file,
                     element.sourceline)


def _shared(element: XmlElement, value_type: str, file: str) -> tuple[Shared, ...]:
    shared = []
    for item in element.findall("shared"):
        when_true, when_false = item.get("when-true"), item.get("when-false")
        if value_type == "boolean":
            if when_true is not None or when_false is not None:
                raise _error("<shared when-true/when-false> is only for number inputs: a "
                             "boolean input takes a shared boolean as it is", file,
                             item.sourceline)
            shared.append(Shared(item.get("name")))
            continue
        if when_true is None or when_false is None:
            raise _error(f"<shared name=\"{item.get('name')}\"> of a {value_type} input needs "
                         f"when-true and when-false: the values a shared true/false means",
                         file, item.sourceline)
        shared.append(Shared(item.get("name"), _typed(when_true, value_type, item, file),
                             _typed(when_false, value_type, item, file)))
    return tuple(shared)


def _typed(text: str, value_type: str, element: XmlElement, file: str) -> InputValue:
    """A value written in a robot file, as the input type wants it."""
    if value_type == "boolean":
        if text in ("true", "1"):
            return True
        if text in ("false", "0"):
            return False
    elif value_type == "number":
        try:
            return float(text)
        except ValueError:
            pass
    elif value_type == "colour":
        if text in COLOUR_CODES:
            return text
        if text.isdigit() and int(text) < len(COLOUR_CODES):
            return int(text)
    raise _error(f"'{text}' is not a {value_type} value", file, element.sourceline)


def _pin_input(element: XmlElement, constants: _Constants, file: str) -> SimInput:
    return SimInput(
        name=element.get("name"), type="boolean",
        default=element.get("default", "false") in ("true", "1"),
        shared=_shared(element, "boolean", file), line=element.sourceline,
        pin=constants.integer(element.get("pin"), element, "pin", file),
        active_low=element.get("active", "low") == "low")


def _sensor_input(element: XmlElement, constants: _Constants, file: str) -> SimInput:
    value_type = element.get("type", "number")
    return SimInput(
        name=element.get("name"), type=value_type,
        default=_typed(element.get("default"), value_type, element, file),
        shared=_shared(element, value_type, file), line=element.sourceline,
        port=constants.port(element.get("port"), element, "port", file),
        driver=element.get("driver"), mode=element.get("mode"),
        decimals=int(element.get("decimals", "0")))


def _echo_distance_input(element: XmlElement, constants: _Constants, file: str) -> SimInput:
    return SimInput(
        name=element.get("name"), type="number",
        default=_typed(element.get("default"), "number", element, file),
        shared=_shared(element, "number", file), line=element.sourceline,
        trigger=constants.integer(element.get("trigger"), element, "trigger", file),
        echo=constants.integer(element.get("echo"), element, "echo", file))


def _pwm_wheel(element: XmlElement, constants: _Constants, file: str) -> Wheel:
    pins: dict[str, int | None] = {}
    for attribute in ("enable", "forward-pin", "backward-pin"):
        text = element.get(attribute)
        pins[attribute] = None if text is None else \
            constants.integer(text, element, attribute, file)
    channel_text = element.get("channel")
    channel = None if channel_text is None else \
        constants.integer(channel_text, element, "channel", file)
    if all(pin is None for pin in pins.values()) and channel is None:
        raise _error(f"<pwm-wheel side=\"{element.get('side')}\"> names no pin: give its "
                     f"enable, forward-pin and/or backward-pin (or the channel of its "
                     f"driver chip)", file, element.sourceline)
    return Wheel(element.get("side"), int(element.get("forward", "1")),
                 enable_pin=pins["enable"], forward_pin=pins["forward-pin"],
                 backward_pin=pins["backward-pin"], channel=channel)


def _check_ports(robot: SimRobot) -> None:
    drivers: dict[str, SimInput] = {}
    for sim_input in robot.inputs:
        if sim_input.port is None:
            continue
        other = drivers.setdefault(sim_input.port, sim_input)
        if other.driver != sim_input.driver:
            raise _error(f"inputs '{other.name}' and '{sim_input.name}' are both on port "
                         f"{sim_input.port} but name different sensor drivers "
                         f"({other.driver}, {sim_input.driver})", robot.kind_file,
                         sim_input.line)


# ----- a scenario's inputs, for one robot ------------------------------------------

def bind_inputs(scenario: ScenarioInputs, robot: SimRobot, script_robot_names: Collection[str],
                script: str | None = None) -> dict[str, Timeline]:
    """{input name: ((t_ms, value), ...)} for every input of `robot`, defaults included.

    Per input, the most specific setting wins: [inputs."SCRIPT/CONFIG"], then
    [inputs.SCRIPT] (when `script` is given: the robots of a fleet), then
    [inputs.CONFIG], then [inputs.KIND], then [inputs]; within one of them the
    input's own name before a shared name. A name the robot does not know, in a
    section that applies to it, is an error; `script_robot_names` are the names of
    the file's targets, the only names an [inputs.NAME] section may have.
    """
    problems: list[Diagnostic] = []
    for scope, line in scenario.scope_lines.items():
        if scope and scope not in script_robot_names:
            problems.append(Diagnostic(
                Severity.ERROR, f"[inputs.{scope}] names no robot kind or configuration "
                f"of the script (its robots: {', '.join(sorted(script_robot_names))})",
                scenario.file, line, code="E0703"))
    own: tuple[str, ...] = (f"{script}/{robot.config}", script) if script else ()
    scopes = [s for s in own + (robot.config, robot.kind, "") if s in scenario.inputs]
    known = robot.input_names()
    for scope in scopes:
        for name, timeline in scenario.inputs[scope].items():
            if name not in known:
                section = f"[inputs.{scope}]" if scope else "[inputs]"
                problems.append(Diagnostic(
                    Severity.ERROR, f"{section} sets '{name}', which is not an input of "
                    f"{robot.config} (robot kind {robot.kind})", scenario.file,
                    timeline.line,
                    notes=(f"inputs of {robot.kind}: {', '.join(known) or 'none'}",
                           "an input for some robots only goes under [inputs.KIND] or "
                           "[inputs.CONFIGURATION]"), code="E0704",
                    fields=as_fields({"input": name, "known": known})))
    bound: dict[str, Timeline] = {}
    for sim_input in robot.inputs:
        points = _points_for(sim_input, scenario, scopes, problems)
        bound[sim_input.name] = points
    if problems:
        raise CompileError(problems)
    return bound


def inputs_set_by(scenario: ScenarioInputs, robot: SimRobot,
                  script: str | None = None) -> set[str]:
    """The names of the robot's inputs that a section of the scenario that applies
    to it sets (by their own or a shared name); the arena drives the others."""
    own: tuple[str, ...] = (f"{script}/{robot.config}", script) if script else ()
    tables = [scenario.inputs[s] for s in own + (robot.config, robot.kind, "")
              if s in scenario.inputs]
    return {i.name for i in robot.inputs
            if any(name in table for table in tables
                   for name in [i.name] + [s.name for s in i.shared])}


def _points_for(sim_input: SimInput, scenario: ScenarioInputs, scopes: Sequence[str],
                problems: list[Diagnostic]) -> Timeline:
    for scope in scopes:
        section = scenario.inputs[scope]
        if sim_input.name in section:
            return _convert(section[sim_input.name], sim_input, None, scenario, problems)
        for shared in sim_input.shared:
            if shared.name in section:
                return _convert(section[shared.name], sim_input, shared, scenario, problems)
    return ((0.0, sim_input.default),)


def _convert(timeline: ScenarioTimeline, sim_input: SimInput, shared: Shared | None,
             scenario: ScenarioInputs, problems: list[Diagnostic]) -> Timeline:
    points: list[tuple[float, InputValue]] = []
    for t_ms, value in timeline.points:
        converted = _value(value, sim_input, shared)
        if converted is None:
            wanted = {"boolean": "true or false", "number": "a number",
                      "colour": f"a colour ({', '.join(COLOUR_CODES)}) or 0-7"}
            if shared is not None and shared.when_true is not None:
                wanted_text = "true or false"
            else:
                wanted_text = wanted[sim_input.type]
            problems.append(Diagnostic(
                Severity.ERROR, f"input '{timeline.name}' at {t_ms:g} ms: {value!r} is not "
                f"{wanted_text} (it drives {sim_input.name} of robot kind(s) using it)",
                scenario.file, timeline.line, code="E0705"))
            return ((0.0, sim_input.default),)
        points.append((t_ms, converted))
    if points[0][0] > 0:
        points.insert(0, (0.0, sim_input.default))
    return tuple(points)


def _value(value: object, sim_input: SimInput, shared: Shared | None) -> InputValue | None:
    if shared is not None and shared.when_true is not None:
        if not isinstance(value, bool):
            return None
        return shared.when_true if value else shared.when_false
    if sim_input.type == "boolean":
        return value if isinstance(value, bool) else None
    if sim_input.type == "number":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return None
        return float(value)
    if isinstance(value, str) and value in COLOUR_CODES:
        return value
    if isinstance(value, int) and not isinstance(value, bool) and 0 <= value < len(COLOUR_CODES):
        return value
    return None


def raw_value(sim_input: SimInput, value: InputValue) -> int:
    """The integer an EV3 driver reports in value0 for `value` of this input."""
    if sim_input.type == "boolean":
        return 1 if value else 0
    if sim_input.type == "colour":
        return COLOUR_CODES.index(value) if isinstance(value, str) else int(value)
    return round(float(value) * 10.0 ** sim_input.decimals)
