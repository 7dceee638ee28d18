"""`colc flash --target ExampleRaspberryPiRobot --host ...`: the program goes to the
Pi over scp/ssh. A stand-in Raspberry Pi (stand-in `scp` and `ssh` first on PATH,
whose "Pi" is a folder here: scp copies into it, ssh runs the command there) takes
the copy; the failures come from the real OpenSSH client against addresses on this
machine only (a .invalid name never resolves, a closed loopback port refuses), and
are explained in a Pi's terms."""

from __future__ import annotations

import os
import shutil
import socket
import stat

import pytest
from colc_testing import run_colc

SCRIPT = """\
script Hello targets (RaspberryPi, ExampleRaspberryPiRobot) {
    void loop() { Log("hello"); Delay(1000); }
}
metamethodscollection {
    meta void Log(string text);
    meta void Delay(int time);
}
"""

# `scp [options] FILE user@host:/path` copies FILE to PI_ROOT/path; `ssh [options]
# user@host COMMAND...` runs COMMAND with every absolute path under PI_ROOT. Each
# call is logged, one argument a line.
STAND_IN_SCP = """\
#!/bin/sh
for arg in "$@"; do echo "$arg"; done >> "{log}"; echo -- >> "{log}"
while [ $# -gt 2 ]; do shift; done
cp "$1" "{root}${{2#*:}}"
"""
STAND_IN_SSH = """\
#!/bin/sh
for arg in "$@"; do echo "$arg"; done >> "{log}"; echo -- >> "{log}"
while [ "${{1#-}}" != "$1" ]; do
    case "$1" in -o) shift 2 ;; *) shift ;; esac
done
shift
command="$1"; shift
for arg in "$@"; do
    case "$arg" in /*) set -- "$@" "{root}$arg" ;; *) set -- "$@" "$arg" ;; esac
    shift
done
exec "$command" "$@"
"""


@pytest.fixture
def script(tmp_path):
    path = tmp_path / "Hello.commonlang"
    path.write_text(SCRIPT)
    return path


@pytest.fixture
def stand_in_pi(tmp_path):
    """(PATH with the stand-in tools first, the folder standing for the Pi's /)."""
    root = tmp_path / "pi"
    (root / "home" / "pi").mkdir(parents=True)
    bin_dir = tmp_path / "stand-in-bin"
    bin_dir.mkdir()
    for name, text in (("scp", STAND_IN_SCP), ("ssh", STAND_IN_SSH)):
        tool = bin_dir / name
        tool.write_text(text.format(log=bin_dir / f"{name}.log", root=root))
        tool.chmod(0o755)
    return f"{bin_dir}{os.pathsep}{os.environ['PATH']}", root, bin_dir


def test_flash_copies_the_program_to_the_pi(pi_env, script, tmp_path, stand_in_pi):
    path, root, bin_dir = stand_in_pi
    done = run_colc("flash", script, "--target", "ExampleRaspberryPiRobot", "-o",
                    tmp_path / "out", "--host", "robot-pi.local", env={**pi_env, "PATH": path})
    assert done.returncode == 0, done.stderr
    assert "colc: copied HelloExampleRaspberryPiRobot.py to " \
           "pi@robot-pi.local:/home/pi/HelloExampleRaspberryPiRobot.py" in done.stdout + \
           done.stderr
    copied = root / "home" / "pi" / "HelloExampleRaspberryPiRobot.py"
    built = tmp_path / "out" / "RaspberryPi" / "HelloExampleRaspberryPiRobot.py"
    assert copied.read_text() == built.read_text()
    assert copied.stat().st_mode & stat.S_IXUSR            # chmod +x ran "on the Pi"
    scp = (bin_dir / "scp.log").read_text().split("--\n")[0].splitlines()
    assert scp[-1] == "pi@robot-pi.local:/home/pi/HelloExampleRaspberryPiRobot.py"


def test_user_and_folder_options(pi_env, script, tmp_path, stand_in_pi):
    path, root, _ = stand_in_pi
    (root / "srv" / "robot").mkdir(parents=True)
    done = run_colc("flash", script, "--target", "ExampleRaspberryPiRobot", "-o",
                    tmp_path / "out", "--host", "10.0.0.7", "--user", "ada",
                    "--remote-dir", "/srv/robot", env={**pi_env, "PATH": path})
    assert done.returncode == 0, done.stderr
    assert (root / "srv" / "robot" / "HelloExampleRaspberryPiRobot.py").is_file()
    assert "ada@10.0.0.7:/srv/robot/HelloExampleRaspberryPiRobot.py" in done.stdout + \
        done.stderr


def test_no_host_is_a_usage_error_before_anything_is_written(pi_env, script, tmp_path):
    done = run_colc("flash", script, "--target", "ExampleRaspberryPiRobot", "-o",
                    tmp_path / "out", env=pi_env)
    assert done.returncode == 2
    assert "ExampleRaspberryPiRobot is deployed over SSH (Raspberry Pi robots): give its " \
           "address with --host" in done.stderr
    assert not (tmp_path / "out").exists()


@pytest.fixture
def real_ssh(tmp_path):
    """PATH whose ssh/scp are the real ones with a config: refused.test is a closed
    loopback port; no prompts, no known-hosts files."""
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))
    port = closed.getsockname()[1]
    closed.close()
    config = tmp_path / "ssh_config"
    config.write_text(f"Host refused.test\n    HostName 127.0.0.1\n    Port {port}\n"
                      "Host *\n    BatchMode yes\n    ConnectionAttempts 1\n"
                      "    UserKnownHostsFile /dev/null\n    GlobalKnownHostsFile /dev/null\n")
    bin_dir = tmp_path / "ssh-bin"
    bin_dir.mkdir()
    for tool in ("ssh", "scp"):
        real = shutil.which(tool)
        assert real, f"{tool} is not installed (apt-get install openssh-client)"
        (bin_dir / tool).write_text(f'#!/bin/sh\nexec {real} -F {config} "$@"\n')
        (bin_dir / tool).chmod(0o755)
    return f"{bin_dir}{os.pathsep}{os.environ['PATH']}"


@pytest.mark.parametrize("host, cause, hint", [
    ("refused.test", "refused.test refused the connection (no SSH server listening)",
     "SSH is off on a fresh Raspberry Pi OS: enable it in Raspberry Pi Imager's settings, "
     "or on the Pi with 'sudo raspi-config' (Interface Options, SSH)"),
    ("no-such-pi.invalid", "could not resolve host 'no-such-pi.invalid'",
     "check the name: a Pi announces itself as '<hostname>.local' (Raspberry Pi Imager's "
     "default is raspberrypi.local), or give its address ('hostname -I' on the Pi)"),
])
def test_a_failed_copy_says_why_in_a_pis_terms(pi_env, script, tmp_path, real_ssh, host,
                                                cause, hint):
    done = run_colc("flash", script, "--target", "ExampleRaspberryPiRobot", "-o",
                    tmp_path / "out", "--host", host, env={**pi_env, "PATH": real_ssh})
    assert done.returncode == 1
    assert f"error[E0806]: copying HelloExampleRaspberryPiRobot.py to pi@{host}:/home/pi/" \
           f"HelloExampleRaspberryPiRobot.py failed: {cause}" in done.stderr
    assert f"= note: {hint}" in done.stderr
    assert "Traceback" not in done.stderr
