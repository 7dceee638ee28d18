"""Serial ports that may be Arduino boards: listing them, guessing the board, and
picking the one to flash when the user says `--port auto`.

USB ids come from pyserial's `serial.tools.list_ports.comports()`. A port is
Arduino-like if its USB id is Arduino's own (2341:*, 2a03:*) or one of the USB-serial
chips used on Arduino boards and clones (CH340, FTDI FT232R, CP210x); the board is
named from the ids listed in the core's boards.txt where possible.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import serial.tools.list_ports

from commonlang.platform.diagnostics import CompileError
from commonlang.platform.errors import firmware_error
from commonlang.platforms.arduino.firmware.boards import (
    board_names,
    board_profile,
    usb_board_titles,
)
from commonlang.platforms.arduino.firmware.platform_dir import find_platform

_ARDUINO_VENDORS = {0x2341: "Arduino", 0x2A03: "Arduino.org"}
_USB_SERIAL_CHIPS = {
    (0x1A86, 0x7523): "CH340 USB-serial chip (Uno/Nano/Mega clones)",
    (0x0403, 0x6001): "FTDI FT232R USB-serial chip (older Nano, Duemilanove)",
    (0x10C4, 0xEA60): "CP210x USB-serial chip (clones)",
}


@dataclass(frozen=True)
class SerialPort:
    """One serial port and what colc makes of it."""

    device: str
    vid: int | None
    pid: int | None
    description: str
    board: str          # the guessed board, "" when the port looks like no Arduino

    @property
    def usb_id(self) -> str:
        return f"{self.vid:04x}:{self.pid:04x}" if self.vid is not None else ""

    @property
    def arduino_like(self) -> bool:
        return is_arduino_like(self.vid, self.pid)


def is_arduino_like(vid: int | None, pid: int | None) -> bool:
    """True for USB ids of Arduino boards and of the USB-serial chips they use."""
    if vid is None:
        return False
    return vid in _ARDUINO_VENDORS or (vid, pid) in _USB_SERIAL_CHIPS


def _usb_guesses(arduino_dir):
    """(vid, pid) -> board text, from boards.txt (empty when no core is installed:
    listing ports must work without one)."""
    try:
        platform = find_platform(arduino_dir)
        titles = usb_board_titles(platform)
        profiles = {usb_id: name for name in board_names()
                    for usb_id in board_profile(name, arduino_dir).usb_ids}
    except CompileError:
        return {}
    return {usb_id: (f"{profiles[usb_id]} ({title})" if usb_id in profiles else title)
            for usb_id, title in titles.items()}


def guess_board(vid, pid, guesses) -> str:
    """What board a USB id probably is; "" for a port that is no Arduino."""
    if vid is None:
        return ""
    if (vid, pid) in guesses:
        return guesses[(vid, pid)]
    if (vid, pid) in _USB_SERIAL_CHIPS:
        return _USB_SERIAL_CHIPS[(vid, pid)]
    if vid in _ARDUINO_VENDORS:
        return f"an {_ARDUINO_VENDORS[vid]} board (unknown product id)"
    return ""


def serial_ports(arduino_dir: str | Path | None = None) -> list[SerialPort]:
    """Every serial port of this machine, Arduino-like or not, sorted by device."""
    guesses = _usb_guesses(arduino_dir)
    ports = []
    for info in serial.tools.list_ports.comports():
        ports.append(SerialPort(info.device, info.vid, info.pid,
                                info.description or "", guess_board(info.vid, info.pid,
                                                                    guesses)))
    return sorted(ports, key=lambda p: p.device)


def describe(port: SerialPort) -> str:
    """One line about a port, for messages and `colc ports`."""
    parts = [port.device]
    if port.usb_id:
        parts.append(port.usb_id)
    parts.append(port.board or port.description or "no USB id")
    return "  ".join(parts)


# Linux gives serial ports to the group dialout; a user outside it gets "Permission
# denied" from avrdude and from the monitor alike (docs/getting-started.md)
PERMISSION_HINT = ("add your user to the 'dialout' group: sudo usermod -aG dialout $USER, "
                   "then log out and in again")


def forbidden(device: str) -> bool:
    """Whether a serial port that exists cannot be opened by this user (on Linux: not
    in the group dialout); then PERMISSION_HINT says what to do."""
    return os.path.exists(device) and not os.access(device, os.R_OK | os.W_OK)


def choose_port(port: str = "auto", arduino_dir: str | Path | None = None) -> str:
    """`port` itself, or for "auto" the one connected Arduino-like port."""
    if port and port != "auto":
        return port
    ports = serial_ports(arduino_dir)
    candidates = [p for p in ports if p.arduino_like]
    if len(candidates) == 1:
        return candidates[0].device
    if not candidates:
        others = [f"seen, but not Arduino-like: {describe(p)}" for p in ports]
        raise firmware_error("no Arduino board found on any serial port",
                             notes=others + [("connect the board by USB, or name its "
                                             "port with --port")], code="E0804")
    raise firmware_error(
        f"{len(candidates)} Arduino-like boards are connected; choose one with --port",
        notes=[describe(p) for p in candidates], code="E0804")
