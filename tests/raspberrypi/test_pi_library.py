"""The Raspberry Pi robot, installed from outside colc (plugins/colc-raspberrypi):
`colc robots` and `colc doc` list it with its package, `colc build` and `textx
generate` write its program, which compiles and drives the real gpiozero's
MockFactory pins, and its MQTT link is the EV3's, so one script talks alike on both."""

from __future__ import annotations

import ast
import json
import os
import py_compile
import re
import shutil
import subprocess
import sys

import pytest
from colc_testing import ROOT, run_colc, SHIPPED_ROBOTS
from pi_testing import PLUGIN

from commonlang.robots.files import load_xml

PI_KIND = PLUGIN / "colc_raspberrypi" / "robots" / "RaspberryPi.xml"
EV3_KIND = SHIPPED_ROBOTS / "LegoMindstormsEV3.xml"

# Drives, turns, reads its sensors and logs; then a division by zero ends it (the
# fault stops the motors first), so the real program runs to an end on its own.
DRIVE = """\
script Drive targets (RaspberryPi, ExampleRaspberryPiRobot) {
    int zero = 0;
    void loop() {
        MoveForward(40);
        TurnLeft(3);
        ReadSensors();
        if (Touching()) { Log("touched"); }
        Log("distance " + Distance());
        int stop = 1 / zero;
    }
}
metamethodscollection {
    meta void MoveForward(int time);
    meta void TurnLeft(int degrees);
    meta void ReadSensors();
    meta boolean Touching();
    meta int Distance();
    meta void Log(string text);
}
"""

# The built program under the real gpiozero, on MockFactory's PWM-capable mock pins
# (real time): the states each pin went through, and how the program ended.
HARNESS = """\
import json, runpy, sys
from gpiozero import Device
from gpiozero.pins.mock import MockFactory, MockPWMPin
Device.pin_factory = MockFactory(pin_class=MockPWMPin)
try:
    runpy.run_path(sys.argv[1], run_name="__main__")
except SystemExit as exc:
    status = exc.code
states = {pin.info.name: [s.state for s in pin.states] for pin in Device.pin_factory.pins.values()}
print(json.dumps({"status": status, "states": states}))
"""


@pytest.fixture(scope="module")
def built(pi_env, tmp_path_factory):
    folder = tmp_path_factory.mktemp("pi-build")
    (folder / "Drive.commonlang").write_text(DRIVE)
    done = run_colc("build", folder / "Drive.commonlang", "-o", folder / "out", env=pi_env)
    assert done.returncode == 0, done.stderr
    return folder / "out" / "RaspberryPi" / "DriveExampleRaspberryPiRobot.py"


def test_robots_lists_the_pi_with_its_package(pi_env, pi_site):
    done = run_colc("robots", env=pi_env)
    assert done.returncode == 0, done.stderr
    assert re.search(r"^  colc_raspberrypi\.robots  \(colc-raspberrypi 0\.1\.0; "
                     rf"{re.escape(str(pi_site))}/colc_raspberrypi/robots\)$",
                     done.stdout, re.MULTILINE)
    assert "robot kind RaspberryPi  (target python_pi; from colc_raspberrypi.robots)" \
        in done.stdout
    assert "robot configuration ExampleRaspberryPiRobot  (of RaspberryPi; from " \
           "colc_raspberrypi.robots)" in done.stdout
    for signature in ("void MoveForward(int time)", "int Distance()", "boolean Touching()",
                      "void Subscribe(string topic)", "boolean ReceivedMessage(string message)"):
        assert signature in done.stdout


def test_without_the_plugin_there_is_no_pi(tmp_path):
    import importlib.util

    if importlib.util.find_spec("colc_raspberrypi") is not None:
        pytest.skip("the Pi plug-in is installed in this environment: nothing to check")
    (tmp_path / "Drive.commonlang").write_text(DRIVE)
    done = run_colc("build", tmp_path / "Drive.commonlang", "-o", tmp_path / "out")
    assert done.returncode == 1
    assert "error[E0401]: robot kind 'RaspberryPi' not found" in done.stderr


def test_build_writes_a_python3_gpiozero_program(built):
    text = built.read_text()
    assert text.startswith("#!/usr/bin/env python3\n# generated from Drive.commonlang")
    assert "from gpiozero import Button, DigitalOutputDevice, InputDevice, PWMOutputDevice\n" \
        in text
    assert "LEFT_MOTOR_ENABLE_PIN = 12\n" in text and "ULTRASONIC_ECHO_PIN = 18\n" in text
    assert "import paho" not in text              # the script sends no messages
    py_compile.compile(str(built), doraise=True)


def test_the_program_drives_gpiozero_mock_pins(built):
    done = subprocess.run([sys.executable, "-c", HARNESS, str(built)], capture_output=True,
                          text=True, timeout=60, check=False)
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout.splitlines()[-1])
    lines = [line for line in done.stdout.splitlines()[:-1]]
    # no echo on plain mock pins (nothing answers the trigger): nothing seen
    assert lines == ["distance 255"]
    assert result["status"] == 1
    assert "Drive.commonlang:9: division by zero" in done.stderr
    states = result["states"]
    # forward at 50 % on both enable pins, then a pivot left, then stopped (the fault)
    assert states["GPIO12"] == [0.0, 0.5, 0.0, 0.5, 0.0]
    assert states["GPIO13"] == [0.0, 0.5, 0.0, 0.5, 0.0]
    assert states["GPIO22"] == [0.0, 1.0, 0.0]          # left: forward, then backward
    assert states["GPIO24"] == [0.0, 1.0, 0.0]
    assert states["GPIO23"] == [0.0, 1.0, 0.0, 1.0, 0.0]   # right: forward both times
    assert states["GPIO25"] == [0.0]
    assert states["GPIO17"][:3] == [0.0, 1.0, 0.0]      # the first ping
    assert states["GPIO27"][-1] is True                 # the bumper, pulled up: released


def test_textx_generate_writes_the_pi_program(pi_env, tmp_path):
    (tmp_path / "Drive.commonlang").write_text(DRIVE)
    # textX's own command, run by this Python (the one colc is installed in)
    done = subprocess.run([sys.executable, "-c", "from textx.cli import textx; textx()",
                           "generate", str(tmp_path / "Drive.commonlang"),
                           "--target", "python_pi", "-o", str(tmp_path / "out")],
                          capture_output=True, text=True, timeout=60, check=False,
                          env={**os.environ, **pi_env})
    assert done.returncode == 0, done.stdout + done.stderr
    assert (tmp_path / "out" / "RaspberryPi" / "DriveExampleRaspberryPiRobot.py").is_file()


def _code_of(kind_file, helper):
    """The helper's Python, docstrings left out."""
    text = next(h.text for h in load_xml(kind_file).iter("helper") if h.get("name") == helper)
    lines = [line for line in text.splitlines() if line.strip()]
    indent = min(len(line) - len(line.lstrip()) for line in lines)
    tree = ast.parse("\n".join(line[indent:] for line in lines))
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and \
                isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
            node.body = body[1:]
    return ast.dump(tree)


def test_the_mqtt_link_is_the_ev3s():
    # same topics, queueing, reconnection and timing: the one behaviour of
    # docs/language.md#same-on-every-robot.
    # Both take the link and the waits from the Python back end's service layer
    # (docs/runtime.md), so neither robot file holds a copy of its own.
    for kind in (PI_KIND, EV3_KIND):
        helpers = {h.get("name") for h in load_xml(kind).iter("helper")}
        assert not helpers & {"mqtt_link", "wait_until"}, (kind, helpers)
    pi, ev3 = load_xml(PI_KIND), load_xml(EV3_KIND)
    for name in ("StartConnection", "Subscribe", "Publish", "ReceivedMessage"):
        mine = next(m for m in pi.iter("metamethod") if m.get("name") == name)
        theirs = next(m for m in ev3.iter("metamethod") if m.get("name") == name)
        assert [(p.get("name"), p.get("type"), p.get("role")) for p in mine.iter("param")] \
            == [(p.get("name"), p.get("type"), p.get("role")) for p in theirs.iter("param")]
        assert mine.find("body").text == theirs.find("body").text


def test_doc_has_the_pi_pages(pi_env, tmp_path):
    done = run_colc("doc", "-o", tmp_path / "site", env=pi_env)
    assert done.returncode == 0, done.stderr
    index = (tmp_path / "site" / "index.html").read_text()
    assert '<a href="kind-RaspberryPi.html">RaspberryPi</a>' in index
    assert "colc-raspberrypi 0.1.0" in index
    kind = (tmp_path / "site" / "kind-RaspberryPi.html").read_text()
    assert "<code>meta int Distance();</code>" in kind
    configuration = (tmp_path / "site" / "configuration-ExampleRaspberryPiRobot.html").read_text()
    assert 'id="assign-ULTRASONIC_TRIGGER_PIN"' in configuration


@pytest.fixture(scope="module")
def examples_on_the_pi(pi_env, tmp_path_factory):
    """Every example built with a Pi target pair added to each of its scripts (and
    to the robots of a team)."""
    folder = tmp_path_factory.mktemp("pi-examples")
    for example in sorted((ROOT / "examples").glob("*.commonlang")):
        text = re.sub(r"(script \w+ targets [^{]*?)\s*\{",
                      r"\1, (RaspberryPi, ExampleRaspberryPiRobot) {", example.read_text())
        # a team (examples/Relay.commonlang) names its robots in its world too
        text = re.sub(r"(\n\s*robot [^;]*);", r"\1, ExampleRaspberryPiRobot;", text)
        (folder / example.name).write_text(text)
        done = run_colc("build", folder / example.name, "-o", folder / "out",
                        "-D", "MQTT_HOST=broker.local", env=pi_env)
        assert done.returncode == 0, done.stderr
    programs = sorted((folder / "out" / "RaspberryPi").glob("*.py"))
    assert len(programs) >= 5          # Messages has two scripts
    return programs


def test_every_example_on_the_pi_is_lint_clean_python3(examples_on_the_pi):
    programs = [str(p) for p in examples_on_the_pi]
    assert any("mqtt.Client" in p.read_text() for p in examples_on_the_pi)
    linted = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "--isolated",
                             "--select", "E,F,W", "--ignore", "F841", "--line-length", "120",
                             *programs], capture_output=True, text=True, check=False)
    assert linted.returncode == 0, linted.stdout + linted.stderr
    # Raspberry Pi OS bullseye has Python 3.9, bookworm 3.11
    command = shutil.which("vermin")
    assert command, "vermin is a test dependency (pip install '.[test]')"
    vermin = subprocess.run([command, "--no-tips", "--violations", "-t=3.9-", *programs],
                            capture_output=True, text=True, check=False)
    assert vermin.returncode == 0, vermin.stdout + vermin.stderr


def test_robots_script_matches_the_pi_against_a_script(pi_env):
    # Patrol does not target the Pi; the Pi could run all of it
    done = run_colc("robots", "--script", ROOT / "examples" / "Patrol.commonlang", env=pi_env)
    assert done.returncode == 0, done.stderr
    assert re.search(r"^ExampleRaspberryPiRobot \(RaspberryPi, from colc_raspberrypi\.robots\):"
                     r"\s+runs all of it$", done.stdout, re.MULTILINE), done.stdout
