"""`colc flash` for ev3dev bricks: the program is copied with scp and, with --run,
started over ssh, by the SDK's SshDeployer with ev3dev's defaults (user robot)."""

from __future__ import annotations

from commonlang.platform.ssh.deployer import SshDeployer


class Ev3devDeployer(SshDeployer):
    name = "ev3dev-ssh"
    robots = "ev3dev bricks"
