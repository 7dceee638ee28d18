"""A micro:bit in QEMU: Debian's MicroPython firmware booted in
`qemu-system-arm -M microbit`, driven over its emulated UART as a person at the
REPL would (or microfs does): the raw REPL (Ctrl-A) runs code, files are written
in short chunks, each acknowledged before the next, so nothing overflows the
firmware's small serial buffer.

The clock is QEMU's instruction counter (`-icount shift=6,sleep=off`): 64 ns an
instruction, about a 16 MHz Cortex-M0's pace, and no wall-clock time lost while
the firmware sleeps, so a run takes the same simulated time on a busy machine as
on an idle one and simulated seconds pass faster than real ones.
"""

from __future__ import annotations

import os
import select
import shutil
import subprocess
import time
from pathlib import Path

from commonlang.platform.errors import firmware_error
from commonlang.platform.toolchain import install_hint

FIRMWARE = Path("/usr/share/firmware-microbit-micropython/firmware.hex")
QEMU = "qemu-system-arm"
ICOUNT = "shift=6,sleep=off"
# The firmware's serial input buffer is about 64 bytes, and the raw REPL takes a
# command only as fast as it reads it: a longer command loses bytes. Every command
# sent stays below COMMAND_LIMIT; a file goes in chunks of CHUNK bytes.
COMMAND_LIMIT = 60
CHUNK = 24
BOOT_S = 20.0
RAW_PROMPT = b"raw REPL; CTRL-B to exit\r\n>"


def firmware_path() -> Path:
    """The MicroPython firmware image (COLC_MICROBIT_FIRMWARE, else Debian's)."""
    return Path(os.environ.get("COLC_MICROBIT_FIRMWARE", FIRMWARE))


def need_qemu() -> None:
    """Fail with the install step when QEMU or the firmware is missing."""
    if shutil.which(QEMU) is None:
        raise firmware_error(f"{QEMU} is not installed: colc sim runs micro:bit programs "
                             "on the real firmware in QEMU",
                             notes=[install_hint("qemu-system-arm")], code="E0803")
    if not firmware_path().is_file():
        raise firmware_error(f"the micro:bit's MicroPython firmware is not at "
                             f"{firmware_path()}",
                             notes=[install_hint("firmware-microbit-micropython")],
                             code="E0803")


class Board:
    """One booted micro:bit; `with Board() as board:` stops QEMU at the end."""

    def __init__(self, image: Path | None = None, raw: bool = True) -> None:
        need_qemu()
        image = image or firmware_path()
        self.process = subprocess.Popen(
            [QEMU, "-M", "microbit", "-device", f"loader,file={image}", "-nographic",
             "-serial", "stdio", "-monitor", "none", "-icount", ICOUNT],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        self.pending = b""
        try:
            self.banner = self.read_until(b">>> ", BOOT_S) if raw else b""
            if raw:
                self._write(b"\x01")
                self.read_until(RAW_PROMPT, BOOT_S)
        except BaseException:
            self.close()
            raise

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()
        for stream in (self.process.stdin, self.process.stdout):
            try:
                if stream is not None:
                    stream.close()
            except OSError:
                pass

    def _write(self, data: bytes) -> None:
        assert self.process.stdin is not None           # (stdin=PIPE)
        self.process.stdin.write(data)
        self.process.stdin.flush()

    def read_some(self, timeout_s: float) -> bytes:
        """What the UART sent within timeout_s (b"" when nothing)."""
        if self.pending:
            data, self.pending = self.pending, b""
            return data
        assert self.process.stdout is not None          # (stdout=PIPE)
        ready, _, _ = select.select([self.process.stdout], [], [], timeout_s)
        if not ready:
            return b""
        data = os.read(self.process.stdout.fileno(), 65536)
        if not data:
            raise firmware_error("QEMU stopped: the micro:bit's emulator ended", code="E0713")
        return data

    def read_until(self, marker: bytes, timeout_s: float) -> bytes:
        """Everything up to and with `marker`; an error after timeout_s."""
        got = b""
        deadline = time.monotonic() + timeout_s
        while marker not in got:
            left = deadline - time.monotonic()
            if left <= 0:
                raise firmware_error(f"the micro:bit in QEMU did not answer within "
                                     f"{timeout_s:g} s", notes=[got[-300:].decode(
                                         "utf-8", "replace")], code="E0713")
            got += self.read_some(min(left, 0.5))
        at = got.index(marker) + len(marker)
        self.pending = got[at:] + self.pending
        return got[:at]

    def execute(self, code: str, timeout_s: float = 20.0) -> str:
        """Run code (shorter than COMMAND_LIMIT) at the raw REPL; its output (an
        error's traceback included)."""
        self._send(code)
        self.read_until(b"OK", timeout_s)
        out = self.read_until(b"\x04>", timeout_s)
        text, _, errors = out[:-2].partition(b"\x04")
        return (text + errors).decode("utf-8", "replace").replace("\r\n", "\n")

    def _send(self, code: str):
        command = code.encode("utf-8") + b"\x04"
        if len(command) > COMMAND_LIMIT:
            raise ValueError(f"a raw REPL command of {len(command)} bytes would overflow "
                             f"the firmware's serial buffer")
        self._write(command)

    def restart(self) -> None:
        """Restart MicroPython (a soft reset from the friendly REPL: the files
        stay), which runs main.py from a fresh heap as at power-on; read its output
        with read_some. The REPL that follows it is the friendly one (>>>)."""
        self._write(b"\x02")
        self.read_until(b">>> ", BOOT_S)
        self._write(b"\x04")
        self.read_until(b"soft reboot\r\n", BOOT_S)

    def put(self, name: str, text: str) -> None:
        """Write a file into the firmware's file system, a chunk a command."""
        data = text.encode("utf-8")
        out = self.execute(f"_f=open({name!r},'wb')\n_w=_f.write")
        at = 0
        while at < len(data):
            # as many bytes as fit the command once escaped
            size = CHUNK
            while len(repr(data[at:at + size])) > COMMAND_LIMIT - 5:
                size -= 1
            out += self.execute(f"_w({data[at:at + size]!r})")
            at += size
        out += self.execute("_f.close()\ndel _f,_w")
        if out.strip():
            raise firmware_error(f"writing {name} to the micro:bit in QEMU failed",
                                 notes=out.strip().splitlines()[-3:], code="E0713")
