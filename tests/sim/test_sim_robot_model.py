"""The <simulation> sections of robot files, and how a scenario's names reach a
robot's inputs: own names, shared names (bumper), per-kind sections, and every
mistake reported at its line."""

from __future__ import annotations

import textwrap

import pytest
from colc_testing import ROOT

from commonlang.diagnostics import CompileError
from commonlang.driver import CompileOptions, compile_file
from commonlang.platform.sim_robot import bind_inputs, load_robot, raw_value
from commonlang.sim.scenario import load_scenario

MYSCRIPT = ROOT / "examples" / "MyScript.commonlang"
NAMES = {"ShieldBot1", "ArduinoShieldBot", "EV3_1", "LegoMindstormsEV3"}


@pytest.fixture(scope="module")
def robots():
    outputs = compile_file(MYSCRIPT, CompileOptions(trace=True)).outputs
    return {o.config: load_robot(o.program, o.target.simulator_plugin()) for o in outputs}


def scenario(tmp_path, text):
    path = tmp_path / "s.toml"
    path.write_text(textwrap.dedent(text))
    return load_scenario(path)


def test_shieldbot_inputs_and_wheels(robots):
    robot = robots["ShieldBot1"]
    pins = {i.name: (i.pin, i.active_low, [s.name for s in i.shared]) for i in robot.inputs}
    assert pins == {"left_whisker": (7, True, ["bumper"]), "right_whisker": (5, True, ["bumper"]),
                    "left_ir": (10, True, ["obstacle"]), "right_ir": (3, True, ["obstacle"])}
    left, right = robot.wheels["left"], robot.wheels["right"]
    assert (left.pin, left.stop_us, left.full_us, left.forward) == (13, 1500, 200, 1)
    assert (right.pin, right.forward) == (12, -1)
    assert (robot.wheel_diameter_mm, robot.track_width_mm, robot.servo_full_rpm) == \
        (66.0, 106.0, 38.0)


def test_ev3_inputs_and_wheels(robots):
    robot = robots["EV3_1"]
    ports = {i.name: (i.port, i.driver, i.mode) for i in robot.inputs}
    assert ports["touch"] == ("in1", "lego-ev3-touch", "TOUCH")
    assert ports["distance_cm"] == ("in2", "lego-ev3-us", "US-DIST-CM")
    assert ports["gyro_angle"] == ("in3", "lego-ev3-gyro", "GYRO-ANG")
    assert ports["colour"] == ("in4", "lego-ev3-color", "COL-COLOR")
    assert [(w.port, w.max_speed, w.count_per_rot) for _, w in sorted(robot.wheels.items())] \
        == [("outA", 1050, 360), ("outB", 1050, 360)]
    assert robot.input_names()[-2:] == ["bumper", "obstacle"]


def test_shared_name_drives_both_whiskers_and_the_touch_sensor(tmp_path, robots):
    s = scenario(tmp_path, """\
        [inputs]
        bumper = [[450, true], [750, false]]
        """)
    shield = bind_inputs(s, robots["ShieldBot1"], NAMES)
    ev3 = bind_inputs(s, robots["EV3_1"], NAMES)
    expected = ((0.0, False), (450.0, True), (750.0, False))   # default before the first
    assert shield["left_whisker"] == shield["right_whisker"] == expected
    assert ev3["touch"] == expected
    assert ev3["distance_cm"] == ((0.0, 255.0),)                # left alone: its default


def test_own_names_and_kind_sections_are_more_specific(tmp_path, robots):
    s = scenario(tmp_path, """\
        [inputs]
        bumper = [[0, true]]

        [inputs.ShieldBot1]
        right_whisker = false
        left_ir = true

        [inputs.LegoMindstormsEV3]
        touch = [[0, false], [100, true]]
        obstacle = [[0, false], [200, true]]
        colour = [[0, "red"], [300, 2]]
        """)
    shield = bind_inputs(s, robots["ShieldBot1"], NAMES)
    assert shield["left_whisker"] == ((0.0, True),)     # from the shared bumper
    assert shield["right_whisker"] == ((0.0, False),)   # its own name, more specific
    assert shield["left_ir"] == ((0.0, True),)
    ev3 = bind_inputs(s, robots["EV3_1"], NAMES)
    assert ev3["touch"] == ((0.0, False), (100.0, True))    # the kind's section wins
    assert ev3["distance_cm"] == ((0.0, 255.0), (200.0, 10.0))   # obstacle: when-true/false
    assert ev3["colour"] == ((0.0, "red"), (300.0, 2))


def test_raw_values_as_the_drivers_report_them(robots):
    inputs = {i.name: i for i in robots["EV3_1"].inputs}
    assert raw_value(inputs["touch"], True) == 1
    assert raw_value(inputs["distance_cm"], 12.34) == 123        # decimals="1"
    assert raw_value(inputs["colour"], "red") == 5
    assert raw_value(inputs["gyro_angle"], -90.0) == -90


def test_unknown_input_is_an_error_with_its_line(tmp_path, robots):
    s = scenario(tmp_path, """\
        description = "x"
        [inputs]
        bumper = true
        distance_cm = [[0, 10]]
        """)
    with pytest.raises(CompileError) as caught:
        bind_inputs(s, robots["ShieldBot1"], NAMES)
    (diag,) = caught.value.diagnostics
    assert (diag.file, diag.line) == (s.file, 4)
    assert diag.message == ("[inputs] sets 'distance_cm', which is not an input of ShieldBot1 "
                            "(robot kind ArduinoShieldBot)")
    assert diag.notes[0] == ("inputs of ArduinoShieldBot: left_whisker, right_whisker, left_ir, "
                             "right_ir, bumper, obstacle")
    bind_inputs(s, robots["EV3_1"], NAMES)              # the EV3 has it: fine there


def test_section_for_no_robot_of_the_script(tmp_path, robots):
    s = scenario(tmp_path, """\
        [inputs.ShieldBot2]
        bumper = true
        """)
    with pytest.raises(CompileError) as caught:
        bind_inputs(s, robots["EV3_1"], NAMES)
    assert [(d.line, d.message.split(" (")[0]) for d in caught.value.diagnostics] == \
        [(1, "[inputs.ShieldBot2] names no robot kind or configuration of the script")]


def test_value_of_the_wrong_type(tmp_path, robots):
    s = scenario(tmp_path, """\
        [inputs]
        bumper = [[0, 3]]
        obstacle = [[0, "near"]]
        """)
    with pytest.raises(CompileError) as caught:
        bind_inputs(s, robots["EV3_1"], NAMES)
    assert [(d.line, d.message) for d in caught.value.diagnostics] == [
        (2, "input 'bumper' at 0 ms: 3 is not true or false (it drives touch of robot "
            "kind(s) using it)"),
        (3, "input 'obstacle' at 0 ms: 'near' is not true or false (it drives distance_cm "
            "of robot kind(s) using it)")]


KIND = """\
<?xml version="1.0" encoding="UTF-8"?>
<robot-kind name="TinyKind" target="python_ev3">
  <metamethod name="Touching" returns="boolean">
    <doc>Always false.</doc>
    <body>return False</body>
  </metamethod>
{simulation}</robot-kind>
"""
CONFIG = """\
<?xml version="1.0" encoding="UTF-8"?>
<robot-configuration name="TinyBot" kind="TinyKind">
  <assign name="TOUCH_PORT" type="string">in1</assign>
  <assign name="TOUCH_PIN">4</assign>
{simulation}</robot-configuration>
"""
SCRIPT = """\
script Tiny targets (TinyKind, TinyBot) {
    void loop() { if (Touching()) { } }
}
metamethodscollection { meta boolean Touching(); }
"""
GEOMETRY = '  <simulation><geometry wheel-diameter-mm="40" track-width-mm="100"/></simulation>\n'


def tiny_robot(tmp_path, kind_simulation, config_simulation=GEOMETRY):
    (tmp_path / "TinyKind.xml").write_text(KIND.format(simulation=kind_simulation))
    (tmp_path / "TinyBot.xml").write_text(CONFIG.format(simulation=config_simulation))
    (tmp_path / "Tiny.commonlang").write_text(SCRIPT)
    (output,) = compile_file(tmp_path / "Tiny.commonlang", CompileOptions(trace=True)).outputs
    return load_robot(output.program, output.target.simulator_plugin())


def robot_error(tmp_path, kind_simulation, config_simulation=GEOMETRY):
    with pytest.raises(CompileError) as caught:
        tiny_robot(tmp_path, kind_simulation, config_simulation)
    diag = caught.value.diagnostics[0]
    return diag.file.rsplit("/", 1)[-1], diag.line, diag.message


def test_a_kind_without_simulation_section(tmp_path):
    assert robot_error(tmp_path, "") == (
        "TinyKind.xml", 0, "robot kind 'TinyKind' has no <simulation> section, so colc sim "
        "cannot drive its inputs or read its wheels")


def test_a_configuration_without_geometry(tmp_path):
    assert robot_error(tmp_path, "  <simulation/>\n", "")[::2] == (
        "TinyBot.xml", "robot configuration 'TinyBot' has no <simulation> section with the "
        "robot's <geometry>")


def test_a_constant_the_configuration_lacks(tmp_path):
    simulation = ('  <simulation>\n    <sensor-input name="touch" port="TOUCH_PROT" '
                  'driver="lego-ev3-touch" mode="TOUCH" type="boolean" default="false"/>\n'
                  '  </simulation>\n')
    assert robot_error(tmp_path, simulation) == (
        "TinyKind.xml", 8, '<sensor-input port="TOUCH_PROT">: robot configuration \'TinyBot\' '
        "has no string constant 'TOUCH_PROT'")


def test_an_element_the_targets_simulator_does_not_read(tmp_path):
    simulation = ('  <simulation>\n    <pin-input name="whisker" pin="TOUCH_PIN"/>\n'
                  '  </simulation>\n')
    assert robot_error(tmp_path, simulation) == (
        "TinyKind.xml", 8, "<pin-input> is not read by the simulator 'ev3dev-sysfs' of "
        "target 'python_ev3' (it reads: motor-wheel, sensor-input)")


def test_a_number_input_shared_without_values(tmp_path):
    simulation = ('  <simulation>\n    <sensor-input name="distance_cm" port="in2" '
                  'driver="lego-ev3-us" mode="US-DIST-CM" default="255">\n'
                  '      <shared name="obstacle"/>\n    </sensor-input>\n  </simulation>\n')
    assert robot_error(tmp_path, simulation) == (
        "TinyKind.xml", 9, '<shared name="obstacle"> of a number input needs when-true and '
        "when-false: the values a shared true/false means")


def test_literal_ports_and_pins(tmp_path):
    simulation = ('  <simulation>\n    <sensor-input name="touch" port="in3" '
                  'driver="lego-ev3-touch" mode="TOUCH" type="boolean" default="true"/>\n'
                  '    <motor-wheel side="left" port="outC" forward="-1"/>\n  </simulation>\n')
    robot = tiny_robot(tmp_path, simulation)
    assert (robot.inputs[0].port, robot.inputs[0].default) == ("in3", True)
    assert (robot.wheels["left"].port, robot.wheels["left"].forward) == ("outC", -1)


def test_the_schema_checks_the_section(tmp_path):
    simulation = '  <simulation>\n    <servo-wheel side="middle" pin="1"/>\n  </simulation>\n'
    file, line, message = robot_error(tmp_path, simulation)
    assert (file, line) == ("TinyKind.xml", 8)
    assert message.startswith("robot file does not match the schema")


class BoardSimulator:
    """A simulator of any board that reads the generic pin elements."""

    name = "board-pins"
    elements = frozenset({"pin-input", "echo-distance-input", "pwm-wheel"})


def pin_robot(tmp_path, kind_simulation, config_simulation):
    tiny_robot_files = tmp_path / "Tiny.commonlang"
    (tmp_path / "TinyKind.xml").write_text(KIND.format(simulation=kind_simulation))
    (tmp_path / "TinyBot.xml").write_text(CONFIG.format(simulation=config_simulation))
    tiny_robot_files.write_text(SCRIPT)
    (output,) = compile_file(tiny_robot_files, CompileOptions(trace=True)).outputs
    return load_robot(output.program, BoardSimulator())


PWM_RESPONSE = ('  <simulation><geometry wheel-diameter-mm="65" track-width-mm="120"/>'
                '<pwm-response full-speed-rpm="120"/></simulation>\n')


def test_pwm_wheels_and_an_echo_distance_sensor(tmp_path):
    simulation = ('  <simulation>\n'
                  '    <echo-distance-input name="distance_cm" trigger="17" echo="TOUCH_PIN" '
                  'default="255">\n      <shared name="obstacle" when-true="10" '
                  'when-false="255"/>\n    </echo-distance-input>\n'
                  '    <pwm-wheel side="left" enable="12" forward-pin="22" backward-pin="24"/>\n'
                  '    <pwm-wheel side="right" enable="13" backward-pin="25" forward="-1"/>\n'
                  '  </simulation>\n')
    robot = pin_robot(tmp_path, simulation, PWM_RESPONSE)
    (distance,) = robot.inputs
    assert (distance.trigger, distance.echo, distance.default, distance.type) == \
        (17, 4, 255.0, "number")
    assert distance.binding() == "echo pin 4 (trigger 17)"
    assert distance.shared[0].when_true == 10.0
    left, right = robot.wheels["left"], robot.wheels["right"]
    assert (left.enable_pin, left.forward_pin, left.backward_pin, left.forward) == \
        (12, 22, 24, 1)
    assert (right.enable_pin, right.forward_pin, right.backward_pin, right.forward) == \
        (13, None, 25, -1)
    assert left.pwm and robot.pwm_full_rpm == 120.0


def test_pwm_wheels_need_their_full_speed(tmp_path):
    simulation = '  <simulation>\n    <pwm-wheel side="left" enable="12"/>\n  </simulation>\n'
    with pytest.raises(CompileError) as caught:
        pin_robot(tmp_path, simulation, GEOMETRY)
    assert caught.value.diagnostics[0].message == (
        "robot configuration 'TinyBot' drives PWM wheels but its <simulation> has no "
        "<pwm-response full-speed-rpm=\"...\"/>")


def test_a_pwm_wheel_without_pins(tmp_path):
    simulation = '  <simulation>\n    <pwm-wheel side="left"/>\n  </simulation>\n'
    with pytest.raises(CompileError) as caught:
        pin_robot(tmp_path, simulation, PWM_RESPONSE)
    diag = caught.value.diagnostics[0]
    assert (diag.line, diag.message) == (8, '<pwm-wheel side="left"> names no pin: give its '
                                            "enable, forward-pin and/or backward-pin (or "
                                            "the channel of its driver chip)")


def test_a_pwm_wheel_of_a_driver_chip_has_its_channel(tmp_path):
    simulation = ('  <simulation>\n    <pwm-wheel side="left" channel="2" forward="-1"/>\n'
                  '  </simulation>\n')
    robot = pin_robot(tmp_path, simulation, PWM_RESPONSE)
    wheel = robot.wheels["left"]
    assert (wheel.channel, wheel.forward, wheel.pwm, wheel.enable_pin) == (2, -1, True, None)


def test_pwm_wheel_speeds_from_duty_cycles(tmp_path):
    from commonlang.platform.drive_model import pwm_speeds

    simulation = '  <simulation>\n    <pwm-wheel side="left" enable="12" forward="-1"/>\n' \
                 '  </simulation>\n'
    wheel = pin_robot(tmp_path, simulation, PWM_RESPONSE).wheels["left"]
    # 120 rpm on 65 mm wheels: 408.4 mm/s at full duty; forward="-1" mirrors it
    assert pwm_speeds([(0.0, 0.5), (100.0, -1.0), (200.0, 0.0)], wheel, 120.0, 65.0) == \
        [(0.0, -204.2), (100.0, 408.4), (200.0, 0.0)]
