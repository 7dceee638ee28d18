"""Flashing with the real avrdude against a fake Uno bootloader on a loopback port."""

from __future__ import annotations

import pytest
from firmware_testing import BLINK, StandInPort, read_hex
from fake_stk500 import ATMEGA2560_SIGNATURE, FakeBootloader

from commonlang.diagnostics import CompileError
from commonlang.platforms.arduino import avrdude_command, board_profile, compile_sketch, flash

OTHER_328_SIGNATURE = bytes([0x1E, 0x95, 0x14])      # ATmega328 (no P)


@pytest.fixture(scope="module")
def blink_hex(tmp_path_factory):
    folder = tmp_path_factory.mktemp("flash") / "Blink"
    folder.mkdir()
    (folder / "Blink.ino").write_text(BLINK)
    cache = tmp_path_factory.getbasetemp() / "flash-core-cache"
    return compile_sketch(folder, "uno", cache_dir=cache).hex


@pytest.mark.parametrize("board", ["uno", "nano"])
def test_round_trip_writes_exactly_the_hex_image(board, blink_hex):
    image = read_hex(blink_hex)
    with FakeBootloader() as fake:
        result = flash(blink_hex, board=board, port=fake.address)
    assert bytes(fake.flash[:len(image)]) == image
    assert set(fake.flash[len(image):]) == {0xFF}
    assert fake.pages_written == -(-len(image) // 128)      # 128-byte pages
    assert result.port == fake.address
    assert list(result.command[1:9]) == ["-c", "arduino", "-p", "atmega328p",
                                         "-P", fake.address, "-b", "115200"]
    assert "bytes of flash verified" in result.output


def test_commands_follow_the_board_profile(tmp_path):
    hex_file = tmp_path / "x.hex"
    assert avrdude_command(board_profile("mega2560"), hex_file, "/dev/ttyACM0") == [
        "avrdude", "-c", "wiring", "-p", "atmega2560", "-P", "/dev/ttyACM0", "-b", "115200",
        "-D", "-U", f"flash:w:{hex_file}:i"]
    assert avrdude_command(board_profile("uno"), hex_file, "/dev/ttyUSB0", sync_attempts=2) == [
        "avrdude", "-c", "arduino", "-p", "atmega328p", "-P", "/dev/ttyUSB0", "-b", "115200",
        "-D", "-x", "attempts=2", "-U", f"flash:w:{hex_file}:i"]
    with pytest.raises(CompileError):
        avrdude_command(board_profile("uno"), tmp_path / "a:b.hex", "/dev/ttyUSB0")


def test_silent_bootloader_fails_within_avrdudes_retry_limit(blink_hex):
    with FakeBootloader(silent=True) as fake, pytest.raises(CompileError) as caught:
        flash(blink_hex, port=fake.address, sync_attempts=1, timeout=60)
    [error] = caught.value.diagnostics
    assert error.message == f"no bootloader answered on {fake.address} (1 attempt)"
    assert any("not in sync" in note for note in error.notes)
    # avrdude gave up by itself, within its retry limit: the 60 s timeout would have
    # been "did not finish within 60 s" (no wall-clock bound here: it flakes under load)


def test_subprocess_timeout_bounds_a_hanging_upload(blink_hex):
    # (the message is the timeout's own: no wall-clock bound, which flakes under load)
    with FakeBootloader(silent=True) as fake, pytest.raises(CompileError) as caught:
        flash(blink_hex, port=fake.address, sync_attempts=3, timeout=1.5)
    assert caught.value.diagnostics[0].message == (
        "avrdude did not finish within 1.5 s and was stopped")


def test_wrong_signature_is_named_and_nothing_is_written(blink_hex):
    with FakeBootloader(signature=OTHER_328_SIGNATURE) as fake, \
            pytest.raises(CompileError) as caught:
        flash(blink_hex, board="uno", port=fake.address)
    message = caught.value.diagnostics[0].message
    assert message.startswith(f"wrong device on {fake.address}: its chip signature is 1E 95 14")
    assert "has an ATmega328P, signature 1E 95 0F" in message
    assert fake.pages_written == 0


def test_a_mega_chip_on_the_uno_port(blink_hex):
    with FakeBootloader(signature=ATMEGA2560_SIGNATURE) as fake, \
            pytest.raises(CompileError) as caught:
        flash(blink_hex, board="uno", port=fake.address)
    assert "1E 98 01" in caught.value.diagnostics[0].message


def test_unopenable_port(blink_hex, tmp_path):
    with pytest.raises(CompileError) as caught:
        flash(blink_hex, port=str(tmp_path / "ttyNOTHERE"))
    [error] = caught.value.diagnostics
    assert error.message == f"cannot open serial port {tmp_path / 'ttyNOTHERE'}"
    assert any("No such file or directory" in note for note in error.notes)


def test_no_board_connected(blink_hex, stand_in_ports):
    stand_in_ports([StandInPort("/dev/ttyS0")])
    with pytest.raises(CompileError) as caught:
        flash(blink_hex, port="auto")
    [error] = caught.value.diagnostics
    assert error.message == "no Arduino board found on any serial port"
    assert "seen, but not Arduino-like: /dev/ttyS0  n/a" in error.notes


def test_missing_image(tmp_path):
    with pytest.raises(CompileError) as caught:
        flash(tmp_path / "nothing.hex")
    assert caught.value.diagnostics[0].message == f"no firmware image '{tmp_path / 'nothing.hex'}'"


def test_missing_avrdude_names_the_package(blink_hex, tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(CompileError) as caught:
        flash(blink_hex, port="/dev/ttyUSB0")
    [error] = caught.value.diagnostics
    assert error.message == "avrdude not found on PATH"
    assert error.notes == ("install the Debian package avrdude (apt-get install avrdude)",)


def test_missing_compiler_names_the_packages(make_sketch, tmp_path, monkeypatch):
    folder = make_sketch("Blink", BLINK)
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(CompileError) as caught:
        compile_sketch(folder)
    [error] = caught.value.diagnostics
    assert error.message.startswith("avr-gcc, avr-g++, avr-gcc-ar, avr-objcopy, avr-size not found")
    assert error.notes == (("install the Debian packages binutils-avr, gcc-avr "
                           "(apt-get install binutils-avr gcc-avr)"),)
