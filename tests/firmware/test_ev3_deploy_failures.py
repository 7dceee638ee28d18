"""Why a copy to an EV3 failed, told by the real OpenSSH client against addresses
on this machine only: a name that does not resolve (.invalid never does), a closed
loopback port (refused), a loopback socket that accepts and never speaks (timed
out). ssh and scp on PATH are the real ones with a config file for these names
(`-F`): ssh_config gives the loopback ports, and turns off prompts and known-hosts
files. The causes that need a real SSH server (a refused login, a full disk) are
read from ssh's own words in test_ssh_failures_explained."""

from __future__ import annotations

import os
import shutil
import socket
import sys
import time
from pathlib import Path

import pytest

from commonlang.diagnostics import CompileError
from commonlang.platform.ssh.deploy import deploy_program
from commonlang.platform.ssh.failures import explain

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from colc_testing import run_colc  # noqa: E402

MYSCRIPT = ROOT / "examples" / "MyScript.commonlang"


@pytest.fixture
def loopback_ssh(tmp_path, monkeypatch):
    """Real ssh/scp with a config: refused.test is a closed loopback port,
    silent.test a loopback socket that accepts and never answers."""
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))
    closed_port = closed.getsockname()[1]
    closed.close()                           # nothing listens there now
    silent = socket.socket()
    silent.bind(("127.0.0.1", 0))
    silent.listen(8)                         # the kernel accepts; nobody ever speaks
    config = tmp_path / "ssh_config"
    config.write_text(f"""\
Host refused.test
    HostName 127.0.0.1
    Port {closed_port}
Host silent.test
    HostName 127.0.0.1
    Port {silent.getsockname()[1]}
Host *
    BatchMode yes
    ConnectionAttempts 1
    StrictHostKeyChecking yes
    UserKnownHostsFile /dev/null
    GlobalKnownHostsFile /dev/null
""")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for tool in ("ssh", "scp"):
        real = shutil.which(tool)
        assert real, f"{tool} is not installed (apt-get install openssh-client)"
        wrapper = bin_dir / tool
        wrapper.write_text(f'#!/bin/sh\nexec {real} -F {config} "$@"\n')
        wrapper.chmod(0o755)
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    yield
    silent.close()


@pytest.fixture
def program(tmp_path):
    path = tmp_path / "Prog.py"
    path.write_text("print('hi')\n")
    return path


def failure(program, host, **options):
    with pytest.raises(CompileError) as caught:
        deploy_program(program, host, **options)
    [error] = caught.value.diagnostics
    return error


def test_a_host_that_does_not_resolve(loopback_ssh, program):
    error = failure(program, "nohost.invalid")
    assert error.message == ("copying Prog.py to robot@nohost.invalid:/home/robot/Prog.py "
                             "failed: could not resolve host 'nohost.invalid'")
    assert "ev3dev.local" in error.notes[0]                    # the hint
    assert any("Could not resolve hostname" in note for note in error.notes)  # ssh's words
    assert not any("Connection closed" in note for note in error.notes)


def test_a_refused_connection(loopback_ssh, program):
    error = failure(program, "refused.test")
    assert error.message.endswith("failed: refused.test refused the connection "
                                  "(no SSH server listening)")
    assert "booted" in error.notes[0]
    assert any("Connection refused" in note for note in error.notes)


def test_a_host_that_never_answers_times_out(loopback_ssh, program):
    start = time.monotonic()
    error = failure(program, "silent.test", connect_timeout=1)
    assert time.monotonic() - start < 10
    assert error.message.endswith("failed: no answer from silent.test (timed out)")
    assert "switched on" in error.notes[0]


def test_flash_names_the_cause_through_the_cli(loopback_ssh, tmp_path):
    result = run_colc("flash", MYSCRIPT, "--target", "EV3_1", "-o", tmp_path / "out",
                      "--host", "refused.test")
    assert result.returncode == 1
    assert "error[E0806]: copying MyScriptEV3_1.py to " \
        "robot@refused.test:/home/robot/MyScriptEV3_1.py failed: refused.test refused the " \
        "connection" in result.stderr
    assert "= note: the brick is there but its SSH server is not (yet)" in result.stderr
    assert "exit status" not in result.stderr and "Traceback" not in result.stderr


# what OpenSSH 9 prints in the cases a test cannot make on this machine
@pytest.mark.parametrize("stderr, cause, hint", [
    ("robot@10.0.0.7: Permission denied (publickey,password).\r\nscp: Connection closed",
     "10.0.0.7 refused the login of user 'robot'", "password 'maker'"),
    ("Received disconnect from 10.0.0.7 port 22:2: Too many authentication failures",
     "10.0.0.7 refused the login of user 'robot'", "ssh-copy-id robot@10.0.0.7"),
    ("scp: write remote \"/home/robot/Prog.py\": No space left on device",
     "no space left on 10.0.0.7", "df -h"),
    ("scp: dest open \"/home/robot/Prog.py\": Permission denied",
     "user 'robot' may not write /home/robot/Prog.py on 10.0.0.7", "--remote-dir"),
    ("scp: dest open \"/home/robot/Prog.py\": No such file or directory",
     "there is no folder /home/robot on 10.0.0.7", "--remote-dir"),
    ("Host key verification failed.", "the host key of 10.0.0.7 could not be verified",
     "ssh-keygen -R 10.0.0.7"),
    ("ssh: connect to host 10.0.0.7 port 22: Network is unreachable",
     "no route to 10.0.0.7", "network path"),
    ("Connection closed by 10.0.0.7 port 22", "10.0.0.7 closed the connection", "try again"),
    ("ssh: Could not resolve hostname ev3dev.local: Temporary failure in name resolution",
     "could not resolve host '10.0.0.7'", "ev3dev.local"),
    ("Connection timed out during banner exchange", "no answer from 10.0.0.7 (timed out)",
     "same network"),
])
def test_ssh_failures_explained(stderr, cause, hint):
    found = explain(stderr, "10.0.0.7", "robot", "/home/robot/Prog.py")
    assert found.cause == cause
    assert hint in found.hint
    assert explain("scp: Connection closed", "h", "u", "/p") is None


def test_flash_checks_everything_before_writing_anything(tmp_path):
    messages = ROOT / "examples" / "Messages.commonlang"
    out = tmp_path / "out"
    both = run_colc("flash", messages, "--target", "EV3_1", "-o", out, "--host", "brick",
                    "-D", "MQTT_HOST=10.0.0.2")
    assert both.returncode == 2 and "choose one of" in both.stderr
    no_host = run_colc("flash", MYSCRIPT, "--target", "EV3_1", "-o", out)
    assert no_host.returncode == 2 and "--host" in no_host.stderr
    bad_host = run_colc("flash", MYSCRIPT, "--target", "EV3_1", "-o", out,
                        "--host=-oProxyCommand=x")
    assert bad_host.returncode == 1 and "host name '-oProxyCommand=x' is not usable" in \
        bad_host.stderr
    assert not out.exists()                  # nothing was written
