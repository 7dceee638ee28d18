"""`colc flash --target ExampleRaspberryPiRobot --host HOST`: the program is copied
to the Pi with scp, made executable and, with --run, started there over ssh, by
colc's SshDeployer; a failure is explained in a Pi's terms (ssh_failures.py).
"""

from __future__ import annotations

from colc_raspberrypi.ssh_failures import CAUSES
from commonlang.platform.ssh.deployer import SshDeployer


class RaspberryPiDeployer(SshDeployer):
    name = "raspberrypi-ssh"
    robots = "Raspberry Pi robots"
    default_user = "pi"
    default_remote_dir = "/home/pi"
    failure_causes = CAUSES
