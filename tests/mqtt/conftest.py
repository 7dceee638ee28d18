"""Fixtures of the messaging tests: a real mosquitto broker per test, and the
stand-in for a Shield-Bot's USB cable (avr_uart_pty.c, built once per session)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mqtt_broker import Broker  # noqa: E402


@pytest.fixture
def broker(tmp_path):
    instance = Broker(tmp_path).start()
    yield instance
    instance.stop()


@pytest.fixture(scope="session")
def harness(tmp_path_factory):
    """avr_uart_pty: a firmware in simavr with its UART on a pseudo-terminal."""
    exe = tmp_path_factory.mktemp("harness") / "avr_uart_pty"
    source = Path(__file__).resolve().parent / "avr_uart_pty.c"
    result = subprocess.run(["gcc", "-O2", "-o", str(exe), str(source),
                             "-I/usr/include/simavr", "-lsimavr", "-lm"], capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr
    return exe
