"""Fleet files: the shipped example reads, and every mistake is reported at once,
each at its key or value with the line and a caret, never a traceback."""

from __future__ import annotations

import pytest
from colc_testing import ROOT, run_colc

from commonlang.diagnostics import CompileError
from commonlang.fleet.fleet_file import load_fleet

EXAMPLE = ROOT / "examples" / "fleet.toml"


def test_the_shipped_example_reads():
    fleet = load_fleet(EXAMPLE)
    assert [(r.name, r.target, r.connection) for r in fleet.robots] == [
        ("coordinator", "Coordinator/EV3_1", "ev3-coordinator.local"),
        ("uno-follower", "Follower/ShieldBot1", "/dev/ttyACM0"),
        ("ev3-follower", "Follower/EV3_1", "ev3-follower.local")]
    assert fleet.robots[0].script == ROOT / "examples" / "Messages.commonlang"
    assert (fleet.broker.host, fleet.broker.port) == ("192.168.1.10", 1883)
    assert fleet.credentials({"FLEET_MQTT_USER": "u", "FLEET_MQTT_PASSWORD": "p"}) \
        .password == "p"


def problems(tmp_path, text):
    path = tmp_path / "fleet.toml"
    path.write_text(text)
    (tmp_path / "Messages.commonlang").write_text(
        (ROOT / "examples" / "Messages.commonlang").read_text())
    with pytest.raises(CompileError) as caught:
        load_fleet(path)
    return [(d.line, d.col, d.message) for d in caught.value.diagnostics]


def test_every_mistake_at_its_place_in_the_file_s_order(tmp_path):
    found = problems(tmp_path, """\
[fleet]
script = "Messages.commonlang"

[broker]
url = "mqtt://10.0.0.2"
password = "hunter2"

[[robot]]
name = "a"
target = "Coordinator/EV3_1"
host = "ev3.local"
baud = 9600

[[robot]]
name = "a"
target = "Follower/ShieldBot1"
port = "/dev/ttyACM0"
host = "x.local"

[[robot]]
target = "Follower/EV3_1"
script = "Missing.commonlang"
colour = "red"
""")
    assert found == [
        (6, 1, "a broker password is never written in the fleet file: it comes from the "
               "environment"),
        (12, 1, "'baud' is only for serial robots (port)"),
        (15, 8, "two robots are named 'a' (the first on line 9)"),
        (18, 1, "robot 'a' has both a port and a host: a robot is either on a serial port "
                "or reached over SSH"),
        (20, 1, "this robot has no name = \"...\""),
        (20, 1, "robot '3' needs port = \"...\" (a board on a serial port) or host = \"...\" "
                "(a robot reached over SSH)"),
        (22, 10, f"no script file '{tmp_path / 'Missing.commonlang'}'"),
        (23, 1, "unknown key 'colour' in [[robot]] (known: name, script, target, port, "
                "board, baud, host, user, remote_dir, console, defines)"),
    ]


def test_a_password_in_the_url_or_the_defines_is_refused(tmp_path):
    found = problems(tmp_path, """\
[broker]
url = "mqtt://robots:hunter2@10.0.0.2"

[[robot]]
name = "a"
script = "Messages.commonlang"
target = "Coordinator/EV3_1"
host = "ev3.local"
defines = { MQTT_PASSWORD = "hunter2" }
""")
    assert [(line, message.split(":")[0]) for line, _, message in found] == [
        (2, "a password is never written in the fleet file"),
        (9, "defines.MQTT_PASSWORD")]


def test_a_scenario_file_given_by_mistake_is_named_as_one():
    scenario = ROOT / "examples" / "scenarios" / "fleet.toml"
    result = run_colc("fleet", "build", scenario)
    assert result.returncode == 1
    first = next(line for line in scenario.read_text().splitlines()
                 if line.startswith("description"))
    number = scenario.read_text().splitlines().index(first) + 1
    assert f"{scenario}:{number}:1: error[E0902]: this is a scenario file (colc sim --scenario), " \
           f"not a fleet file" in result.stderr
    assert f"{number:5d} | description" in result.stderr
    assert "      | ^~~~~~~~~~~" in result.stderr
    assert "Traceback" not in result.stderr


def test_malformed_toml_is_located(tmp_path):
    path = tmp_path / "fleet.toml"
    path.write_text('[[robot]]\nname = "a"\ntarget = \n')
    result = run_colc("fleet", "monitor", path, "--seconds", "0")
    assert result.returncode == 1
    assert f"{path}:3:10: error[E0901]: malformed fleet file (TOML): Invalid value" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_fleet_without_robots(tmp_path):
    assert problems(tmp_path, '[fleet]\nscript = "Messages.commonlang"\n') == [
        (1, 1, "a fleet file lists its robots: one [[robot]] table each (name, target, and "
               "port or host)")]


def test_an_ssh_robot_s_console_is_its_deployed_program_unless_the_file_names_one():
    from commonlang.fleet.monitor import ssh_console

    robot = load_fleet(EXAMPLE).robots[0]
    console = ssh_console(robot, "CoordinatorEV3_1.py", "robot", "/home/robot")
    assert console.argv[-2:] == ("robot@ev3-coordinator.local",
                                 "/home/robot/CoordinatorEV3_1.py")
    assert "BatchMode=yes" in console.argv       # never a password prompt in a column
    import dataclasses

    named = dataclasses.replace(robot, console="journalctl -f", user="me")
    assert ssh_console(named).argv[-2:] == ("me@ev3-coordinator.local", "journalctl -f")


def test_a_target_that_names_no_single_program_stops_before_any_robot(tmp_path):
    path = tmp_path / "fleet.toml"
    path.write_text(f"""\
[fleet]
script = "{ROOT / 'examples' / 'Messages.commonlang'}"

[[robot]]
name = "one"
target = "Follower"
host = "ev3.local"

[[robot]]
name = "two"
target = "Nobody/EV3_1"
host = "ev3.local"
""")
    out = tmp_path / "out"
    result = run_colc("fleet", "build", path, "-o", out)
    assert result.returncode == 1
    assert f"{path}:6:10: error[E0904]: robot 'one': target 'Follower' names 2 target pairs of " \
           f"Messages.commonlang; a robot runs one (choose one of: Coordinator/EV3_1, " \
           f"Follower/EV3_1, ShieldBot1)" in result.stderr
    assert f"{path}:11:10: error[E0904]: robot 'two': target 'Nobody/EV3_1' names no target pair" \
        in result.stderr
    assert '    6 | target = "Follower"' in result.stderr
    assert "      |          ^~~~~~~~~~" in result.stderr
    assert not out.exists()


def test_a_tls_broker_in_a_fleet_file(tmp_path):
    """mqtts:// with the host tools' authority (beside the fleet file) and where the
    robots find theirs; the robots' builds get TLS on (issue 22)."""
    from commonlang.fleet.commands import broker_defines
    from commonlang.fleet.fleet_file import Credentials

    (tmp_path / "Messages.commonlang").write_text(
        (ROOT / "examples" / "Messages.commonlang").read_text())
    (tmp_path / "ca.crt").write_text("-----BEGIN CERTIFICATE-----\n")
    path = tmp_path / "fleet.toml"
    path.write_text('[fleet]\nscript = "Messages.commonlang"\n\n[broker]\n'
                    'url = "mqtts://broker.example.org"\nca_file = "ca.crt"\n'
                    'robot_ca_file = "/home/robot/ca.crt"\n\n'
                    '[[robot]]\nname = "ev3"\ntarget = "Follower/EV3_1"\nhost = "ev3.local"\n')
    fleet = load_fleet(path)
    broker = fleet.broker
    assert (broker.url, broker.port, broker.tls) == ("mqtts://broker.example.org:8883", 8883,
                                                     True)
    assert broker.ca_file == str(tmp_path / "ca.crt") and not broker.insecure
    defines = broker_defines(fleet, fleet.robots[0], Credentials(),
                             {"MQTT_HOST", "MQTT_PORT", "MQTT_TLS", "MQTT_CA_FILE",
                              "MQTT_TLS_INSECURE"})
    assert defines == {"MQTT_HOST": "broker.example.org", "MQTT_PORT": "8883",
                       "MQTT_TLS": "true", "MQTT_CA_FILE": "/home/robot/ca.crt",
                       "MQTT_TLS_INSECURE": "false"}
    path.write_text(path.read_text().replace("mqtts://", "mqtt://"))
    with pytest.raises(CompileError) as caught:
        load_fleet(path)
    assert "is for TLS: use mqtts://" in caught.value.diagnostics[0].message


def test_a_tls_fleet_gives_a_wifi_shield_bot_the_hosts_authority_built_in(tmp_path):
    """The ESP8266 has no file system: its MQTT_CA_FILE is read when it is built
    (embed), so the fleet passes the fleet file's authority, not robot_ca_file; an
    EV3 of the same script still gets the path on the robot."""
    from commonlang.fleet.commands import broker_defines, declared_parameters
    from commonlang.fleet.fleet_file import Credentials

    script = tmp_path / "Mixed.commonlang"
    script.write_text((ROOT / "tests" / "mqtt" / "fixtures" / "WiFiFollower.commonlang")
                      .read_text().replace("(ESP8266ShieldBot, ShieldBotWiFi1)",
                                           "(ESP8266ShieldBot, ShieldBotWiFi1), "
                                           "(LegoMindstormsEV3, EV3_1)", 1))
    assert "(LegoMindstormsEV3, EV3_1)" in script.read_text()
    (tmp_path / "ca.crt").write_text("-----BEGIN CERTIFICATE-----\n")
    path = tmp_path / "fleet.toml"
    path.write_text('[fleet]\nscript = "Mixed.commonlang"\n\n[broker]\n'
                    'url = "mqtts://broker.example.org"\nca_file = "ca.crt"\n'
                    'robot_ca_file = "/home/robot/ca.crt"\n\n'
                    '[[robot]]\nname = "wifi"\ntarget = "ShieldBotWiFi1"\nport = "/dev/ttyUSB0"\n\n'
                    '[[robot]]\nname = "ev3"\ntarget = "EV3_1"\nhost = "ev3.local"\n')
    fleet = load_fleet(path)
    wifi, ev3 = fleet.robots
    wifi_defines = broker_defines(fleet, wifi, Credentials(),
                                  declared_parameters(script, (), wifi.target))
    ev3_defines = broker_defines(fleet, ev3, Credentials(),
                                 declared_parameters(script, (), ev3.target))
    assert wifi_defines["MQTT_CA_FILE"] == str(tmp_path / "ca.crt")
    assert ev3_defines["MQTT_CA_FILE"] == "/home/robot/ca.crt"
    assert "WIFI_SSID" not in declared_parameters(script, (), ev3.target)
