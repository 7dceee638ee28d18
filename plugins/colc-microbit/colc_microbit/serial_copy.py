"""`colc flash X --target Maqueen1 --serial PORT`: the program copied over the serial
line onto a micro:bit that runs MicroPython already, as the micro:bit's own file
tool microfs does it (its raw REPL, file by file), and started with a soft reset.

The .hex on the USB drive (deployer.py) is the usual way; this one keeps the
firmware and its other files, takes seconds instead of a re-flash, and reaches a
board whose drive is not mounted. Old pieces of an earlier program
(program_pieces.py) are removed, so that what runs is only this program.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from pathlib import Path

from colc_microbit import memory, program_pieces
from commonlang.platform.errors import firmware_error

BAUD = 115200
SOFT_RESET = b"\x04"
# what the firmware's REPL says while it is busy: Ctrl-C stops a running program
INTERRUPT = b"\x03\x03"


def copy(program: str, port: str, progress: Callable[[str], None]) -> int:
    """Copy the program's files (main.py and its pieces) to the micro:bit on `port`
    and start it; the number of files written."""
    import microfs
    import serial

    files = program_pieces.files(program, memory.loads_in_pieces(program))
    try:
        line = serial.Serial(port, BAUD, timeout=1, parity="N")
    except (OSError, ValueError) as exc:
        raise firmware_error(f"cannot open the serial port {port}: {exc}",
                             notes=["a micro:bit shows as /dev/ttyACM0 or similar; is it "
                                    "plugged in, and may you use the port (group "
                                    "dialout)?"], code="E0804") from None
    try:
        line.write(INTERRUPT)
        try:
            stale = [name for name in microfs.ls(serial=line)
                     if name.startswith("colc_piece") and name not in files]
            for name in stale:
                microfs.rm(name, serial=line)
            with tempfile.TemporaryDirectory(prefix="colc-microbit-") as folder:
                for name, text in files.items():
                    progress(f"colc: copying {name} ({len(text.encode())} bytes)")
                    path = Path(folder) / name
                    path.write_text(text, encoding="utf-8")
                    microfs.put(str(path), target=name, serial=line)
        except (OSError, ValueError) as exc:
            raise firmware_error(f"copying the program to the micro:bit on {port} "
                                 f"failed: {exc}",
                                 notes=["the micro:bit must run MicroPython (flash its "
                                        "firmware once: colc flash ... --drive)"],
                                 code="E0805") from None
        line.write(SOFT_RESET)
        line.flush()
    finally:
        line.close()
    return len(files)
