"""The Python service layer on the Pi (docs/runtime.md): the EV3's checks
(tests/mqtt/runtime_checks.py) on the Pi program under the real gpiozero's mock
pins, in real time against a real mosquitto through the latency proxy and the
black hole on loopback."""

from __future__ import annotations

import sys

import pytest
from pi_testing import TESTS

sys.path.insert(0, str(TESTS / "mqtt"))

import runtime_checks  # noqa: E402
from mqtt_broker import Broker  # noqa: E402


@pytest.fixture
def broker(tmp_path):
    (tmp_path / "broker").mkdir()
    instance = Broker(tmp_path / "broker").start()
    yield instance
    instance.stop()


@pytest.mark.parametrize("rtt_ms", [30, 200])
def test_a_six_second_pass_connects_during_its_first_pass(pi_env, broker, tmp_path, rtt_ms):
    runtime_checks.long_pass_connects("pi", rtt_ms, broker, tmp_path, pi_env)


def test_a_silent_broker_host_never_stalls_the_motors(pi_env, tmp_path):
    runtime_checks.silent_host_keeps_the_motors_going("pi", tmp_path, pi_env)


def test_a_slow_name_lookup_never_stalls_the_motors(pi_env, broker, tmp_path):
    runtime_checks.slow_name_lookup_keeps_the_motors_going("pi", broker, tmp_path, pi_env)


def test_a_fresh_message_after_a_burst_of_ten_thousand(pi_env, broker, tmp_path):
    runtime_checks.burst_then_fresh("pi", broker, tmp_path, pi_env)


def test_tls_with_the_tests_own_authority_and_named_failures(pi_env, tmp_path):
    runtime_checks.tls_connects_and_names_what_is_wrong("pi", tmp_path, pi_env)
