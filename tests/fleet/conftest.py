"""Fixtures of the fleet tests: the real tools a fleet meets on a table, on this
machine: an OpenSSH server (ssh_host.py), mosquitto (tests/mqtt/mqtt_broker.py)
and the fake Uno bootloader avrdude flashes (tests/firmware/fake_stk500.py)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
TESTS = HERE.parent
for folder in (HERE, TESTS, TESTS / "mqtt", TESTS / "firmware"):
    sys.path.insert(0, str(folder))

from mqtt_broker import Broker
from ssh_host import SshHost


@pytest.fixture
def ssh_host(tmp_path, monkeypatch):
    folder = tmp_path / "ssh-host"
    folder.mkdir()
    host = SshHost(folder).start(monkeypatch)
    yield host
    host.stop()


@pytest.fixture
def broker(tmp_path):
    folder = tmp_path / "broker"
    folder.mkdir()
    instance = Broker(folder).start()
    yield instance
    instance.stop()


@pytest.fixture(scope="session")
def uart_pty_harness(tmp_path_factory):
    """tests/mqtt/avr_uart_pty.c built: a firmware in simavr with its UART on a
    pseudo-terminal, the stand-in for a Uno on a USB cable."""
    import subprocess

    exe = tmp_path_factory.mktemp("harness") / "avr_uart_pty"
    result = subprocess.run(["gcc", "-O2", "-o", str(exe), str(TESTS / "mqtt" / "avr_uart_pty.c"),
                             "-I/usr/include/simavr", "-lsimavr", "-lm"], capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr
    return exe
