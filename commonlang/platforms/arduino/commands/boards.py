"""`colc ports` and `colc boards`: what serial ports and board profiles colc sees.

The firmware package is imported when a command runs, not when the CLI starts:
every `colc` invocation builds the whole argument parser.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.platform.options import CommandConsole, Subcommands


def register(sub: Subcommands) -> None:
    """Add the `ports` and `boards` subcommands to argparse subparsers `sub`."""
    ports = sub.add_parser("ports", help="list serial ports and the Arduino boards on them",
                           description="List serial ports with their USB VID:PID and the "
                                       "board each probably is; says which one "
                                       "`--port auto` would flash.")
    _add_arduino_dir(ports)
    ports.set_defaults(func=run_ports)
    boards = sub.add_parser("boards", help="list the Arduino boards colc can build for",
                            description="List colc's board profiles as read from the "
                                        "Arduino core's boards.txt.")
    _add_arduino_dir(boards)
    boards.set_defaults(func=run_boards)


def _add_arduino_dir(parser) -> None:
    from commonlang.platforms.arduino.upload.deployer import ARDUINO_CORE_OPTIONS

    for option in ARDUINO_CORE_OPTIONS:          # the same as colc flash's
        parser.add_argument(*option.flags, **option.settings)


def run_ports(args: argparse.Namespace, console: CommandConsole) -> int:
    """List serial ports; the last line says what `--port auto` would do."""
    from commonlang.platforms.arduino import serial_ports
    from commonlang.platforms.arduino.upload.ports import PERMISSION_HINT, describe, forbidden

    ports = serial_ports(args.arduino_dir)
    if not ports:
        console.info("no serial ports found")
        return 0
    width = max(len(p.device) for p in ports)
    for port in ports:
        usb = port.usb_id or "-"
        what = port.board or port.description or "no USB id"
        console.info(f"{port.device:<{width}}  {usb:<9}  {what}")
    candidates = [p for p in ports if p.arduino_like]
    if len(candidates) == 1:
        console.info(f"--port auto picks {candidates[0].device}")
    elif not candidates:
        console.info("--port auto finds no Arduino-like port")
    else:
        console.info(f"--port auto finds {len(candidates)} Arduino-like ports: "
                     "name one with --port")
    for port in candidates:
        console.detail(describe(port))
        if forbidden(port.device):        # before a flash fails on it
            console.info(f"{port.device}: you may not open it: {PERMISSION_HINT}")
    return 0


def run_boards(args: argparse.Namespace, console: CommandConsole) -> int:
    from commonlang.platforms.arduino import board_names, board_profile
    from commonlang.platforms.arduino.firmware.platform_dir import find_platform

    """List the board profiles with the numbers read from boards.txt."""
    platform = find_platform(args.arduino_dir)
    rows = [("board", "MCU", "clock", "flash", "RAM", "upload", "boards.txt")]
    notes = []
    for name in board_names():
        profile = board_profile(name, args.arduino_dir)
        entry = profile.board_id + (f", cpu={profile.cpu_option}" if profile.cpu_option else "")
        rows.append((name, profile.mcu, f"{profile.clock_hz / 1e6:g} MHz",
                     f"{profile.flash_max} B", f"{profile.ram_max} B",
                     f"{profile.protocol} @ {profile.speed} baud",
                     f"{entry} ({profile.title})"))
        if profile.cpu_note:
            notes.append(f"{name}: {profile.cpu_note}")
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    for row in rows:
        console.info("  ".join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip())
    for note in notes:
        console.info(note)
    console.info(f"core: {platform}")
    return 0
