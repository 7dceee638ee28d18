"""Flashing a .hex image with avrdude, and turning avrdude's failures into plain errors.

The command is the Arduino IDE's upload recipe (`-p MCU -c PROTOCOL -P PORT -b BAUD -D
-U flash:w:FILE:i`, -D because the bootloaders erase each page as they write it),
built by a pure function so it can be tested without a board. avrdude retries the
bootloader handshake on its own (`-x attempts=N` for the STK500v1 `arduino` protocol);
a subprocess timeout bounds the whole run in case a port never answers at all.
"""

from __future__ import annotations

import re
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.platform.errors import firmware_error
from commonlang.platform.toolchain import find_tools, tool_environment
from commonlang.platforms.arduino.firmware.arduino_tools import tool_dirs
from commonlang.platforms.arduino.firmware.avr_toolchain import AVR_PACKAGES
from commonlang.platforms.arduino.firmware.boards import BoardProfile, board_profile
from commonlang.platforms.arduino.upload.ports import PERMISSION_HINT, choose_port

if TYPE_CHECKING:
    from commonlang.platform.diagnostics import CompileError

DEFAULT_TIMEOUT = 120.0
# avrdude's own default is 10 handshakes of ~6 s each when nothing answers; a board
# whose bootloader did not answer the first 3 will not answer the 4th.
DEFAULT_SYNC_ATTEMPTS = 3

_NOISE = re.compile(r'ioctl\("TIOCM[GS]ET"\)')    # DTR toggling on a net: port
_SIGNATURE_EXPECTED = re.compile(r"expected signature for (?P<part>.+?) is (?P<sig>[0-9A-Fa-f ]+)")
_SIGNATURE_FOUND = re.compile(
    r"device signature = 0x(?P<sig>[0-9a-fA-F]+)(?: \((?:probably )?(?P<guess>[^)]*)\))?")


@dataclass(frozen=True)
class FlashResult:
    """A finished upload: where it went, the command, and avrdude's full output."""

    port: str
    command: tuple[str, ...]
    output: str


def avrdude_command(profile: BoardProfile, hex_path: str | Path, port: str,
                    sync_attempts: int | None = None,
                    avrdude: str = "avrdude") -> list[str]:
    """The avrdude command line that writes `hex_path` to the board on `port`."""
    hex_path = str(hex_path)
    if ":" in hex_path:
        # avrdude splits -U on ':'; such a path would be read as another argument.
        raise firmware_error(f"avrdude cannot take a file name containing ':': {hex_path}")
    argv = [avrdude, "-c", profile.protocol, "-p", profile.mcu, "-P", port,
            "-b", str(profile.speed), "-D"]
    # an Arduino-installed avrdude keeps its configuration beside it, not in /etc,
    # and is always given it (-C), as the Arduino IDE does
    conf = Path(avrdude).resolve().parent.parent / "etc" / "avrdude.conf"
    if conf.is_file():
        argv[1:1] = ["-C", str(conf)]
    if sync_attempts and profile.protocol == "arduino":
        argv += ["-x", f"attempts={int(sync_attempts)}"]
    argv += ["-U", f"flash:w:{hex_path}:i"]
    return argv


def flash(hex_path: str | Path, board: str = "uno", port: str = "auto",
          timeout: float = DEFAULT_TIMEOUT,
          sync_attempts: int = DEFAULT_SYNC_ATTEMPTS, arduino_dir: str | Path | None = None
          ) -> FlashResult:
    """Write the firmware `hex_path` to a `board` on serial `port` ("auto": the one
    connected Arduino-like port). Raises CompileError with the reason when it fails."""
    hex_file = Path(hex_path).expanduser().resolve()
    if not hex_file.is_file():
        raise firmware_error(f"no firmware image '{hex_path}'",
                             notes=["build it first (colc build --compile)"])
    profile = board_profile(board, arduino_dir)
    first, after = tool_dirs("avrdude", profile.platform)
    avrdude = find_tools("avrdude", packages=AVR_PACKAGES, first=first, after=after)["avrdude"]
    device = choose_port(port, arduino_dir)
    argv = avrdude_command(profile, hex_file, device, sync_attempts, avrdude)
    try:
        run = subprocess.run(argv, check=False, capture_output=True, text=True, errors="replace",
                             timeout=timeout, env=tool_environment(),
                             stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        raise firmware_error(
            f"avrdude did not finish within {timeout:g} s and was stopped",
            notes=[(f"nothing on {device} completed the upload; check the port and that "
                   f"the board is '{profile.name}' ({profile.title})")], file=hex_file)
    except OSError as exc:
        raise firmware_error(f"cannot run avrdude: {exc.strerror}")
    output = run.stdout + run.stderr
    if run.returncode != 0:
        raise upload_error(output, profile, device, hex_file, sync_attempts)
    return FlashResult(device, tuple(argv), output)


def _messages(output: str) -> list[str]:
    lines = []
    for line in output.splitlines():
        text = line.strip()
        if text.startswith("avrdude") and ("error" in text or "warning" in text) \
                and not _NOISE.search(text):
            lines.append(text)
    return lines


def upload_error(output: str, profile: BoardProfile, port: str, hex_file: Path,
                 sync_attempts: int | None = None) -> CompileError:
    """The CompileError that says why avrdude failed, from its output."""
    messages = _messages(output)
    text = "\n".join(messages)
    notes = messages[-10:]
    expected = _SIGNATURE_EXPECTED.search(text)
    if expected:
        found = _SIGNATURE_FOUND.search(output)
        got = " ".join(re.findall("..", found.group("sig").upper())) if found else "?"
        guess = f" (avrdude: probably {found.group('guess')})" \
            if found and found.group("guess") else ""
        return firmware_error(
            f"wrong device on {port}: its chip signature is {got}{guess}; board "
            f"'{profile.name}' ({profile.title}) has an {expected.group('part')}, "
            f"signature {expected.group('sig').strip()}",
            notes=[("choose the board that is connected with --board "
                   "(`colc boards` lists them)")] + notes, file=hex_file, code="E0805")
    if re.search(r"cannot open port|cannot connect|can't open device|cannot set attributes",
                 text):
        hint = []
        if "Permission denied" in text:
            hint = [PERMISSION_HINT]
        return firmware_error(f"cannot open serial port {port}",
                              notes=hint + notes, file=hex_file, code="E0805")
    if re.search(r"not responding|not in sync|cannot get into sync|out of sync", text):
        attempts = sync_attempts or 10
        return firmware_error(
            f"no bootloader answered on {port} ({attempts} attempt"
            f"{'s' if attempts != 1 else ''})",
            notes=[(f"check that {port} is the board, that no serial monitor has it open, "
                   f"and that the board is '{profile.name}' ({profile.title}, bootloader "
                   f"at {profile.speed} baud)")]
            + notes, file=hex_file, code="E0805")
    if "verification error" in text or "verify error" in text:
        return firmware_error(f"flash verification failed on {port}: the board's flash "
                              f"differs from {hex_file.name}", notes=notes, file=hex_file,
                              code="E0805")
    return firmware_error("avrdude failed to write the firmware", notes=notes, file=hex_file,
                          code="E0805")
