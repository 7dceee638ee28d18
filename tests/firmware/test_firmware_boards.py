"""Board profiles are read from the core's boards.txt, and the core is found where
Debian, arduino-cli or the user put it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from commonlang.diagnostics import CompileError
from commonlang.platforms.arduino import board_names, board_profile
from commonlang.platforms.arduino.firmware.platform_dir import DEBIAN_PLATFORM, find_platform


def copy_platform(destination, edit=None):
    """A copy of Debian's core (boards.txt edited by `edit`) at `destination`."""
    shutil.copytree(DEBIAN_PLATFORM, destination, symlinks=True)
    if edit:
        boards = destination / "boards.txt"
        boards.write_text(edit(boards.read_text()))
    return destination


def test_profiles_carry_boards_txt_numbers():
    uno, nano, mega = (board_profile(name) for name in ("uno", "nano", "mega2560"))
    assert board_names() == ("uno", "nano", "mega2560")
    assert (uno.mcu, uno.clock_hz, uno.variant, uno.protocol, uno.speed) == (
        "atmega328p", 16_000_000, "standard", "arduino", 115200)
    # The Nano's default cpu option is the new bootloader at 115200, not 57600.
    assert (nano.cpu_option, nano.speed, nano.flash_max, nano.variant) == (
        "atmega328", 115200, 30720, "eightanaloginputs")
    assert "atmega328" in nano.cpu_note
    assert (mega.board_id, mega.mcu, mega.protocol, mega.flash_max, mega.ram_max) == (
        "mega", "atmega2560", "wiring", 253952, 8192)
    assert (0x2341, 0x0043) in uno.usb_ids


def test_numbers_are_read_not_built_in(tmp_path):
    platform = copy_platform(tmp_path / "avr", lambda text: text.replace(
        "uno.upload.maximum_size=32256", "uno.upload.maximum_size=30000"))
    assert board_profile("uno", arduino_dir=platform).flash_max == 30000
    assert board_profile("uno").flash_max == 32256


def test_missing_key_is_a_clear_error(tmp_path):
    platform = copy_platform(tmp_path / "avr", lambda text: text.replace(
        "uno.build.mcu=atmega328p\n", ""))
    with pytest.raises(CompileError) as caught:
        board_profile("uno", arduino_dir=platform)
    assert caught.value.diagnostics[0].message == f"{platform / 'boards.txt'} has no uno.build.mcu"


def test_unknown_board():
    with pytest.raises(CompileError) as caught:
        board_profile("leonardo")
    assert caught.value.diagnostics[0].notes == ("known boards: uno, nano, mega2560",)


def test_core_found_from_env_var_ide_layout_and_arduino_cli(tmp_path, monkeypatch):
    ide = tmp_path / "ide"
    copy_platform(ide / "hardware" / "arduino" / "avr")
    monkeypatch.setenv("COLC_ARDUINO_DIR", str(ide))
    assert find_platform() == (ide / "hardware" / "arduino" / "avr").resolve()
    # The argument wins over the variable.
    assert find_platform(DEBIAN_PLATFORM) == DEBIAN_PLATFORM.resolve()
    data = tmp_path / "arduino15"
    versions = data / "packages" / "arduino" / "hardware" / "avr"
    copy_platform(versions / "1.8.6")
    copy_platform(versions / "1.8.10")
    monkeypatch.setenv("COLC_ARDUINO_DIR", str(data))
    assert find_platform() == (versions / "1.8.10").resolve()       # newest, numerically


def test_bad_arduino_dir_says_what_was_expected(tmp_path):
    with pytest.raises(CompileError) as caught:
        find_platform(tmp_path)
    [error] = caught.value.diagnostics
    # (the option's name since --arduino-dir became --arduino-core)
    assert error.message == f"no Arduino AVR core in '{tmp_path}' (from --arduino-core)"


def test_boards_command(tmp_path):
    run = subprocess.run([sys.executable, "-m", "commonlang", "boards"], check=False,
                         capture_output=True, text=True, cwd=tmp_path, env=_env())
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines[0].split() == ["board", "MCU", "clock", "flash", "RAM", "upload", "boards.txt"]
    assert lines[1].split()[:8] == ["uno", "atmega328p", "16", "MHz", "32256", "B", "2048", "B"]
    assert "wiring @ 115200 baud" in lines[3]
    assert any(line.startswith("nano: cpu option 'atmega328'") for line in lines)


def test_cli_errors_have_no_traceback(tmp_path):
    run = subprocess.run([sys.executable, "-m", "commonlang", "boards", "--arduino-dir",
                          str(tmp_path)], check=False, capture_output=True, text=True,
                         env=_env())
    assert run.returncode == 1
    assert "Traceback" not in run.stderr
    assert f"no Arduino AVR core in '{tmp_path}'" in run.stderr


def _env():
    root = Path(__file__).resolve().parents[2]
    env = dict(os.environ)
    env["PYTHONPATH"] = f"{root}{os.pathsep}{env.get('PYTHONPATH', '')}"
    return env
