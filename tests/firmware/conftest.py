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

from firmware_testing import STAND_IN_TOOL  # noqa: E402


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


@pytest.fixture
def stand_in_ports(monkeypatch):
    """stand_in_ports([StandInPort...]): what serial.tools.list_ports.comports() returns."""
    import serial.tools.list_ports

    def install(ports):
        monkeypatch.setattr(serial.tools.list_ports, "comports", lambda: list(ports))

    return install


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
