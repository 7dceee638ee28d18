"""`colc migrate`: robot files of the original CommonLang (both generations) in
today's format, and what a build says about one it finds unmigrated.

The inputs are small files of our own in the originals' shapes
(tests/fixtures/migrate/): `original/` as MagnarGya/CommonLanguageForRobots wrote
them (C and Python kinds, configurations with helper methods and hard-coded pins),
`fork/` as JonasBacker/RobotKommunikasjonCommonlang did (MQTT, WiFi credentials in
the setup code, a Raspberry Pi robot). Each round trip is real: migrate through the
CLI, validate against the schema, build the original-style script, compile the
sketch with avr-gcc or run the EV3 program against python-ev3dev2 on a fake brick
(and, for the MQTT robot, against a real mosquitto).
"""

from __future__ import annotations

import shlex
import shutil
import sys
import threading
import time
from pathlib import Path

import pytest
from colc_testing import FIXTURES, ROOT

from commonlang.targets import available
from commonlang.cli.main import main
from commonlang.platforms.arduino import compile_sketch
from commonlang.diagnostics import CompileError
from commonlang.driver import CompileOptions, build, compile_file
from commonlang.robots.files import load_xml, read_robot_file

sys.path.insert(0, str(FIXTURES))
sys.path.insert(0, str(ROOT / "tests" / "mqtt"))
from fake_ev3_sysfs import FakeBrick, load_program
from mqtt_broker import Broker

MIGRATE = FIXTURES / "migrate"
ROBOTS = {                          # fixture folder -> (kind, configuration)
    "original/ArduinoBot": ("ArduinoBot", "ArduinoBot1"),
    "original/Ev3Bot": ("Ev3Bot", "Ev3Bot1"),
    "fork/WifiBot": ("WifiBot", "WifiBot1"),
    "fork/Ev3Mqtt": ("Ev3Mqtt", "Ev3Mqtt1"),
    "fork/PiBot": ("PiBot", "PiBot1"),
}
# made-up secrets written into the fork-style fixtures
SECRETS = ["CorridorNet-5G", "tr0ub4dor-and-3", "pl4in-broker-pass", "ev3-robot",
           "k33p-it-s3cret"]


def migrate(capsys, *args):
    """Run `colc migrate ARGS` through the real entry point: (status, out, err)."""
    status = main(["migrate", *map(str, args)])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def originals(folder):
    return sorted((MIGRATE / folder).glob("*.xml"))


def migrated(capsys, tmp_path, *folders):
    out = tmp_path / "robots"
    for folder in folders:
        status, _, err = migrate(capsys, *originals(folder), "-o", out)
        assert status == 0, err
    return out


def snapshot(folder):
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


# ----- each generation migrates and validates ------------------------------------------

@pytest.mark.parametrize("folder", sorted(ROBOTS))
def test_each_original_robot_migrates_to_files_that_validate(folder, tmp_path, capsys):
    out = migrated(capsys, tmp_path, folder)
    kind_name, config_name = ROBOTS[folder]
    assert sorted(p.name for p in out.iterdir()) == sorted([f"{config_name}.xml",
                                                            f"{kind_name}.xml"])
    kind = read_robot_file(out / f"{kind_name}.xml")       # schema-validated, then read
    config = read_robot_file(out / f"{config_name}.xml")
    assert load_xml(out / f"{kind_name}.xml").tag == "robot-kind"
    assert config.kind == kind.name == kind_name
    assert kind.metamethods and config.helpers


def test_targets_come_from_parsertype_and_imports(tmp_path, capsys):
    out = migrated(capsys, tmp_path, *ROBOTS)
    targets = {name: read_robot_file(out / f"{name}.xml").target
               for name, _ in ROBOTS.values()}
    assert targets == {"ArduinoBot": "arduino", "Ev3Bot": "python_ev3", "WifiBot": "arduino",
                       "Ev3Mqtt": "python_ev3", "PiBot": "python_pi"}


def test_bodies_keep_their_code_in_todays_spelling(tmp_path, capsys):
    out = migrated(capsys, tmp_path, "original/ArduinoBot", "original/Ev3Bot")
    arduino = read_robot_file(out / "ArduinoBot.xml")
    assert arduino.setup.text.split("\n") == [
        "pinMode(LedPin, OUTPUT);", "pinMode(LeftWhiskerPin, INPUT);",
        "pinMode(RightWhiskerPin, INPUT);", "bumps = EEPROM.read(0);", "Serial.begin(9600);"]
    assert [i.module for i in arduino.imports] == ["EEPROM.h"]
    assert arduino.metamethods["TouchingBoth"].return_type == "boolean"
    assert arduino.metamethods["Log"].params == [("string", "text")]
    assert arduino.metamethods["ReadSensors"].body.text.split("\n")[-2:] == [
        "if (touchingLeft || touchingRight) { bumps++;", "}"]
    bot1 = read_robot_file(out / "ArduinoBot1.xml")
    # each helper after the helpers it calls: C++ wants a declaration first
    assert [h.name for h in bot1.helpers] == ["pulse", "drive", "turnLeft", "whisker"]
    assert {c.name: c.value for c in bot1.constants}["LeftServoPin"] == 13
    ev3 = read_robot_file(out / "Ev3Bot.xml")
    assert ev3.metamethods["Touching"].body.text == "global touching\nreturn touching and True"
    assert ev3.metamethods["Free"].body.text == "return not touching"
    ev3_1 = read_robot_file(out / "Ev3Bot1.xml")
    helpers = {h.name: h.code.text for h in ev3_1.helpers}
    # main is a name colc's programs keep for themselves: the original's is renamed
    assert helpers["original_main"] == \
        "def original_main():\n    setup()\n    while True:\n        loop()"
    assert "main" not in helpers
    assert "    if time > 0 :\n        _sleep(time * 0.001)\n    leftMotor.stop()" in \
        helpers["run"]
    # LeftPort was the whole of a string literal: now the string constant it names
    constants = {c.name: (c.type, c.value) for c in ev3_1.constants}
    assert constants["LeftPort"] == ("string", "outA")
    assert constants["RightPort"] == ("string", "outB")
    assert "ev3.LargeMotor(LeftPort)" in ev3.setup.text


# ----- the original scripts build and run with them ---------------------------------------

@pytest.fixture(scope="module")
def core_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("core-cache")


def test_original_arduino_script_compiles_with_avr_gcc(tmp_path, capsys, core_cache):
    out = migrated(capsys, tmp_path, "original/ArduinoBot")
    script = shutil.copy(MIGRATE / "original/ArduinoBot/Avoid.commonlang", tmp_path)
    build(script, tmp_path / "build", CompileOptions(config_paths=[out]))
    result = compile_sketch(tmp_path / "build/ArduinoBot/AvoidArduinoBot1", board="uno",
                            cache_dir=core_cache)
    assert result.hex.is_file() and 1000 < result.flash_used < 32256


def test_fork_mqtt_script_compiles_for_the_arduino_with_its_secrets_from_d(
        tmp_path, capsys, core_cache):
    out = migrated(capsys, tmp_path, "fork/WifiBot")
    script = shutil.copy(MIGRATE / "fork/Mqtt.commonlang", tmp_path)
    migrated(capsys, tmp_path, "fork/Ev3Mqtt")       # the script's other robot
    with pytest.raises(CompileError) as failure:
        compile_file(script, CompileOptions(config_paths=[out], only="WifiBot1"))
    assert "needs the parameter 'WIFI_SSID': build with -D WIFI_SSID=VALUE" in str(
        [d.message for d in failure.value.diagnostics])
    defines = {"WIFI_SSID": "LabNet", "WIFI_PASSWORD": "pw-from-the-command-line",
               "MqttPassword": "x"}
    build(script, tmp_path / "build", CompileOptions(config_paths=[out], defines=defines))
    sketch = tmp_path / "build/WifiBot/MqttWifiBot1"
    text = (sketch / "MqttWifiBot1.ino").read_text()
    assert 'const char *const WIFI_PASSWORD = "pw-from-the-command-line";' in text
    assert 'const char *const MQTT_HOST = "192.168.1.4";' in text
    result = compile_sketch(sketch, board="uno", cache_dir=core_cache)
    assert result.hex.is_file()


def test_original_ev3_script_runs_against_python_ev3dev2(tmp_path, capsys):
    out = migrated(capsys, tmp_path, "original/Ev3Bot")
    script = shutil.copy(MIGRATE / "original/Ev3Bot/Bumper.commonlang", tmp_path)
    build(script, tmp_path / "build", CompileOptions(config_paths=[out]))
    brick = FakeBrick(tmp_path / "sys-class")
    with brick.installed():
        program = load_program(tmp_path / "build/Ev3Bot/BumperEv3Bot1.py", "migrated_ev3")
        program.setup()
        program.loop()                                  # free: forward 100 ms at 60 %
        assert [w.value for w in brick.writes_to("outA", "duty_cycle_sp")] == ["60"]
        assert [w.value for w in brick.writes_to("outA", "command")] == ["run-direct",
                                                                         "stop"]
        assert brick.clock.now == pytest.approx(0.1)
        brick.set_value("in1", "value0", 1)             # pressed: back 500, pivot 90 * 5
        program.loop()
        assert [w.value for w in brick.writes_to("outA", "duty_cycle_sp")] == \
            ["60", "-60", "-60"]
        assert [w.value for w in brick.writes_to("outB", "duty_cycle_sp")] == \
            ["60", "-60", "60"]
        assert brick.clock.now == pytest.approx(0.1 + 0.5 + 0.45)


def test_fork_mqtt_script_on_the_ev3_talks_to_a_real_broker(tmp_path, capsys, monkeypatch):
    """The fork's MQTT script, migrated: broker and credentials come from the
    environment (COLC_MQTT_*), never from the files; it subscribes, publishes "go",
    and turns right when told to."""
    import paho.mqtt.client as mqtt

    out = migrated(capsys, tmp_path, "fork/Ev3Mqtt", "fork/WifiBot")
    script = shutil.copy(MIGRATE / "fork/Mqtt.commonlang", tmp_path)
    build(script, tmp_path / "build", CompileOptions(config_paths=[out], only="Ev3Mqtt1"))
    broker = Broker(tmp_path / "broker-files", users={"robot": "pw1", "test": "pw2"})
    (tmp_path / "broker-files").mkdir()
    broker.start()
    try:
        for name, value in {"HOST": "127.0.0.1", "PORT": str(broker.port),
                            "USERNAME": "robot", "PASSWORD": "pw1"}.items():
            monkeypatch.setenv(f"COLC_MQTT_{name}", value)
        heard, subscribed = [], threading.Event()
        observer = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        observer.username_pw_set("test", "pw2")
        observer.on_connect = lambda c, u, f, rc, p: c.subscribe("tilPc")
        # the broker's SUBACK, not the SUBSCRIBE sent: a "go" published before the
        # subscription is in place is lost (QoS 0), as the CI check once saw
        observer.on_subscribe = lambda c, u, mid, codes, p: subscribed.set()
        observer.on_message = lambda c, u, m: heard.append(m.payload.decode())
        observer.connect("127.0.0.1", broker.port)
        observer.loop_start()
        assert subscribed.wait(5)
        brick = FakeBrick(tmp_path / "sys-class")
        with brick.installed():
            program = load_program(tmp_path / "build/Ev3Mqtt/MqttEv3Mqtt1.py", "ev3_mqtt")
            program.setup()
            program.loop()                      # subscribes, connects, publishes "go"
            deadline = time.monotonic() + 5
            while "go" not in heard and time.monotonic() < deadline:
                time.sleep(0.01)
            assert "go" in heard
            assert brick.writes_to("outA", "command") == []
            observer.publish("tilEV3", "TurnRight").wait_for_publish(5)
            deadline = time.monotonic() + 5
            while not brick.writes_to("outA", "command") and time.monotonic() < deadline:
                program.loop()
            assert [w.value for w in brick.writes_to("outA", "duty_cycle_sp")] == ["-37"]
            assert [w.value for w in brick.writes_to("outB", "duty_cycle_sp")] == ["37"]
        observer.loop_stop()
        observer.disconnect()
    finally:
        broker.stop()


def test_raspberry_pi_robot_migrates_and_says_what_target_it_needs(tmp_path, capsys):
    status, _, err = migrate(capsys, *originals("fork/PiBot"), "-o", tmp_path / "robots")
    assert status == 0
    script = shutil.copy(MIGRATE / "fork/PiMqtt.commonlang", tmp_path)
    bodies = (tmp_path / "robots/PiBot.xml").read_text()
    assert "GPIO.setup(leftMotorPwmPin, GPIO.OUT)" in bodies      # kept as it was
    if "python_pi" in available():
        build(script, tmp_path / "build", CompileOptions(config_paths=[tmp_path / "robots"]))
        return
    assert "target 'python_pi', which is not installed" in err
    assert "Raspberry Pi plug-in" in err
    with pytest.raises(CompileError) as failure:
        compile_file(script, CompileOptions(config_paths=[tmp_path / "robots"]))
    [diagnostic] = failure.value.diagnostics
    assert "asks for target 'python_pi', which colc does not have" in diagnostic.message
    assert any("Raspberry Pi plug-in" in note for note in diagnostic.notes)


# ----- secrets ---------------------------------------------------------------------------

def test_secrets_never_reach_a_migrated_file_the_report_or_a_build(tmp_path, capsys):
    out = tmp_path / "robots"
    reports = ""
    for folder in ("fork/WifiBot", "fork/Ev3Mqtt"):
        status, stdout, err = migrate(capsys, *originals(folder), "-o", out)
        assert status == 0, err
        reports += stdout + err
    texts = {p.name: p.read_text() for p in out.iterdir()}
    for secret in SECRETS:
        assert all(secret not in text for text in texts.values()), secret
        assert secret not in reports, secret
    kind = read_robot_file(out / "WifiBot.xml")
    parameters = {p.name: (p.required, p.default) for p in kind.parameters}
    assert parameters == {"WIFI_SSID": (True, None), "WIFI_PASSWORD": (True, None),
                          "MQTT_HOST": (False, "192.168.1.4"), "MqttPassword": (True, None)}
    assert "password = WIFI_PASSWORD;" in kind.setup.text
    ev3 = read_robot_file(out / "Ev3Mqtt.xml")
    assert "client.username_pw_set(MQTT_USERNAME, MQTT_PASSWORD)" in ev3.setup.text
    script = shutil.copy(MIGRATE / "fork/Mqtt.commonlang", tmp_path)
    result = compile_file(script, CompileOptions(config_paths=[out], only="Ev3Mqtt1"))
    assert all(secret not in result.outputs[0].text for secret in SECRETS)
    assert 'MQTT_PASSWORD = os.environ.get("COLC_MQTT_PASSWORD", "")' in result.outputs[0].text


def test_a_secret_left_elsewhere_in_the_file_stops_the_migration(tmp_path, capsys):
    folder = tmp_path / "old"
    folder.mkdir()
    kind = (MIGRATE / "fork/WifiBot/WifiBot.xml").read_text()
    # the password again, in a body migration has no rule for
    kind = kind.replace("Serial.begin(9600)", 'Serial.println("tr0ub4dor-and-3")')
    (folder / "WifiBot.xml").write_text(kind)
    shutil.copy(MIGRATE / "fork/WifiBot/WifiBot1.xml", folder)
    status, _, err = migrate(capsys, folder / "WifiBot.xml", folder / "WifiBot1.xml",
                             "-o", tmp_path / "robots")
    assert status == 1
    assert f"{folder / 'WifiBot.xml'}: error[E1004]: the secret on line 19 (WIFI_PASSWORD) would " \
           "still be in WifiBot.xml" in err
    assert "tr0ub4dor-and-3" not in err          # the message shows no line of the file
    assert not (tmp_path / "robots").exists()


# ----- --check, errors, nothing lost ------------------------------------------------------

def test_check_reports_what_would_change_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "robots"
    status, stdout, _ = migrate(capsys, "--check", *originals("fork/WifiBot"), "-o", out)
    assert status == 0
    assert not out.exists()
    assert f"WifiBot.xml -> would write {out / 'WifiBot.xml'}" in stdout
    assert "hard-coded WiFi passphrase -> build parameter WIFI_PASSWORD" in stdout
    assert "nothing was" in stdout
    before = snapshot(MIGRATE)
    status, stdout, _ = migrate(capsys, "--check", *originals("original/Ev3Bot"))
    assert status == 0 and snapshot(MIGRATE) == before


BROKEN = {
    "malformed": ("<robot>\n  <setup>\n    <parsertype>C</parsertype>\n  </setp>\n</robot>\n",
                  4, 10, "malformed XML"),
    "unknown parsertype": ("<robot>\n  <setup>\n    <parsertype>Java</parsertype>\n"
                           "  </setup>\n</robot>\n", 3, 17, "unknown <parsertype> 'Java'"),
    # (the earliest files had no <parsertype>: their <extension> .ino or .py says it)
    "no parsertype": ("<robot>\n  <setup>\n    <extension>.cpp</extension>\n  </setup>\n"
                      "</robot>\n", 2, 3, "has no <parsertype> in its <setup> (C or Python), "
                      "nor an <extension> of .ino or .py"),
    "parameter type": ("<robot>\n  <setup><parsertype>C</parsertype></setup>\n"
                       "  <metamethods>\n    <Go parameter=\"float speed\" return=\"void\">"
                       "go(speed)</Go>\n  </metamethods>\n</robot>\n", 4, 20,
                       "parameter type 'float' is none of int, boolean, string"),
    "parameter shape": ("<robot>\n  <setup><parsertype>C</parsertype></setup>\n"
                        "  <metamethods>\n    <Go parameter=\"speed\" return=\"void\">"
                        "go(speed)</Go>\n  </metamethods>\n</robot>\n", 4, 20,
                        "parameter 'speed' of metamethod 'Go' is not 'type name'"),
    "not original": ("<robots>\n  <robot/>\n</robots>\n", 1, 1, "its root is <robots>"),
    "already today's": ('<robot-configuration name="Broken" kind="X"/>\n', 1, 1,
                        "already a colc robot file"),
    "assignments in a kind": ("<robot>\n  <setup><parsertype>C</parsertype></setup>\n"
                              "  <assignments><Led value=\"8\"/></assignments>\n</robot>\n",
                              3, 3, "has <assignments>, which the original compiler read "
                              "only from configuration files"),
    "extension": ("<robot>\n  <setup>\n    <parsertype>Python</parsertype>\n"
                  "    <extension>.ino</extension>\n  </setup>\n</robot>\n", 4, 16,
                  "<extension> '.ino' does not go with parsertype Python"),
}
# the code each of them is reported with
CODES = {"malformed": "E0411", "unknown parsertype": "E1007", "no parsertype": "E1007",
         "parameter type": "E1005", "parameter shape": "E1007", "not original": "E1006",
         "already today's": "E1006", "assignments in a kind": "E1007", "extension": "E1007"}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_file_it_cannot_understand_gets_a_located_error(case, tmp_path, capsys):
    text, line, col, message = BROKEN[case]
    code = CODES[case]
    path = tmp_path / "Broken.xml"
    path.write_text(text)
    status, _, err = migrate(capsys, path, "-o", tmp_path / "robots")
    assert status == 1
    first = err.split("\n")
    assert first[0].startswith(f"{path}:{line}:{col}: error[{code}]: "), err
    assert message in first[0]
    assert first[1].strip().startswith(f"{line} |")         # the offending line
    assert first[2].strip().startswith("|") and "^" in first[2]   # and a caret
    assert not (tmp_path / "robots").exists()


def test_a_configuration_without_its_kind_is_told_how_to_name_it(tmp_path, capsys):
    path = tmp_path / "Lonely1.xml"
    path.write_text("<assignments>\n  <LedPin value=\"8\"/>\n</assignments>\n")
    status, _, err = migrate(capsys, path, "-o", tmp_path / "robots")
    assert status == 1
    assert f"{path}:1:1: error[E1005]: cannot tell which robot kind configuration 'Lonely1' " \
           "belongs to" in err
    assert "--kind KIND" in err
    # the earliest shape (a bare <assignments>) with --kind and its kind's file beside
    shutil.copy(MIGRATE / "original/ArduinoBot/ArduinoBot.xml", tmp_path)
    status, _, err = migrate(capsys, path, "--kind", "ArduinoBot", "-o", tmp_path / "robots")
    assert status == 0, err
    config = read_robot_file(tmp_path / "robots/Lonely1.xml")
    assert (config.kind, [(c.name, c.value) for c in config.constants]) == \
        ("ArduinoBot", [("LedPin", 8)])


def test_a_failed_migration_leaves_everything_on_disk_as_it_was(tmp_path, capsys):
    out = tmp_path / "robots"
    out.mkdir()
    (out / "ArduinoBot.xml").write_text("an older migration, kept\n")
    (out / "notes.txt").write_text("mine\n")
    broken = tmp_path / "Broken.xml"
    broken.write_text("<robot>\n  <setup><parsertype>Lisp</parsertype></setup>\n</robot>\n")
    before = snapshot(out)
    status, _, _ = migrate(capsys, *originals("original/ArduinoBot"), broken, "-o", out)
    assert status == 1
    assert snapshot(out) == before                  # nothing replaced, no temporary files


def test_in_place_migration_keeps_each_original_byte_for_byte(tmp_path, capsys):
    folder = tmp_path / "robot"
    shutil.copytree(MIGRATE / "original/Ev3Bot", folder)
    before = {p.name: p.read_bytes() for p in folder.glob("*.xml")}
    status, stdout, err = migrate(capsys, *sorted(folder.glob("*.xml")), "-o", folder)
    assert status == 0, err
    for name, data in before.items():
        assert (folder / f"{name}.orig").read_bytes() == data
        assert load_xml(folder / name).tag.startswith("robot-")
    assert "original Ev3Bot.xml kept as" in stdout
    # once more: the files are today's now, and nothing is replaced
    status, _, err = migrate(capsys, *sorted(folder.glob("*.xml")), "-o", folder)
    assert status == 1 and "is already a colc robot file" in err


# ----- an original file found by a build ------------------------------------------------

def test_an_original_file_next_to_a_script_gets_the_migrate_command(tmp_path, monkeypatch):
    folder = tmp_path / "project"
    shutil.copytree(MIGRATE / "original/ArduinoBot", folder)
    monkeypatch.chdir(folder)
    with pytest.raises(CompileError) as failure:
        compile_file(folder / "Avoid.commonlang")
    diagnostics = failure.value.diagnostics
    assert sorted(Path(d.file).name for d in diagnostics) == ["ArduinoBot.xml", "ArduinoBot1.xml"]
    for diagnostic in diagnostics:
        assert "is a robot file of the original CommonLang (root <robot>)" in \
            diagnostic.message
        assert "schema" not in diagnostic.message
        assert (diagnostic.line, diagnostic.col) != (0, 0)
    note = diagnostics[0].notes[0]
    command = note.split(": ", 1)[1]
    assert command == "colc migrate ArduinoBot.xml ArduinoBot1.xml -o ."
    # the hint's command, as given, makes the script build
    assert main(shlex.split(command)[1:]) == 0
    assert compile_file(folder / "Avoid.commonlang").outputs


def test_python_kind_warnings_point_at_their_line(tmp_path, capsys):
    """An ev3dev 1.x name with no python-ev3dev2 place, and a body that is not
    Python 3, are kept with a warning at their line; --target settles a kind that
    imports neither ev3dev nor RPi.GPIO."""
    kind = tmp_path / "Old.xml"
    kind.write_text(
        "<robot>\n  <setup>\n    <parsertype>Python</parsertype>\n"
        "    <globalvariables><e name=\"ev3dev.ev3 as ev3\" type=\"import\"/>"
        "</globalvariables>\n  </setup>\n  <metamethods>\n"
        "    <Show parameter=\"string s\" return=\"void\">ev3.Screen().draw(s)</Show>\n"
        "    <Say parameter=\"string s\" return=\"void\">\n      print 'said', s\n    </Say>\n"
        "  </metamethods>\n</robot>\n")
    status, _, err = migrate(capsys, kind, "-o", tmp_path / "robots")
    assert status == 0, err
    assert f"{kind}:1:1: warning[W1003]: ev3.Screen (python-ev3dev 1.x) has no python-ev3dev2 " \
           "counterpart" in err
    assert f"{kind}:9:7: warning[W1002]: 'Say' is not valid Python 3 here" in err
    plain = tmp_path / "Plain.xml"
    plain.write_text("<robot>\n  <setup>\n    <parsertype>Python</parsertype>\n  </setup>\n"
                     "  <metamethods><Go parameter=\"\" return=\"void\">pass</Go></metamethods>\n"
                     "</robot>\n")
    status, _, err = migrate(capsys, plain, "-o", tmp_path / "robots")
    assert status == 1 and "cannot tell which robot the Python kind 'Plain' is for" in err
    status, _, err = migrate(capsys, plain, "--target", "python_ev3", "-o", tmp_path / "robots")
    assert status == 0, err
    assert read_robot_file(tmp_path / "robots/Plain.xml").target == "python_ev3"


def test_colc_robots_warns_about_an_original_file_in_a_folder(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "old"
    shutil.copytree(MIGRATE / "original/ArduinoBot", folder)
    monkeypatch.chdir(tmp_path)
    assert main(["robots", "--config-path", str(folder)]) == 0
    captured = capsys.readouterr()
    assert "old/ArduinoBot1.xml:4:1: warning[E0408]: 'ArduinoBot1.xml' is a robot file of the " \
           "original CommonLang" in captured.err
    assert "colc migrate old/ArduinoBot.xml old/ArduinoBot1.xml -o old" in captured.err
    assert "robot kind ArduinoBot " not in captured.out


def test_an_element_the_original_did_not_have_is_left_out_with_a_warning(tmp_path, capsys):
    folder = tmp_path / "old"
    shutil.copytree(MIGRATE / "original/ArduinoBot", folder)
    config = folder / "ArduinoBot1.xml"
    config.write_text(config.read_text().replace("\t<assignments>",
                                                 "\t<notes>wired in 2016</notes>\n\t<assignments>"))
    status, _, err = migrate(capsys, folder / "ArduinoBot.xml", config, "-o", tmp_path / "new")
    assert status == 0, err
    assert f"{config}:26:2: warning[W1004]: <notes> is not part of an original robot " \
           "configuration file; it is left out" in err


# ----- the earliest files, and a folder of several kinds ------------------------------

EARLIEST = MIGRATE / "earliest"
EARLIEST_FILES = [EARLIEST / name for name in ("EarlyBot.xml", "EarlyBot1(standard).xml",
                                               "EarlyPy.xml", "EarlyPy1(standard).xml")]


def test_the_earliest_files_need_a_script_to_pair_bare_assignments_with_their_kinds(
        tmp_path, capsys):
    # two kinds in one run, each configuration only <assignments>: nothing in them says
    # C or Python, and the kinds' files were given, so the note does not ask for them
    status, _, err = migrate(capsys, *EARLIEST_FILES, "-o", tmp_path / "robots")
    assert status == 1
    assert "cannot tell which robot kind configuration 'EarlyBot1' belongs to: more than " \
           "one robot kind is in its folder (EarlyBot, EarlyPy)" in err
    assert "name it: --script SCRIPT.commonlang (its target pairs pair them) or --kind " \
           "KIND\n" in err
    assert not (tmp_path / "robots").exists()


def test_the_earliest_files_migrate_with_the_script_and_build_for_both_robots(
        tmp_path, capsys, core_cache):
    """No <parsertype> (the <extension> says it), helper <methods> in the kind,
    configurations named Config(standard).xml with a bare <assignments>, Python globals
    declared "TYPE name" and assigned in setup without `global`."""
    out = tmp_path / "robots"
    status, report, err = migrate(capsys, *EARLIEST_FILES, "--script",
                                  EARLIEST / "Early.commonlang", "-o", out)
    assert status == 0, err
    assert sorted(p.name for p in out.iterdir()) == ["EarlyBot.xml", "EarlyBot1.xml",
                                                     "EarlyPy.xml", "EarlyPy1.xml"]
    assert "target arduino, board uno" in report and "target python_ev3" in report
    assert "TouchSensor touch -> touch = None" in report
    assert "setup: 'global touch' added" in report
    assert read_robot_file(out / "EarlyBot1.xml").kind == "EarlyBot"
    assert read_robot_file(out / "EarlyPy1.xml").kind == "EarlyPy"
    script = shutil.copy(EARLIEST / "Early.commonlang", tmp_path)
    build(script, tmp_path / "build", CompileOptions(config_paths=[out]))
    result = compile_sketch(tmp_path / "build/EarlyBot/EarlyEarlyBot1", board="uno",
                            cache_dir=core_cache)
    assert result.hex.is_file()
    brick = FakeBrick(tmp_path / "sys-class")            # a touch sensor on in1
    with brick.installed():
        program = load_program(tmp_path / "build/EarlyPy/EarlyEarlyPy1.py", "earliest_ev3")
        program.setup()
        assert program.touch is not None            # setup() set the global, not a local
        assert program.Touching() is False
        brick.set_value("in1", "value0", 1)
        assert program.Touching() is True


def test_a_folder_of_two_kinds_pairs_configurations_by_their_language(tmp_path, capsys):
    folder = tmp_path / "src"
    folder.mkdir()
    for name in ("ArduinoBot", "Ev3Bot"):
        for path in originals(f"original/{name}"):
            shutil.copy(path, folder)
    status, _, err = migrate(capsys, *sorted(folder.glob("*.xml")), "-o", tmp_path / "robots")
    assert status == 0, err
    assert read_robot_file(tmp_path / "robots/ArduinoBot1.xml").kind == "ArduinoBot"
    assert read_robot_file(tmp_path / "robots/Ev3Bot1.xml").kind == "Ev3Bot"
