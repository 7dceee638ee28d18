"""`colc fleet build|flash|deploy` end to end through the installed colc: the real
avr-gcc and avrdude (against the fake Uno bootloader), real scp/ssh to a real sshd
on loopback, and a robot in the middle that fails: the run gets past it, the
others are deployed, and the summary names it."""

from __future__ import annotations

import socket

from colc_testing import ROOT, run_colc
from fake_stk500 import FakeBootloader
from firmware_testing import read_hex

MESSAGES = ROOT / "examples" / "Messages.commonlang"


def closed_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]         # nothing listens there once closed


def fleet_file(tmp_path, ssh_host, uno_port, broken_port, text_extra=""):
    remote = {name: tmp_path / f"remote-{name}" for name in ("a", "b")}
    for folder in remote.values():
        folder.mkdir()
    path = tmp_path / "fleet.toml"
    path.write_text(f"""\
[fleet]
script = "{MESSAGES}"

[broker]
url = "mqtt://127.0.0.1:1883"
username_env = "TEST_FLEET_USER"
password_env = "TEST_FLEET_PASSWORD"

[[robot]]
name = "coordinator"
target = "Coordinator/EV3_1"
host = "ev3-a.test"
user = "{ssh_host.user}"
remote_dir = "{remote['a']}"

[[robot]]
name = "broken-uno"
target = "Follower/ShieldBot1"
port = "net:127.0.0.1:{broken_port}"

[[robot]]
name = "uno"
target = "Follower/ShieldBot1"
port = "{uno_port}"

[[robot]]
name = "follower"
target = "Follower/EV3_1"
host = "ev3-b.test"
user = "{ssh_host.user}"
remote_dir = "{remote['b']}"
{text_extra}""")
    return path, remote


CREDENTIALS = {"TEST_FLEET_USER": "robots", "TEST_FLEET_PASSWORD": "pa55-w0rd"}


def test_deploy_gets_past_a_failing_robot_and_ends_with_a_summary(tmp_path, ssh_host):
    with FakeBootloader() as fake:
        path, remote = fleet_file(tmp_path, ssh_host, fake.address, closed_port())
        out = tmp_path / "out"
        result = run_colc("fleet", "deploy", path, "-o", out, env=CREDENTIALS, timeout=240)
    assert result.returncode == 1, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    progress = [line for line in lines if line.startswith("colc fleet: [")]
    assert [line.split(" (")[0] for line in progress] == [
        "colc fleet: [1/4] coordinator", "colc fleet: [2/4] broken-uno",
        "colc fleet: [3/4] uno", "colc fleet: [4/4] follower"]
    summary = lines[lines.index("colc fleet: deploy summary") + 1:]
    states = {line.split()[0]: line.split()[1] for line in summary[:4]}
    assert states == {"coordinator": "ok", "broken-uno": "FAILED", "uno": "ok",
                      "follower": "ok"}, result.stdout
    assert summary[-1] == "colc fleet: 3 of 4 robots deployed; 1 failed (broken-uno)"
    # the failure is avrdude's, told the way `colc flash` tells it
    assert "avrdude" in result.stderr and "Traceback" not in result.stderr
    # the good Uno holds exactly the firmware built for it
    built_hex = out / "uno/ArduinoShieldBot/FollowerShieldBot1/FollowerShieldBot1.ino.hex"
    image = read_hex(built_hex)
    assert bytes(fake.flash[:len(image)]) == image
    assert "uno: colc: flashed FollowerShieldBot1.ino.hex to" in result.stdout
    # each EV3 holds its own program, executable, as built for it
    for name, folder, program in (("coordinator", remote["a"], "CoordinatorEV3_1.py"),
                                  ("follower", remote["b"], "FollowerEV3_1.py")):
        copied = folder / program
        built = out / name / "LegoMindstormsEV3" / program
        assert copied.read_bytes() == built.read_bytes()
        assert copied.stat().st_mode & 0o111
        text = built.read_text()
        assert f"'{name}'" in text or f'"{name}"' in text      # its own MQTT client id
    # the secret is in no line colc printed
    assert "pa55-w0rd" not in result.stdout + result.stderr


def test_flash_handles_the_serial_robots_only(tmp_path, ssh_host):
    with FakeBootloader() as fake, FakeBootloader() as other:
        path, remote = fleet_file(tmp_path, ssh_host, fake.address, other.port)
        path.write_text(path.read_text().replace(f"net:127.0.0.1:{other.port}",
                                                 other.address))
        result = run_colc("fleet", "flash", path, "-o", tmp_path / "out", env=CREDENTIALS,
                          timeout=240)
        flashed = [bytes(f.flash[:64]) != b"\xff" * 64 for f in (fake, other)]
    assert result.returncode == 0, result.stdout + result.stderr
    assert flashed == [True, True]
    assert "colc fleet: 2 of 4 robots flashed, 2 skipped" in result.stdout
    assert not any(any(folder.iterdir()) for folder in remote.values())


def test_build_of_chosen_robots_writes_each_into_its_own_folder(tmp_path, ssh_host):
    path, _ = fleet_file(tmp_path, ssh_host, "/dev/null", 1)
    out = tmp_path / "out"
    result = run_colc("fleet", "build", path, "--robot", "follower", "--robot", "uno",
                      "-o", out, "-v", env=CREDENTIALS, timeout=240)
    assert result.returncode == 0, result.stdout + result.stderr
    assert sorted(p.name for p in out.iterdir()) == ["follower", "uno"]
    assert (out / "uno/ArduinoShieldBot/FollowerShieldBot1/FollowerShieldBot1.ino.hex").is_file()
    assert "colc fleet: 2 of 2 robots built" in result.stdout
    # -v shows each robot's own colc command, its password masked
    assert "follower: colc build " in result.stderr
    assert "-D 'MQTT_PASSWORD=***'" in result.stderr
    assert "pa55-w0rd" not in result.stdout + result.stderr


def test_an_unknown_robot_is_a_usage_error(tmp_path, ssh_host):
    path, _ = fleet_file(tmp_path, ssh_host, "/dev/null", 1)
    result = run_colc("fleet", "build", path, "--robot", "nobody", env=CREDENTIALS)
    assert result.returncode == 2
    assert "--robot nobody: the fleet has no such robot (its robots: coordinator, " \
           "broken-uno, uno, follower)" in result.stderr


def test_a_missing_credential_stops_before_any_robot(tmp_path, ssh_host):
    path, _ = fleet_file(tmp_path, ssh_host, "/dev/null", 1)
    out = tmp_path / "out"
    result = run_colc("fleet", "build", path, "-o", out,
                      env={"TEST_FLEET_USER": "robots"})
    assert result.returncode == 1
    assert f"{path}:7:16: error[E0903]: the environment variable TEST_FLEET_PASSWORD is not " \
           f"set: it holds the broker's password" in result.stderr
    assert '    7 | password_env = "TEST_FLEET_PASSWORD"' in result.stderr
    assert not out.exists()


def test_a_robot_whose_script_does_not_compile_is_reported_and_the_others_built(tmp_path):
    broken = tmp_path / "Broken.commonlang"
    broken.write_text((ROOT / "examples" / "Messages.commonlang").read_text().replace(
        "rounds++;", "rounds = rounds + undefinedThing;"))
    path = tmp_path / "fleet.toml"
    path.write_text(f"""\
[[robot]]
name = "first"
script = "{MESSAGES}"
target = "Coordinator/EV3_1"
host = "ev3.local"

[[robot]]
name = "broken"
script = "Broken.commonlang"
target = "Coordinator/EV3_1"
host = "ev3.local"

[[robot]]
name = "last"
script = "{MESSAGES}"
target = "Follower/EV3_1"
host = "ev3.local"
""")
    out = tmp_path / "out"
    result = run_colc("fleet", "build", path, "-o", out, timeout=120)
    assert result.returncode == 1
    line = next(n for n, text in enumerate(broken.read_text().splitlines(), start=1)
                if "undefinedThing" in text)
    assert f"{broken}:{line}:" in result.stderr and "undefinedThing" in result.stderr
    assert "colc fleet: 2 of 3 robots built; 1 failed (broken)" in result.stdout
    assert (out / "first/LegoMindstormsEV3/CoordinatorEV3_1.py").is_file()
    assert (out / "last/LegoMindstormsEV3/FollowerEV3_1.py").is_file()
    assert not (out / "broken").exists()        # nothing written for a failed compile


def test_the_shipped_example_builds(tmp_path):
    result = run_colc("fleet", "build", ROOT / "examples" / "fleet.toml", "-o", tmp_path,
                      env={"FLEET_MQTT_USER": "robots", "FLEET_MQTT_PASSWORD": "x"},
                      timeout=240)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "colc fleet: 3 of 3 robots built" in result.stdout
    program = (tmp_path / "coordinator/LegoMindstormsEV3/CoordinatorEV3_1.py").read_text()
    assert "192.168.1.10" in program          # the fleet's broker, as a build parameter
