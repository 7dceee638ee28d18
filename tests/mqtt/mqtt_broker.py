"""A real mosquitto broker for the messaging tests, on a free loopback port.

`Broker` starts `mosquitto -c conf` (listener on 127.0.0.1, anonymous, no
persistence), waits until it answers, and can be stopped and started again on the
same port (to test reconnection). With `users={"name": "password"}` it takes only
those logins (a password file made with mosquitto_passwd) and refuses the rest.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import time
from pathlib import Path


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class Broker:
    def __init__(self, folder: Path, port: int | None = None, users: dict | None = None):
        self.folder = Path(folder)
        self.port = port or free_port()
        self.users = users
        self.process = None
        self.conf = self.folder / "mosquitto.conf"
        self.log = self.folder / "mosquitto.log"

    def start(self, timeout=10.0):
        exe = shutil.which("mosquitto") or "/usr/sbin/mosquitto"
        if not Path(exe).exists():
            raise RuntimeError("mosquitto is not installed (apt-get install mosquitto)")
        access = "allow_anonymous true\n"
        if self.users is not None:
            passwords = self.folder / "passwords"
            passwords.write_text("")
            for name, password in self.users.items():
                subprocess.run([shutil.which("mosquitto_passwd") or "/usr/bin/mosquitto_passwd",
                                "-b", str(passwords), name, password], check=True)
            access = f"allow_anonymous false\npassword_file {passwords}\n"
            if os.geteuid() == 0:
                # as root, mosquitto reads the password file after becoming the
                # mosquitto user, who cannot enter pytest's private folders
                access += "user root\n"
        self.conf.write_text(f"listener {self.port} 127.0.0.1\n{access}persistence false\n")
        self.process = subprocess.Popen([exe, "-c", str(self.conf)],
                                        stdout=open(self.log, "ab"), stderr=subprocess.STDOUT)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"mosquitto exited: {self.log.read_text()[-500:]}")
            try:
                with socket.create_connection(("127.0.0.1", self.port), timeout=0.2):
                    return self
            except OSError:
                time.sleep(0.05)
        raise RuntimeError("mosquitto did not start listening")

    def stop(self):
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.process = None

    def restart(self):
        self.stop()
        return self.start()
