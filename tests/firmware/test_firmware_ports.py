"""`--port auto` and `colc ports`, with stand-in serial ports (no hardware in tests)."""

from __future__ import annotations

import io

import pytest
from firmware_testing import StandInPort

from commonlang.cli.main import Console
from commonlang.platforms.arduino.commands.boards import run_ports
from commonlang.diagnostics import CompileError
from commonlang.platforms.arduino import choose_port, serial_ports

UNO = StandInPort("/dev/ttyACM0", 0x2341, 0x0043, "Arduino Uno")
CLONE = StandInPort("/dev/ttyUSB0", 0x1A86, 0x7523, "USB2.0-Serial")
MEGA = StandInPort("/dev/ttyACM1", 0x2A03, 0x0042, "Mega")
MOUSE = StandInPort("/dev/ttyUSB9", 0x046D, 0xC52B, "Logitech receiver")
BUILTIN = StandInPort("/dev/ttyS0")


class Args:
    arduino_dir = None


def test_auto_picks_the_one_arduino(stand_in_ports):
    stand_in_ports([BUILTIN, MOUSE, CLONE])
    assert choose_port("auto") == "/dev/ttyUSB0"


def test_explicit_port_is_used_as_given(stand_in_ports):
    stand_in_ports([])
    assert choose_port("/dev/ttyXYZ") == "/dev/ttyXYZ"


def test_two_arduinos_need_a_choice(stand_in_ports):
    stand_in_ports([UNO, BUILTIN, CLONE])
    with pytest.raises(CompileError) as caught:
        choose_port("auto")
    [error] = caught.value.diagnostics
    assert error.message == "2 Arduino-like boards are connected; choose one with --port"
    assert error.notes == ("/dev/ttyACM0  2341:0043  uno (Arduino UNO)",
                           ("/dev/ttyUSB0  1a86:7523  CH340 USB-serial chip (Uno/Nano/Mega "
                           "clones)"))


def test_no_arduino_lists_what_was_seen(stand_in_ports):
    stand_in_ports([MOUSE])
    with pytest.raises(CompileError) as caught:
        choose_port("auto")
    assert caught.value.diagnostics[0].notes[0] == (
        "seen, but not Arduino-like: /dev/ttyUSB9  046d:c52b  Logitech receiver")


def test_boards_are_guessed_from_boards_txt(stand_in_ports):
    stand_in_ports([MEGA, UNO, StandInPort("/dev/ttyACM2", 0x2341, 0x0036, "Leonardo boot"),
                    StandInPort("/dev/ttyACM3", 0x2341, 0x7777, "?")])
    boards = {p.device: p.board for p in serial_ports()}
    assert boards == {"/dev/ttyACM0": "uno (Arduino UNO)",
                      "/dev/ttyACM1": "mega2560 (Arduino Mega or Mega 2560)",
                      "/dev/ttyACM2": "Arduino Leonardo",
                      "/dev/ttyACM3": "an Arduino board (unknown product id)"}


def test_ports_command_says_what_auto_does(stand_in_ports):
    stand_in_ports([BUILTIN, UNO])
    out = io.StringIO()
    assert run_ports(Args(), Console(out=out, err=io.StringIO())) == 0
    assert out.getvalue().splitlines() == [
        "/dev/ttyACM0  2341:0043  uno (Arduino UNO)",
        "/dev/ttyS0    -          n/a",
        "--port auto picks /dev/ttyACM0",
    ]


def test_ports_command_without_ports(stand_in_ports):
    stand_in_ports([])
    out = io.StringIO()
    run_ports(Args(), Console(out=out, err=io.StringIO()))
    assert out.getvalue() == "no serial ports found\n"


def test_ports_command_says_when_the_user_may_not_open_the_board(stand_in_ports, tmp_path,
                                                                 monkeypatch):
    # a device file this user may not open: as root every file opens, so the
    # permission check itself is the stand-in here
    device = tmp_path / "ttyACM0"
    device.write_text("")
    stand_in_ports([StandInPort(str(device), 0x2341, 0x0043, "Arduino Uno")])
    from commonlang.platforms.arduino.upload import ports

    monkeypatch.setattr(ports.os, "access", lambda path, mode: path != str(device))
    out = io.StringIO()
    assert run_ports(Args(), Console(out=out, err=io.StringIO())) == 0
    assert out.getvalue().splitlines()[-1] == (
        f"{device}: you may not open it: add your user to the 'dialout' group: sudo "
        "usermod -aG dialout $USER, then log out and in again")
