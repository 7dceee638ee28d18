"""A real OpenSSH server on a loopback port: the "robot" an SSH deployment reaches
in the fleet tests. It gets its own host key, takes one user key (no passwords),
and `ssh`/`scp` on PATH become the real clients with a config file that names its
robots (`ev3-a.test`...: HostName 127.0.0.1, the server's port, the key), so a
fleet file can say `host = "ev3-a.test"` as it would say `ev3dev.local`.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import time
from pathlib import Path

SSHD = "/usr/sbin/sshd"


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class SshHost:
    def __init__(self, folder: Path, names=("ev3-a.test", "ev3-b.test")):
        self.folder = Path(folder)
        self.names = names
        self.port = free_port()
        self.process = None
        self.user = os.environ.get("USER") or __import__("getpass").getuser()

    def start(self, monkeypatch, timeout=10.0):
        sshd = shutil.which("sshd") or SSHD
        assert Path(sshd).exists(), "sshd is not installed (apt-get install openssh-server)"
        for tool in ("ssh", "scp", "ssh-keygen"):
            assert shutil.which(tool), f"{tool} is not installed (apt-get install " \
                                       f"openssh-client)"
        folder = self.folder
        for key in ("host_key", "user_key"):
            subprocess.run(["ssh-keygen", "-q", "-t", "ed25519", "-N", "", "-f",
                            str(folder / key)], check=True)
        (folder / "authorized_keys").write_text((folder / "user_key.pub").read_text())
        Path("/run/sshd").mkdir(exist_ok=True)        # sshd's privilege separation
        (folder / "sshd_config").write_text(f"""\
ListenAddress 127.0.0.1
Port {self.port}
HostKey {folder / 'host_key'}
AuthorizedKeysFile {folder / 'authorized_keys'}
PasswordAuthentication no
KbdInteractiveAuthentication no
UsePAM no
StrictModes no
PidFile {folder / 'sshd.pid'}
Subsystem sftp internal-sftp
""")
        self.log = open(folder / "sshd.log", "ab")       # noqa: SIM115 -- closed in stop()
        self.process = subprocess.Popen([sshd, "-D", "-e", "-f", str(folder / "sshd_config")],
                                        stdout=self.log, stderr=subprocess.STDOUT)
        hosts = "".join(f"Host {name}\n    HostName 127.0.0.1\n    Port {self.port}\n"
                        for name in self.names)
        (folder / "ssh_config").write_text(hosts + f"""\
Host *
    IdentityFile {folder / 'user_key'}
    BatchMode yes
    StrictHostKeyChecking no
    UserKnownHostsFile /dev/null
    GlobalKnownHostsFile /dev/null
    LogLevel ERROR
""")
        bin_dir = folder / "bin"
        bin_dir.mkdir()
        for tool in ("ssh", "scp"):
            wrapper = bin_dir / tool
            wrapper.write_text(f'#!/bin/sh\nexec {shutil.which(tool)} -F '
                               f'{folder / "ssh_config"} "$@"\n')
            wrapper.chmod(0o755)
        monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"sshd exited: {(folder / 'sshd.log').read_text()[-500:]}")
            try:
                with socket.create_connection(("127.0.0.1", self.port), timeout=0.2):
                    return self
            except OSError:
                time.sleep(0.05)
        raise RuntimeError("sshd did not start listening")

    def stop(self):
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            self.process.wait(5)
        if self.process is not None:
            self.log.close()
