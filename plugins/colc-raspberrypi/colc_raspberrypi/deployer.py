"""`colc flash --target ExampleRaspberryPiRobot --host HOST`: the program is copied
to the Pi with scp, made executable and, with --run, started there over ssh.

colc's SshDeployer does the checks (host, user, folder, ssh and scp installed)
before anything is written; the copy is colc's own plan of commands
(commonlang.devices.ssh_deploy.deploy_commands), run here so that a failure is
explained in a Pi's terms (ssh_failures.py).
"""

from __future__ import annotations

import subprocess
from pathlib import Path

from commonlang.devices.deployer import Deployed
from commonlang.devices.errors import firmware_error
from commonlang.devices.ssh_deploy import CONNECT_TIMEOUT, DEFAULT_TIMEOUT, deploy_commands
from commonlang.devices.ssh_deployer import SshDeployer
from commonlang.devices.ssh_failures import telling_lines
from commonlang.devices.toolchain import find_tools

from colc_raspberrypi.ssh_failures import explain


class RaspberryPiDeployer(SshDeployer):
    name = "raspberrypi-ssh"
    robots = "Raspberry Pi robots"
    # the account Raspberry Pi OS had by default, and still the usual one
    default_user = "pi"
    default_remote_dir = "/home/pi"

    def deploy(self, output, program_path, firmware, settings, progress):
        user, remote_dir = self._where(settings)
        host, path = settings["host"], Path(program_path)
        progress(f"colc: copying {path.name} to {user}@{host}")
        remote_path, status = copy_to_pi(path, host, user, remote_dir,
                                         run=bool(settings.get("run")))
        return Deployed(f"colc: copied {path.name} to {user}@{host}:{remote_path}", status)


def copy_to_pi(program: Path, host, user, remote_dir, run=False, timeout=DEFAULT_TIMEOUT):
    """Copy, chmod and (with `run`) start the program on the Pi; (remote path, exit
    status of the program or None). Raises CompileError with the cause on failure."""
    if not program.is_file():
        raise firmware_error(f"no program '{program}' to deploy")
    tools = find_tools("ssh", "scp")
    plan = deploy_commands(program, host, user, remote_dir, run, tools["ssh"], tools["scp"],
                           CONNECT_TIMEOUT)
    where = f"{user}@{host}"
    _run(plan.copy, timeout, f"copying {program.name} to {where}:{plan.remote_path}",
         host, user, plan.remote_path)
    _run(plan.chmod, timeout, f"making {plan.remote_path} executable on {where}",
         host, user, plan.remote_path)
    if plan.run is None:
        return plan.remote_path, None
    try:
        status = subprocess.run(list(plan.run), check=False).returncode
    except OSError as exc:
        raise firmware_error(f"cannot run {plan.run[0]}: {exc.strerror}") from None
    if status == 255:
        raise firmware_error(f"ssh could not reach {where} to start {plan.remote_path}")
    return plan.remote_path, status


def _run(argv, timeout, what, host, user, remote_path):
    try:
        done = subprocess.run(list(argv), check=False, capture_output=True, text=True,
                              errors="replace", timeout=timeout)
    except subprocess.TimeoutExpired:
        raise firmware_error(f"{what}: no answer within {timeout:g} s") from None
    except OSError as exc:
        raise firmware_error(f"{what}: cannot run {argv[0]}: {exc.strerror}") from None
    if done.returncode == 0:
        return
    said = done.stderr + done.stdout
    failure = explain(said, host, user, remote_path)
    if failure is None:
        raise firmware_error(f"{what} failed (exit status {done.returncode})",
                             notes=telling_lines(said))
    raise firmware_error(f"{what} failed: {failure.cause}",
                         notes=[failure.hint, *telling_lines(said, 3)])
