"""Fixtures of the firmware tests: sketch folders in tmp, one core cache per session,
reading Intel HEX images, and stand-ins for hardware (serial ports) and for ssh/scp.

Nothing here skips: these tests need the real avr-gcc, Arduino core and avrdude, and a
missing one must fail them (the firmware is only as good as its real compile).
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
HANDWRITTEN = ROOT / "bench" / "handwritten"
sys.path.insert(0, str(HERE))        # fake_stk500 sits beside the tests

BLINK = """\
void setup() {
  pinMode(13, OUTPUT);
}

void loop() {
  digitalWrite(13, HIGH);
  delay(100);
  digitalWrite(13, LOW);
  delay(100);
}
"""


@pytest.fixture(scope="session")
def core_cache(tmp_path_factory) -> Path:
    """One core cache for the whole session: each board's core is built once."""
    return tmp_path_factory.mktemp("core-cache")


@pytest.fixture
def make_sketch(tmp_path):
    """make_sketch(name, text, files={}) -> sketch folder tmp/name with name.ino."""

    def make(name, text, files=None, parent=None):
        folder = Path(parent or tmp_path) / name
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{name}.ino").write_text(text)
        for relative, content in (files or {}).items():
            path = folder / relative
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(content)
        return folder

    return make


@pytest.fixture
def handwritten(tmp_path):
    """handwritten(name) -> a copy of bench/handwritten/name (the tree stays clean)."""

    def copy(name):
        return Path(shutil.copytree(HANDWRITTEN / name, tmp_path / name))

    return copy


def read_hex(path) -> bytes:
    """The flash image of an Intel HEX file, from address 0, gaps filled with 0xFF."""
    memory: dict[int, int] = {}
    base = 0
    for line in Path(path).read_text().split():
        record = bytes.fromhex(line.lstrip(":"))
        count, address, kind = record[0], record[1] << 8 | record[2], record[3]
        data = record[4:4 + count]
        assert sum(record) & 0xFF == 0, f"bad checksum in {line}"
        if kind == 0:
            for offset, byte in enumerate(data):
                memory[base + address + offset] = byte
        elif kind == 2:
            base = (data[0] << 8 | data[1]) << 4
        elif kind == 4:
            base = (data[0] << 8 | data[1]) << 16
        elif kind == 1:
            break
    size = max(memory) + 1 if memory else 0
    return bytes(memory.get(i, 0xFF) for i in range(size))


class StandInPort:
    """Stand-in for a pyserial ListPortInfo (no hardware in the tests)."""

    def __init__(self, device, vid=None, pid=None, description="n/a"):
        self.device, self.vid, self.pid, self.description = device, vid, pid, description


@pytest.fixture
def stand_in_ports(monkeypatch):
    """stand_in_ports([StandInPort...]): what serial.tools.list_ports.comports() returns."""
    import serial.tools.list_ports

    def install(ports):
        monkeypatch.setattr(serial.tools.list_ports, "comports", lambda: list(ports))

    return install


STAND_IN_TOOL = """#!/bin/sh
# Stand-in for {name}: records its arguments, one per line, then a separator.
for arg in "$@"; do printf '%s\\n' "$arg" >> "{log}"; done
echo "--" >> "{log}"
{extra}
exit {status}
"""


@pytest.fixture
def stand_in_ssh(tmp_path, monkeypatch):
    """Put stand-in `ssh` and `scp` first on PATH; returns a function reading their calls
    as [(tool, [args...]), ...]. `install(scp_status=1, ...)` makes one fail."""
    bin_dir = tmp_path / "stand-in-bin"
    bin_dir.mkdir()

    def install(ssh_status=0, scp_status=0, scp_stderr=""):
        for name, status, extra in (("ssh", ssh_status, ""),
                                    ("scp", scp_status,
                                     f"echo '{scp_stderr}' >&2" if scp_stderr else "")):
            tool = bin_dir / name
            tool.write_text(STAND_IN_TOOL.format(name=name, log=bin_dir / f"{name}.log",
                                                 extra=extra, status=status))
            tool.chmod(0o755)
        monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}")

    def calls(name):
        log = bin_dir / f"{name}.log"
        if not log.exists():
            return []
        runs, current = [], []
        for line in log.read_text().splitlines():
            if line == "--":
                runs.append(current)
                current = []
            else:
                current.append(line)
        return runs

    install.calls = calls
    return install
