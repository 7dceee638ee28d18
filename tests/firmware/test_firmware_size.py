"""Firmware that does not fit its board is refused with the numbers a user can act on."""

from __future__ import annotations

import dataclasses

import pytest
from firmware_testing import BLINK

from commonlang.diagnostics import CompileError
from commonlang.platforms.arduino import board_profile, compile_sketch
from commonlang.platforms.arduino.firmware.build_flags import build_flags
from commonlang.platforms.arduino.firmware.size_report import (
    FirmwareSize,
    check_fits,
    flash_line,
    parse_avr_size,
    ram_line,
)

# 40 KB of PROGMEM tables: more than an Uno's 32 KB (one AVR array is at most 32767 B).
BIG_FLASH = """\
const uint8_t tableA[20000] PROGMEM = {1, 2, 3};
const uint8_t tableB[20000] PROGMEM = {4, 5, 6};
volatile uint8_t sink;
void setup() {}
void loop() {
  static uint16_t i;
  i = (i + 1) % sizeof(tableA);
  sink = pgm_read_byte(&tableA[i]) + pgm_read_byte(&tableB[i]);
}
"""

BIG_RAM = """\
volatile uint8_t buffer[3000];
void setup() {}
void loop() { buffer[millis() % sizeof(buffer)] = 1; }
"""

# Fits the 32 KB chip (so the linker accepts it) but not the 32256 B left by the
# Uno's bootloader.
JUST_TOO_BIG = BIG_FLASH.replace("20000", "16000")


def test_40k_progmem_does_not_fit_an_uno(make_sketch, core_cache):
    folder = make_sketch("Big", BIG_FLASH)
    with pytest.raises(CompileError) as caught:
        compile_sketch(folder, cache_dir=core_cache)
    [error] = caught.value.diagnostics
    assert error.file == str(folder / "Big.ino")
    assert error.message.startswith("the firmware does not fit the Arduino UNO (uno): it "
                                    "needs 4")
    assert "more than the 32256 available" in error.message
    assert error.notes[0].startswith("Sketch uses 4") and "Maximum is 32256 bytes." in error.notes[0]
    assert "Sketch too big" in error.notes[1]
    assert not (folder / "Big.ino.hex").exists()


def test_the_same_sketch_fits_a_mega(make_sketch, core_cache):
    result = compile_sketch(make_sketch("Big", BIG_FLASH), "mega2560", cache_dir=core_cache)
    assert 40000 < result.flash_used < result.flash_max


def test_bootloader_space_is_not_program_space(make_sketch, core_cache):
    with pytest.raises(CompileError) as caught:
        compile_sketch(make_sketch("Edge", JUST_TOO_BIG), cache_dir=core_cache)
    message = caught.value.diagnostics[0].message
    used = int(message.split("needs ")[1].split(" bytes")[0])
    assert 32256 < used < 32768


def test_too_many_globals_for_the_ram(make_sketch, core_cache):
    with pytest.raises(CompileError) as caught:
        compile_sketch(make_sketch("Ram", BIG_RAM), cache_dir=core_cache)
    [error] = caught.value.diagnostics
    assert "its global variables need 30" in error.message
    assert "the 2048 available" in error.message
    assert error.notes[0].startswith("Global variables use 30")
    assert "leaving -9" in error.notes[0]


AVR_SIZE_A = """\
x.elf  :
section                     size      addr
.data                         22   8388864
.text                       1346         0
.bss                         186   8388886
.noinit                        4   8389072
.eeprom                       10   8454144
.comment                      17         0
.debug_info                 5000         0
Total                       6585
"""


def test_sizes_sum_the_sections_arduino_cli_sums():
    profile = board_profile("uno")
    size = parse_avr_size(AVR_SIZE_A, build_flags(profile, 5))
    assert size == FirmwareSize(flash=1346 + 22, ram=22 + 186 + 4, eeprom=10)


def test_report_lines_round_down_like_arduino_cli():
    assert flash_line(928, 32256) == ("Sketch uses 928 bytes (2%) of program storage space. "
                                      "Maximum is 32256 bytes.")
    assert ram_line(2047, 2048) == ("Global variables use 2047 bytes (99%) of dynamic memory, "
                                    "leaving 1 bytes for local variables. Maximum is 2048 bytes.")


def test_low_memory_warning_when_the_board_sets_a_threshold():
    profile = dataclasses.replace(board_profile("uno"), warn_data_percentage=75)
    assert check_fits(FirmwareSize(1000, 1500, 0), profile) == []
    [warning] = check_fits(FirmwareSize(1000, 1600, 0), profile)
    assert warning.message == "Low memory available, stability problems may occur."


def test_blink_fits_with_room_to_spare(make_sketch, core_cache):
    result = compile_sketch(make_sketch("Blink", BLINK), cache_dir=core_cache)
    assert result.warnings == ()
    assert result.flash_used < 2000
