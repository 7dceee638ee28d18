"""The Python service layer on the EV3 (docs/runtime.md), in real time against a
real mosquitto, through the tests' latency proxy and black hole on loopback:
a 6 s pass connects during that pass, a silent broker host and a slow name
lookup never stall the motors, a burst does not bury a fresh message. (The Pi: tests/raspberrypi/
test_pi_runtime.py, the same checks.)"""

from __future__ import annotations

import pytest
import runtime_checks


@pytest.mark.parametrize("rtt_ms", [30, 200])
def test_a_six_second_pass_connects_during_its_first_pass(broker, tmp_path, rtt_ms):
    runtime_checks.long_pass_connects("ev3", rtt_ms, broker, tmp_path)


def test_a_silent_broker_host_never_stalls_the_motors(tmp_path):
    runtime_checks.silent_host_keeps_the_motors_going("ev3", tmp_path)


def test_a_slow_name_lookup_never_stalls_the_motors(broker, tmp_path):
    runtime_checks.slow_name_lookup_keeps_the_motors_going("ev3", broker, tmp_path)


def test_a_fresh_message_after_a_burst_of_ten_thousand(broker, tmp_path):
    runtime_checks.burst_then_fresh("ev3", broker, tmp_path)


def test_tls_with_the_tests_own_authority_and_named_failures(tmp_path):
    runtime_checks.tls_connects_and_names_what_is_wrong("ev3", tmp_path)
