"""`colc monitor`: show what a robot prints on its serial port (the Arduino
sketches' Serial output, a fault's "FILE:LINE: division by zero"), until Ctrl-C.

The VS Code extension's *Serial monitor* command runs it in a terminal."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from commonlang.platform.options import add_baud_option, add_duration_option, add_port_option

if TYPE_CHECKING:
    from commonlang.platform.options import CommandConsole, Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("monitor", help="print what a board sends on its serial port",
                       description="Open a serial port and print what arrives, until "
                                   "Ctrl-C (or --duration).")
    add_port_option(p)
    add_baud_option(p)
    add_duration_option(p, old_seconds=True)
    p.set_defaults(func=run_monitor, failed_note=None)


def run_monitor(args: argparse.Namespace, console: CommandConsole) -> int:
    import sys
    import time

    import serial

    from commonlang.platform.errors import UsageError
    from commonlang.platforms.arduino import choose_port

    port = choose_port(args.port)
    try:
        link = serial.serial_for_url(port, baudrate=args.baud, timeout=0.1)
    except (serial.SerialException, ValueError) as exc:
        from commonlang.platforms.arduino.upload.ports import PERMISSION_HINT

        hint = f"; {PERMISSION_HINT}" if "Permission denied" in str(exc) else ""
        raise UsageError(f"cannot open {port}: {exc}{hint}") from None
    print(f"colc: {port} at {args.baud} baud; Ctrl-C ends", file=sys.stderr, flush=True)
    end = time.monotonic() + args.duration / 1000 if args.duration else None
    out = sys.stdout.buffer
    with link:
        while end is None or time.monotonic() < end:
            data = link.read(256)
            if data:
                out.write(data)
                out.flush()
    return 0
