"""Noise on the Shield-Bot's serial line: the real firmware in simavr, the real
`colc bridge`, a real mosquitto, and random bytes inserted into both directions of
the line by the stand-in USB cable (avr_uart_pty.c, seeded).

Light noise (2 stray bytes a second each way) must cost at most 5 % of the polls
and of the messages, and no noise, however heavy, may turn into a publication.
"""

from __future__ import annotations

import subprocess
import sys
import time
from itertools import pairwise
from dataclasses import dataclass
from pathlib import Path

import paho.mqtt.client as mqtt
import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from colc_testing import run_cache  # noqa: E402
from test_arduino_bridge import start_bridge  # noqa: E402

from commonlang.platforms.arduino import compile_sketch  # noqa: E402
from commonlang.driver import build  # noqa: E402

ECHO = HERE / "fixtures" / "SerialEcho.commonlang"
ANSWER_MS = 50          # MQTT_ANSWER_MS of ShieldBot1: how long the board waits


@pytest.fixture(scope="module")
def echo_elf(tmp_path_factory):
    out = tmp_path_factory.mktemp("echo")
    result = build(ECHO, out)
    sketch = out / result.outputs[0].path
    return compile_sketch(sketch.parent, cache_dir=run_cache(tmp_path_factory) / "colc").elf


@dataclass
class LineLog:
    """What avr_uart_pty logged: the clean lines of both directions, and the noise."""

    lines: list          # (t_us, '>' from the board | '<' to the board, text)
    noise: int

    @classmethod
    def read(cls, path):
        lines, noise = [], 0
        for raw in path.read_text(errors="replace").splitlines():
            t, mark, text = (raw.split(" ", 2) + [""])[:3]
            if mark == "!":
                noise += 1
            else:
                lines.append((int(t), mark, text))
        return cls(lines, noise)

    def polls(self, since_us=0):
        """(polls, polls the board got an answer to): a poll was answered when the
        board went on at once, not after waiting ANSWER_MS for an answer."""
        board = [(t, text) for t, mark, text in self.lines if mark == ">" and t >= since_us]
        polls = answered = 0
        for (t, text), (t_next, _) in pairwise(board):
            if "@mqtt poll" in text:
                polls += 1
                answered += t_next - t < (ANSWER_MS - 10) * 1000
        return polls, answered


def run_echo(harness, elf, folder, broker, noise_per_s, seed, pings=80, gap_s=0.1):
    """Ping the board `pings` times through the bridge; (pongs, messages, log, output)."""
    line_log = folder / "line.log"
    board = subprocess.Popen([str(harness), str(elf), "60000", str(folder / "pins.log"),
                              str(noise_per_s), str(seed), str(line_log)],
                             stdout=subprocess.PIPE, text=True)
    pty = next(line.split()[1] for line in board.stdout if line.startswith("pty "))
    bridge = start_bridge(pty, broker.port, seconds=60)
    seen = []
    client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
    client.on_message = lambda c, u, m: seen.append((m.topic, m.payload))
    client.connect("127.0.0.1", broker.port)
    client.subscribe("#")
    client.loop_start()
    try:
        deadline = time.monotonic() + 30
        while (("echo/pong", b"pong") not in seen) and time.monotonic() < deadline:
            client.publish("echo/ping", "ping")      # until the board is subscribed
            time.sleep(0.3)
        time.sleep(0.5)
        start_us = _last_time(line_log)
        before = sum(1 for m in seen if m == ("echo/pong", b"pong"))
        for _ in range(pings):
            client.publish("echo/ping", "ping")
            time.sleep(gap_s)
        time.sleep(1.0)
        pongs = sum(1 for m in seen if m == ("echo/pong", b"pong")) - before
    finally:
        client.loop_stop()
        client.disconnect()
        bridge.terminate()
        output = bridge.communicate(timeout=10)[0]
        board.kill()
        board.wait()
    return pongs, seen, LineLog.read(line_log), start_us, output


def _last_time(path):
    lines = path.read_text(errors="replace").splitlines()
    return int(lines[-1].split(" ", 1)[0]) if lines else 0


def _forged(seen):
    return [m for m in seen if m not in (("echo/ping", b"ping"), ("echo/pong", b"pong"))]


def test_light_noise_costs_few_polls_and_forges_nothing(harness, echo_elf, tmp_path, broker):
    pings = 60
    pongs, seen, log, start_us, output = run_echo(harness, echo_elf, tmp_path, broker,
                                                  noise_per_s=2, seed=1, pings=pings)
    polls, answered = log.polls(since_us=start_us)
    print(f"light noise: {log.noise} stray bytes; {answered} of {polls} polls answered; "
          f"{pongs} pongs for {pings} pings")
    assert log.noise >= 20                         # the noise was there
    assert polls >= 200
    assert answered >= 0.95 * polls
    assert pongs >= 0.95 * pings
    assert _forged(seen) == []
    assert "Traceback" not in output


def test_heavy_noise_forges_nothing_and_the_link_goes_on(harness, echo_elf, tmp_path, broker):
    pongs, seen, log, _, output = run_echo(harness, echo_elf, tmp_path, broker,
                                           noise_per_s=50, seed=2, pings=40)
    print(f"heavy noise: {log.noise} stray bytes; {pongs} pongs for 40 pings")
    assert log.noise >= 500
    assert _forged(seen) == []
    assert pongs >= 5                              # slowed down, never stuck
    assert output.count("connected to") == 1      # the broker side never noticed
    assert "ignored a damaged line from the board" in output
    assert "Traceback" not in output
