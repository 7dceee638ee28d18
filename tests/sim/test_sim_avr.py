"""The simavr harness: built with the system C compiler against libsimavr on first
use and cached; runs real firmware for a simulated time, drives input pins on a
schedule, and reports Serial bytes and pin changes with their cycle."""

from __future__ import annotations

import os

import pytest

from commonlang.diagnostics import CompileError
from commonlang.platforms.arduino import board_profile, compile_sketch
from commonlang.platforms.arduino.simavr.harness import harness_command, run_firmware
from commonlang.platforms.arduino.simavr.pin_map import read_pin_map

ECHO = """\
// Copies pin 7 to pin 8, blinks pin 13 every 100 ms, says hello on Serial.
void setup() {
  Serial.begin(115200);
  Serial.println("hello");
  pinMode(7, INPUT);
  pinMode(8, OUTPUT);
  pinMode(13, OUTPUT);
}

void loop() {
  digitalWrite(8, digitalRead(7));
  digitalWrite(13, (millis() / 100) % 2);
}
"""


def test_uno_pin_map():
    pins = read_pin_map(board_profile("uno").variant_dir)
    assert [pins.port_bit(n) for n in (0, 7, 8, 13, 14, 19)] == [
        ("D", 0), ("D", 7), ("B", 0), ("B", 5), ("C", 0), ("C", 5)]
    assert (pins.name("B", 5), pins.name("B", 6)) == ("D13", "PB6")
    with pytest.raises(CompileError):
        pins.port_bit(20)


def test_mega_pin_map():
    pins = read_pin_map(board_profile("mega2560").variant_dir)
    assert pins.port_bit(13) == ("B", 7) and len(pins.pins) == 70


def test_harness_is_built_once():
    first = harness_command()
    stamp = first.stat().st_mtime_ns
    assert harness_command() == first and first.stat().st_mtime_ns == stamp
    assert os.access(first, os.X_OK)


def test_firmware_runs_with_driven_inputs(tmp_path):
    sketch = tmp_path / "Echo"
    sketch.mkdir()
    (sketch / "Echo.ino").write_text(ECHO)
    firmware = compile_sketch(sketch)
    per_ms = 16000
    schedule = [(0, "D", 7, 1), (150 * per_ms, "D", 7, 0), (250 * per_ms, "D", 7, 1)]
    run = run_firmware(firmware.elf, "atmega328p", 16_000_000, 400 * per_ms, schedule)
    assert (run.end_reason, run.end_cycle) == ("time", pytest.approx(400 * per_ms, abs=10))
    assert bytes(b for _, b in run.uart) == b"hello\r\n"
    echo = [(round(c / per_ms, 1), level) for c, port, bit, level in run.pins
            if (port, bit) == ("B", 0)]
    assert [level for _, level in echo][-3:] == [1, 0, 1]
    assert echo[-2][0] == pytest.approx(150, abs=0.1)      # copied within microseconds
    assert echo[-1][0] == pytest.approx(250, abs=0.1)
    blink = [c / per_ms for c, port, bit, level in run.pins if (port, bit) == ("B", 5)]
    assert blink[-3:] == pytest.approx([100, 200, 300], abs=1.1)     # millis() steps 1.024 ms
    assert [(round(c / per_ms), level) for c, _, _, level in run.driven] == \
        [(0, 1), (150, 0), (250, 1)]


def test_missing_simavr_names_the_debian_packages(tmp_path, monkeypatch):
    monkeypatch.setenv("COLC_SIMAVR_PREFIX", str(tmp_path))
    with pytest.raises(CompileError) as caught:
        harness_command()
    (diag,) = caught.value.diagnostics
    assert diag.message.startswith("simavr's headers are not installed")
    assert diag.notes == ("install the Debian packages libsimavr-dev, simavr "
                          "(apt-get install libsimavr-dev simavr)",)
