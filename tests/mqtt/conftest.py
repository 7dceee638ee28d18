"""Fixtures of the messaging tests: a real mosquitto broker per test."""

from __future__ import annotations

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
