"""EV3 deployment: the scp/ssh command lines, and running them with stand-in tools."""

from __future__ import annotations

import pytest

from commonlang.diagnostics import CompileError
from commonlang.platform.ssh.deploy import deploy_commands, deploy_program


def test_commands_copy_chmod_and_run():
    plan = deploy_commands("/build/MyScriptEV3_1.py", "ev3dev.local", run=True)
    assert plan.copy == ("scp", "-o", "ConnectTimeout=10", "/build/MyScriptEV3_1.py",
                         "robot@ev3dev.local:/home/robot/MyScriptEV3_1.py")
    assert plan.chmod == ("ssh", "-o", "ConnectTimeout=10", "robot@ev3dev.local",
                          "chmod", "+x", "/home/robot/MyScriptEV3_1.py")
    assert plan.run == ("ssh", "-t", "-o", "ConnectTimeout=10", "robot@ev3dev.local",
                        "/home/robot/MyScriptEV3_1.py")


def test_user_folder_and_ipv6_host():
    plan = deploy_commands("p.py", "fe80::1%usb0", user="maker", remote_dir="programs")
    assert plan.copy[-1] == "maker@[fe80::1%usb0]:programs/p.py"
    assert plan.chmod[3:] == ("maker@fe80::1%usb0", "chmod", "+x", "programs/p.py")
    assert plan.run is None
    # A bare file name in the home folder must not be looked up on the brick's PATH.
    assert deploy_commands("p.py", "ev3", remote_dir=".").remote_path == "./p.py"


@pytest.mark.parametrize("host, user, folder", [
    ("-oProxyCommand=touch /tmp/x", "robot", "/home/robot"),
    ("ev3dev", "robot; rm -rf ~", "/home/robot"),
    ("ev3dev", "robot", "/home/robot/$(reboot)"),
    ("", "robot", "/home/robot"),
])
def test_unsafe_arguments_are_refused(host, user, folder):
    with pytest.raises(CompileError):
        deploy_commands("p.py", host, user=user, remote_dir=folder)


def test_deploy_runs_scp_then_ssh(tmp_path, stand_in_ssh):
    stand_in_ssh()
    program = tmp_path / "Prog.py"
    program.write_text("#!/usr/bin/env python3\nprint('hi')\n")
    result = deploy_program(program, "192.168.0.5", run=True)
    assert result.remote_path == "/home/robot/Prog.py" and result.ran and result.exit_status == 0
    assert stand_in_ssh.calls("scp") == [
        ["-o", "ConnectTimeout=10", str(program), "robot@192.168.0.5:/home/robot/Prog.py"]]
    assert stand_in_ssh.calls("ssh") == [
        ["-o", "ConnectTimeout=10", "robot@192.168.0.5", "chmod", "+x", "/home/robot/Prog.py"],
        ["-t", "-o", "ConnectTimeout=10", "robot@192.168.0.5", "/home/robot/Prog.py"]]


def test_deploy_without_run_does_not_start_it(tmp_path, stand_in_ssh):
    stand_in_ssh()
    program = tmp_path / "Prog.py"
    program.write_text("pass\n")
    result = deploy_program(program, "ev3dev")
    assert not result.ran and len(stand_in_ssh.calls("ssh")) == 1


def test_copy_failure_reports_scp_and_stops(tmp_path, stand_in_ssh):
    stand_in_ssh(scp_status=1, scp_stderr="ssh: connect to host ev3dev port 22: No route to host")
    program = tmp_path / "Prog.py"
    program.write_text("pass\n")
    with pytest.raises(CompileError) as caught:
        deploy_program(program, "ev3dev", run=True)
    [error] = caught.value.diagnostics
    assert error.message == ("copying Prog.py to robot@ev3dev:/home/robot/Prog.py failed: "
                             "no route to ev3dev")
    assert error.notes[1:] == ("ssh: connect to host ev3dev port 22: No route to host",)
    assert stand_in_ssh.calls("ssh") == []


def test_a_failure_ssh_does_not_explain_keeps_its_exit_status(tmp_path, stand_in_ssh):
    stand_in_ssh(scp_status=1, scp_stderr="something unheard of")
    program = tmp_path / "Prog.py"
    program.write_text("pass\n")
    with pytest.raises(CompileError) as caught:
        deploy_program(program, "ev3dev")
    [error] = caught.value.diagnostics
    assert error.message.endswith("failed (exit status 1)")
    assert error.notes == ("something unheard of",)


def test_unreachable_brick_when_starting(tmp_path, stand_in_ssh):
    stand_in_ssh(ssh_status=255)
    program = tmp_path / "Prog.py"
    program.write_text("pass\n")
    with pytest.raises(CompileError) as caught:
        deploy_program(program, "ev3dev", run=True)
    assert "making /home/robot/Prog.py executable on robot@ev3dev failed" in \
        caught.value.diagnostics[0].message


def test_missing_program_and_missing_ssh(tmp_path, monkeypatch):
    with pytest.raises(CompileError) as caught:
        deploy_program(tmp_path / "none.py", "ev3dev")
    assert "no program" in caught.value.diagnostics[0].message
    (tmp_path / "p.py").write_text("pass\n")
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    with pytest.raises(CompileError) as caught:
        deploy_program(tmp_path / "p.py", "ev3dev")
    assert "openssh-client" in caught.value.diagnostics[0].notes[0]
