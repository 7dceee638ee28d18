"""A real mosquitto broker for the messaging tests, on a free loopback port.

`Broker` starts `mosquitto -c conf` (listener on 127.0.0.1, anonymous, no
persistence), waits until it answers, and can be stopped and started again on the
same port (to test reconnection). With `users={"name": "password"}` it takes only
those logins (a password file made with mosquitto_passwd) and refuses the rest.

Its log (mosquitto.log beside the configuration) holds mosquitto's usual lines and
one per subscription, which mosquitto writes once the subscription is in place:
`wait_for_subscription(topic)` is how a test knows that a message it publishes now
reaches a robot, rather than sleeping until it probably does.
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import time
from pathlib import Path


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _openssl(*args, cwd):
    subprocess.run(["openssl", *map(str, args)], cwd=cwd, check=True, capture_output=True)


def make_authority(folder: Path, name: str) -> Path:
    """A certificate authority of the test's own: folder/NAME.crt and NAME.key."""
    folder.mkdir(parents=True, exist_ok=True)
    _openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", f"{name}.key",
             "-out", f"{name}.crt", "-days", "2", "-subj", f"/CN=colc test {name}", cwd=folder)
    return folder / f"{name}.crt"


def make_certificate(folder: Path, authority: Path, name: str, alt_names: str) -> tuple:
    """(certificate, key) for alt_names (e.g. 'IP:127.0.0.1,DNS:localhost'),
    signed by authority (its .key beside it)."""
    _openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", f"{name}.key", "-out",
             f"{name}.csr", "-subj", f"/CN={name}", cwd=folder)
    (folder / f"{name}.ext").write_text(f"subjectAltName={alt_names}\n")
    _openssl("x509", "-req", "-in", f"{name}.csr", "-CA", authority,
             "-CAkey", authority.with_suffix(".key"), "-CAcreateserial", "-out", f"{name}.crt",
             "-days", "2", "-extfile", f"{name}.ext", cwd=folder)
    # mosquitto started as root reads its key as the mosquitto user (TOOLCHAIN.md)
    os.chmod(folder / f"{name}.key", 0o644)
    return folder / f"{name}.crt", folder / f"{name}.key"


class Broker:
    """`tls=(certificate, key)` makes its listener a TLS one (mqtts); with
    `client_ca` (an authority's certificate) it takes only clients that show a
    certificate that authority signed."""

    def __init__(self, folder: Path, port: int | None = None, users: dict | None = None,
                 tls=None, client_ca=None):
        self.folder = Path(folder)
        self.port = port or free_port()
        self.users = users
        self.tls = tls
        self.client_ca = client_ca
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
        listener = f"listener {self.port} 127.0.0.1\n"
        if self.tls is not None:
            listener += f"certfile {self.tls[0]}\nkeyfile {self.tls[1]}\n"
            if self.client_ca is not None:
                listener += f"cafile {self.client_ca}\nrequire_certificate true\n"
            if os.geteuid() == 0 and "user root" not in access:
                access += "user root\n"     # the files are in pytest's private folders
        # mosquitto's default kinds of line, and `subscribe`: "<client id> <qos> <topic>"
        logging = "".join(f"log_type {kind}\n" for kind in
                          ("error", "warning", "notice", "information", "subscribe"))
        self.conf.write_text(f"{listener}{access}persistence false\n{logging}")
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

    def subscriptions(self, topic: str) -> list[str]:
        """The client ids that subscribed to exactly `topic` so far, in order (one
        entry per SUBSCRIBE, across restarts: the log is appended to)."""
        try:
            text = self.log.read_text(errors="replace")
        except OSError:
            return []
        line = re.compile(r"^\d+: (\S+) \d+ " + re.escape(topic) + "$", re.MULTILINE)
        return line.findall(text)

    def wait_for_subscription(self, topic: str, count: int = 1, seconds: float = 10.0):
        """Wait until `count` subscriptions to `topic` are in place (mosquitto logs
        one after adding it, before its SUBACK); RuntimeError after `seconds`."""
        deadline = time.monotonic() + seconds
        while len(self.subscriptions(topic)) < count:
            if time.monotonic() > deadline:
                raise RuntimeError(f"no subscription to {topic} within {seconds} s: "
                                   f"{self.log.read_text(errors='replace')[-500:]}")
            time.sleep(0.01)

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
