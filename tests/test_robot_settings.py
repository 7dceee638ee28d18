"""A robot kind's <setting>s: every configuration is checked against the values the
kind's code is written for, at the <assign> that breaks them, before anything is
written (commonlang/robots/settings.py)."""

import re
from pathlib import Path

import pytest
from colc_testing import run_colc, SHIPPED_ROBOTS

from commonlang.robots.files import read_robot_file
from commonlang.robots.model import RobotKind

ROOT = Path(__file__).resolve().parent.parent
METAMETHODS = SHIPPED_ROBOTS
PI_ROBOTS = ROOT / "plugins" / "colc-raspberrypi" / "colc_raspberrypi" / "robots"

SCRIPT = """script Go targets (ArduinoShieldBot, ShieldBot1) {
    void loop() { MoveForward(100); }
}
"""
COLLECTION = "metamethodscollection { meta void MoveForward(int time); }\n"


def _configured(tmp_path, edit):
    """A script beside a copy of ShieldBot1.xml changed by `edit`."""
    (tmp_path / "Go.commonlang").write_text(SCRIPT + COLLECTION)
    config = (METAMETHODS / "ShieldBot1.xml").read_text()
    (tmp_path / "ShieldBot1.xml").write_text(edit(config))
    return tmp_path


def _line_of(path, text):
    return next(n for n, line in enumerate(path.read_text().splitlines(), 1) if text in line)


def test_a_queue_too_large_for_the_uno_is_an_error_at_its_assign(tmp_path):
    # found by the 100,000-input fuzz run: the queue did not fit in the board's
    # memory, and avr-g++ refused the sketch ("size of array is too large")
    folder = _configured(tmp_path, lambda x: x.replace(
        '"MQTT_QUEUE_LIMIT">4<', '"MQTT_QUEUE_LIMIT">1000<'))
    (folder / "build").mkdir()
    (folder / "build" / "keep.txt").write_text("earlier output")
    result = run_colc("build", "Go.commonlang", cwd=folder)
    assert result.returncode == 1
    line = _line_of(folder / "ShieldBot1.xml", "MQTT_QUEUE_LIMIT")
    assert f"ShieldBot1.xml:{line}: error[E0507]: constant 'MQTT_QUEUE_LIMIT' = 1000 is outside " \
           "1..8, the values robot kind 'ArduinoShieldBot' is written for" in result.stderr
    assert '<assign name="MQTT_QUEUE_LIMIT">1000</assign>' in result.stderr
    kind_line = _line_of(METAMETHODS / "ArduinoShieldBot.xml", 'setting name="MQTT_QUEUE_LIMIT"')
    assert f"ArduinoShieldBot.xml:{kind_line}: received messages held" in result.stderr
    assert "Traceback" not in result.stderr
    assert sorted(p.name for p in (folder / "build").rglob("*")) == ["keep.txt"]


def test_a_missing_setting_is_an_error_at_the_configuration(tmp_path):
    folder = _configured(tmp_path, lambda x: re.sub(r'\s*<assign name="LED_PIN">8</assign>',
                                                    "", x))
    result = run_colc("build", "Go.commonlang", cwd=folder)
    assert result.returncode == 1
    assert "ShieldBot1.xml:3: error[E0507]: robot configuration 'ShieldBot1' does not assign " \
           "'LED_PIN', which robot kind 'ArduinoShieldBot' needs (an int, 0..19)" \
           in result.stderr


def test_a_setting_of_the_wrong_type_is_an_error(tmp_path):
    folder = _configured(tmp_path, lambda x: x.replace(
        '<assign name="LED_PIN">8</assign>', '<assign name="LED_PIN" type="string">8</assign>'))
    result = run_colc("build", "Go.commonlang", cwd=folder)
    assert result.returncode == 1
    assert "constant 'LED_PIN' is a string here, but robot kind 'ArduinoShieldBot' needs " \
           "an int" in result.stderr


def test_the_edges_of_a_range_are_allowed(tmp_path):
    folder = _configured(tmp_path, lambda x: x.replace(
        '"MQTT_QUEUE_LIMIT">4<', '"MQTT_QUEUE_LIMIT">8<').replace(
        '"LED_PIN">8<', '"LED_PIN">0<'))
    assert run_colc("build", "Go.commonlang", cwd=folder).returncode == 0
    below = _configured(tmp_path, lambda x: x.replace('"MQTT_QUEUE_LIMIT">4<',
                                                      '"MQTT_QUEUE_LIMIT">0<'))
    result = run_colc("build", "Go.commonlang", cwd=below)
    assert "constant 'MQTT_QUEUE_LIMIT' = 0 is outside 1..8" in result.stderr


def test_a_string_setting_takes_only_its_values(tmp_path):
    (tmp_path / "Go.commonlang").write_text(SCRIPT.replace("ArduinoShieldBot, ShieldBot1",
                                                           "LegoMindstormsEV3, EV3_1")
                                            + COLLECTION)
    config = (METAMETHODS / "EV3_1.xml").read_text()
    (tmp_path / "EV3_1.xml").write_text(config.replace(">outA<", ">outE<"))
    result = run_colc("build", "Go.commonlang", cwd=tmp_path)
    assert result.returncode == 1
    assert "constant 'LEFT_MOTOR_PORT' = 'outE' is not one of outA, outB, outC, outD" \
           in result.stderr


def test_each_configuration_is_reported_once_however_many_pairs_use_it(tmp_path):
    script = SCRIPT + SCRIPT.replace("script Go", "script Again") + COLLECTION
    folder = _configured(tmp_path, lambda x: x.replace('"LED_PIN">8<', '"LED_PIN">99<'))
    (folder / "Go.commonlang").write_text(script)
    result = run_colc("build", "Go.commonlang", cwd=folder)
    assert result.stderr.count("constant 'LED_PIN' = 99") == 1


def test_a_kind_without_settings_leaves_its_configurations_free(tmp_path):
    # an original CommonLang robot file declares no settings: nothing to check
    kind = (METAMETHODS / "ArduinoShieldBot.xml").read_text()
    kind = re.sub(r'\s*<setting [^\n]*\n', "\n", kind)
    (tmp_path / "ArduinoShieldBot.xml").write_text(kind)
    folder = _configured(tmp_path, lambda x: x.replace('"LED_PIN">8<', '"LED_PIN">99<'))
    assert run_colc("build", "Go.commonlang", cwd=folder).returncode == 0


def _shipped():
    return [read_robot_file(path) for folder in (METAMETHODS, PI_ROBOTS)
            for path in sorted(folder.glob("*.xml"))]


@pytest.mark.parametrize("kind_name", ["ArduinoShieldBot", "ESP8266ShieldBot",
                                       "LegoMindstormsEV3", "RaspberryPi"])
def test_every_constant_a_shipped_configuration_assigns_is_a_setting_it_satisfies(kind_name):
    # a constant a kind's code uses but does not declare would escape the check
    robots = _shipped()
    kind = next(r for r in robots if isinstance(r, RobotKind) and r.name == kind_name)
    settings = {setting.name: setting for setting in kind.settings}
    configurations = [r for r in robots if getattr(r, "kind", None) == kind_name]
    assert configurations
    for config in configurations:
        assert {c.name for c in config.constants} == set(settings), config.name
        for constant in config.constants:
            setting = settings[constant.name]
            assert constant.type == setting.type, constant.name
            if setting.minimum is not None:
                assert setting.minimum <= constant.value <= setting.maximum, constant.name
            if setting.one_of:
                assert constant.value in setting.one_of, constant.name
