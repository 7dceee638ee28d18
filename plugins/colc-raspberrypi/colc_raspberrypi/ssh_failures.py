"""What a failed ssh or scp run to a Raspberry Pi means, in a Pi's terms: colc's
ssh failure reader (commonlang.platform.ssh.failures) says it for ev3dev bricks;
this table reads the same words of OpenSSH and gives hints that fit Raspberry Pi
OS (SSH is off until enabled; since bookworm there is no default password, the
user is the one set in Raspberry Pi Imager).

The table is given to colc's own reader (ssh_failures.explain) through the
deployer's `failure_causes`.
"""

from __future__ import annotations

# (pattern in ssh's or scp's stderr, cause, hint); the first that matches wins, so
# the login's "Permission denied (publickey,...)" comes before a file's
CAUSES = (
    (r"could not resolve hostname|name or service not known|temporary failure in name "
     r"resolution|nodename nor servname",
     "could not resolve host '{host}'",
     "check the name: a Pi announces itself as '<hostname>.local' (Raspberry Pi Imager's "
     "default is raspberrypi.local), or give its address ('hostname -I' on the Pi)"),
    (r"connection refused",
     "{host} refused the connection (no SSH server listening)",
     "SSH is off on a fresh Raspberry Pi OS: enable it in Raspberry Pi Imager's settings, "
     "or on the Pi with 'sudo raspi-config' (Interface Options, SSH)"),
    (r"timed out|banner exchange",
     "no answer from {host} (timed out)",
     "is the Pi powered and on the same network as this computer? A Pi still booting "
     "answers after about a minute"),
    (r"no route to host|network is unreachable",
     "no route to {host}",
     "this computer has no network path to that address: check its connection to the Pi"),
    (r"host key verification failed|remote host identification has changed",
     "the host key of {host} could not be verified",
     "connect once with 'ssh {user}@{host}' to accept it; after the Pi's SD card was "
     "written again, forget the old key first: ssh-keygen -R {host}"),
    (r"permission denied \(|too many authentication failures",
     "{host} refused the login of user '{user}'",
     "Raspberry Pi OS has no default password: log in as the user set in Raspberry Pi "
     "Imager (give it with --user), or install a key with: ssh-copy-id {user}@{host}"),
    (r"no space left on device|disk quota exceeded",
     "no space left on {host}",
     "the Pi's SD card is full: 'df -h' there shows what is free"),
    (r"permission denied",
     "user '{user}' may not write {remote_path} on {host}",
     "choose a folder that user may write with --remote-dir (default: /home/pi)"),
    (r"no such file or directory",
     "there is no folder {remote_dir} on {host}",
     "create it on the Pi, or choose another with --remote-dir (a user other than pi "
     "has its own home: --remote-dir /home/USER)"),
    (r"connection (closed|reset) by",
     "{host} closed the connection",
     "the Pi may be rebooting or busy; try again"),
)

