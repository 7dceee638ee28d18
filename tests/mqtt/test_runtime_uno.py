"""The Uno's service layer (docs/runtime.md): the Shield-Bot firmware (avr-gcc and
the real Arduino core) in simavr with its UART on a pseudo-terminal (avr_uart_pty.c,
the stand-in for the USB cable, paced to the wall clock), the real `colc bridge`,
a real mosquitto, and the tests' latency proxy and black hole on loopback.

The board's own clock is its pin log (simulated microseconds), so a loaded
machine that slows simavr down changes no verdict."""

from __future__ import annotations

import re
import subprocess
import time

import pytest
from latency_proxy import BlackHole, LatencyProxy
from runtime_checks import Listener, tls_brokers
from runtime_robots import SCRIPT
from test_arduino_bridge import Board

from commonlang.driver import CompileOptions, build
from commonlang.platforms.arduino import compile_sketch
from colc_testing import colc_command, run_cache

PASS_US = 6_000_000       # LongDrive's MoveForward(6000)


@pytest.fixture(scope="module")
def firmware(tmp_path_factory):
    """script name -> the ELF of Runtime.commonlang's script for ShieldBot1."""
    out = tmp_path_factory.mktemp("runtime-uno")
    cache = {}

    def elf(script):
        if script not in cache:
            result = build(SCRIPT, out / script, CompileOptions(only=f"{script}/ShieldBot1"))
            sketch = out / script / result.outputs[0].path
            cache[script] = compile_sketch(sketch.parent,
                                           cache_dir=run_cache(tmp_path_factory) / "colc").elf
        return cache[script]
    return elf


def start_bridge(pty, url, seconds, *options):
    return subprocess.Popen([colc_command(), "bridge", "--port", pty, "--broker", url,
                             "--duration", f"{seconds}s", *map(str, options)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def wait_for_board(board, us, seconds=30):
    deadline = time.monotonic() + seconds
    while board.now_us() < us and time.monotonic() < deadline:
        time.sleep(0.01)


def pulse_starts(board, pin=13):
    starts = []
    for line in board.pin_log.read_text().splitlines():
        t, p, level = map(int, line.split())
        if p == pin and level:
            starts.append(t)
    return starts


@pytest.mark.parametrize("rtt_ms", [30, 200])
def test_a_six_second_pass_connects_during_its_first_pass(harness, firmware, broker, tmp_path,
                                                          rtt_ms):
    """A message published during the first 6 s pass reaches the board in that pass:
    it is answered at the very start of the second (the board took the bridge's
    `up` and sent its subscription while it drove); one TCP connection."""
    proxy = LatencyProxy(broker.port, delay_ms=rtt_ms / 2).start()
    board = Board(harness, firmware("LongDrive"), tmp_path, run_ms=14000)
    bridge = start_bridge(board.pty, f"mqtt://127.0.0.1:{proxy.port}", 16)
    listener = Listener(broker.port, ["rt/out"])
    try:
        wait_for_board(board, 3_000_000)
        published_us = board.now_us()
        listener.client.publish("rt/in", "ping")
        answered = listener.get(20)
        answered_us = board.now_us()
    finally:
        listener.close()
        bridge.terminate()
        output = bridge.communicate(timeout=10)[0]
        board.stop()
        proxy.stop()
    assert answered[2] == "pong", output
    assert published_us < PASS_US - 1_000_000
    # the second pass starts at 6 s; a pulse frame is 20 ms of the pin log
    assert PASS_US <= answered_us <= PASS_US + 200_000, (answered_us, output)
    assert proxy.connections == 1, output


def test_a_silent_broker_host_never_stalls_the_servos(harness, firmware, tmp_path):
    """The broker host never answers the TCP connect: the servo pulses, a motor
    command every 20 ms, never pause for more than 50 ms."""
    hole = BlackHole().start()
    board = Board(harness, firmware("ShortSteps"), tmp_path, run_ms=9000)
    bridge = start_bridge(board.pty, f"mqtt://127.0.0.1:{hole.port}", 10)
    try:
        wait_for_board(board, 8_000_000)
    finally:
        bridge.terminate()
        output = bridge.communicate(timeout=10)[0]
        board.stop()
        hole.stop()
    assert re.search(r"no answer from the broker 127\.0\.0\.1:\d+ within 5 s", output), output
    starts = pulse_starts(board)
    assert len(starts) > 300
    gaps = [b - a for a, b in zip(starts, starts[1:])]
    assert max(gaps) <= 50_000, max(gaps)


def test_a_fresh_message_after_a_burst_of_ten_thousand(harness, firmware, broker, tmp_path):
    board = Board(harness, firmware("Fresh"), tmp_path, run_ms=30000)
    bridge = start_bridge(board.pty, f"mqtt://127.0.0.1:{broker.port}", 32)
    listener = Listener(broker.port, ["rt/out"])
    try:
        wait_for_board(board, 2_000_000)
        for number in range(10000):
            listener.client.publish("rt/in", "m%d" % number)
        listener.client.publish("rt/in", "fresh")
        sent_us = board.now_us()
        listener.get(20)
        answered_us = board.now_us()
    finally:
        listener.close()
        bridge.terminate()
        output = bridge.communicate(timeout=10)[0]
        board.stop()
    # on the board's clock: simavr on a loaded machine runs slower than the wall
    assert answered_us - sent_us <= 2_000_000, (answered_us - sent_us, output)


def test_tls_through_the_bridge_and_a_wrong_authority_named(harness, firmware, tmp_path):
    tls, plain, authorities, wrong_name = tls_brokers(tmp_path)
    board = Board(harness, firmware("Fresh"), tmp_path, run_ms=30000)
    url = f"mqtts://127.0.0.1:{tls.port}"
    bridge = start_bridge(board.pty, url, 30, "--ca-file", authorities["trusted"])
    listener = Listener(tls.port, ["rt/out"], ca_certs=str(authorities["trusted"]))
    try:
        wait_for_board(board, 2_000_000)
        deadline = time.monotonic() + 20
        answer = None
        while answer is None and time.monotonic() < deadline:
            listener.client.publish("rt/in", "fresh")
            try:
                answer = listener.get(1)[2]
            except Exception:
                pass
        assert answer == "fresh"
    finally:
        listener.close()
        bridge.terminate()
        output = bridge.communicate(timeout=10)[0]
        board.stop()
    assert f"connected to 127.0.0.1:{tls.port}" in output, output
    wrong = subprocess.run([colc_command(), "bridge", "--port", tmp_path / "no-board",
                            "--broker", url, "--ca-file", authorities["stranger"],
                            "--duration", "3s"], capture_output=True, text=True, timeout=30)
    for broker in (tls, plain, wrong_name):
        broker.stop()
    assert re.search(r"the certificate of the broker 127\.0\.0\.1:\d+ is not trusted",
                     wrong.stdout + wrong.stderr), wrong.stdout + wrong.stderr
    assert "Traceback" not in wrong.stdout + wrong.stderr
