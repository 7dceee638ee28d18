"""Deployers over SSH: a Python program is copied to a Linux robot with scp, made
executable and, with --run, started there (ssh_deploy.py does the work). ev3dev
bricks use it (commonlang.platforms.ev3dev); any platform extends SshDeployer for its
robots (a Raspberry Pi: user 'pi')."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.platform.deployer import (
    Deployed,
    Deployer,
    DeployUsageError,
    Firmware,
    Option,
    Progress,
    Settings,
)
from commonlang.platform.ssh.failures import Causes

if TYPE_CHECKING:
    from commonlang.driver import Output

# one set of options for every SSH robot: their defaults are each deployer's own
SSH_OPTIONS = (
    Option(("--host",), {"help": "SSH robots (EV3, Pi, ...): host name or address"}),
    Option(("--user",), {"help": "SSH robots: user on the robot (default: the robot's "
                                 "usual one, e.g. robot on ev3dev)"}),
    Option(("--remote-dir",), {"help": "SSH robots: folder on the robot (default: the "
                                       "user's home)"}),
    Option(("--run",), {"action": "store_true",
                        "help": "SSH robots: start the program after copying"}),
)


class SshDeployer(Deployer):
    """scp/ssh to a Linux robot; a subclass sets who it is for and the defaults."""

    name = "ssh"
    robots = "Linux robots over SSH"
    options = SSH_OPTIONS
    default_user = "robot"
    default_remote_dir = "/home/robot"
    # (pattern, cause, hint) that explain ssh's failures for these robots, or None for
    # colc's own (failures.py), which speak of ev3dev bricks
    failure_causes: Causes | None = None

    def _where(self, settings: Settings) -> tuple[str, str]:
        return (str(settings.get("user") or self.default_user),
                str(settings.get("remote_dir") or self.default_remote_dir))

    def check(self, output: Output, program_path: Path, settings: Settings) -> None:
        from commonlang.platform.ssh.deploy import check_deploy

        if not settings.get("host"):
            raise DeployUsageError(f"{output.config} is deployed over SSH ({self.robots}): "
                                   f"give its address with --host")
        user, remote_dir = self._where(settings)
        # the host, user and folder are usable, and ssh/scp are installed
        check_deploy(program_path, settings["host"], user=user, remote_dir=remote_dir)

    def deploy(self, output: Output, program_path: Path, firmware: Firmware | None,
               settings: Settings, progress: Progress) -> Deployed:
        from commonlang.platform.ssh.deploy import deploy_program

        user, remote_dir = self._where(settings)
        host, path = settings["host"], Path(program_path)
        progress(f"colc: copying {path.name} to {user}@{host}")
        deployed = deploy_program(path, host, user=user, run=bool(settings.get("run")),
                                  remote_dir=remote_dir, causes=self.failure_causes,
                                  progress=progress)
        status = deployed.exit_status if deployed.ran else None
        return Deployed(f"colc: copied {path.name} to {user}@{host}:{deployed.remote_path}",
                        status)
