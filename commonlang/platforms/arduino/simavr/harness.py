"""Running AVR firmware in simavr: the harness (avr_harness.c) is built with the
system C compiler against libsimavr on first use and kept in colc's cache, keyed
by everything the binary depends on; `run_firmware` runs an .elf for a simulated
time, drives input pins on a schedule, and returns what the firmware did.

simavr installed elsewhere than /usr: set COLC_SIMAVR_PREFIX to its prefix.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.errors import firmware_error
from commonlang.platform.toolchain import install_hint
from commonlang.platforms.arduino.firmware.core_cache import cache_root

HARNESS_SOURCE = Path(__file__).with_name("avr_harness.c")
SIMAVR_PACKAGES = ("simavr", "libsimavr-dev")
_FLAGS = ("-O2", "-std=gnu99", "-w")


@dataclass(frozen=True)
class AvrRun:
    """What one firmware run produced; times are CPU cycles since reset."""

    uart: list[tuple[int, int]]     # (cycle, byte) sent on UART0
    trace: list[tuple[int, int]]    # (cycle, byte) written to the trace channel (GPIOR0)
    pins: list[tuple[int, str, int, int]]   # (cycle, port, bit, level) the firmware set
    driven: list[tuple[int, str, int, int]]     # ... and the harness drove
    end_cycle: int
    end_reason: str         # time | done | crashed | halted (a fault)
    stderr: str


def _simavr_prefix() -> Path:
    return Path(os.environ.get("COLC_SIMAVR_PREFIX") or "/usr")


def _compiler() -> str:
    for name in (os.environ.get("CC"), "cc", "gcc"):
        found = shutil.which(name) if name else None
        if found:
            return found
    raise firmware_error("no C compiler found to build the simavr harness (tried $CC, cc, "
                         "gcc)", notes=[install_hint(("gcc", *SIMAVR_PACKAGES))], code="E0803")


def _library_identity(prefix: Path) -> str:
    """Size and time of the libsimavr found under prefix, so an upgrade rebuilds."""
    found = []
    for folder in (prefix / "lib", *sorted((prefix / "lib").glob("*-linux-gnu*"))):
        for lib in sorted(folder.glob("libsimavr.*")):
            stat = lib.stat()
            found.append(f"{lib}:{stat.st_size}:{stat.st_mtime_ns}")
    return ";".join(found)


def harness_command(cache_dir: str | Path | None = None) -> Path:
    """The built harness, from colc's cache or compiled now; CompileError naming the
    Debian packages when simavr's headers or library are missing."""
    prefix = _simavr_prefix()
    include = prefix / "include" / "simavr"
    if not (include / "sim_avr.h").is_file():
        raise firmware_error(f"simavr's headers are not installed ({include}/sim_avr.h not "
                             f"found): colc sim runs Arduino sketches in simavr",
                             notes=[install_hint(SIMAVR_PACKAGES)], code="E0803")
    compiler = _compiler()
    source = HARNESS_SOURCE.read_bytes()
    libs = _library_identity(prefix)
    key = hashlib.sha256(b"\0".join([source, compiler.encode(), str(prefix).encode(),
                                     " ".join(_FLAGS).encode(), libs.encode()])).hexdigest()
    folder = cache_root(cache_dir) / "sim"
    exe = folder / f"avr_harness-{key[:20]}"
    if exe.is_file() and os.access(exe, os.X_OK):
        return exe
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise firmware_error(f"cannot write colc's cache {folder}: {exc.strerror}", code="E0713")
    libdirs = [prefix / "lib"] if prefix != Path("/usr") else []
    fd, temporary = tempfile.mkstemp(prefix=exe.name + ".", dir=folder)
    os.close(fd)
    argv = [compiler, *_FLAGS, str(HARNESS_SOURCE), f"-I{include}", "-o", temporary,
            *[f"-L{d}" for d in libdirs], *[f"-Wl,-rpath,{d}" for d in libdirs], "-lsimavr"]
    try:
        done = subprocess.run(argv, capture_output=True, text=True, errors="replace",
                              timeout=120, env={**os.environ, "LC_ALL": "C"})
    except (OSError, subprocess.TimeoutExpired) as exc:
        os.unlink(temporary)
        raise firmware_error(f"cannot build the simavr harness: {exc}", code="E0713")
    if done.returncode != 0:
        os.unlink(temporary)
        message = done.stderr.strip().splitlines()
        missing = any("-lsimavr" in line or "sim_avr.h" in line for line in message)
        raise firmware_error(
            "cannot build the simavr harness" + (": libsimavr is not installed" if missing
                                                 else ""),
            notes=[*message[-4:], install_hint(SIMAVR_PACKAGES)], code="E0713")
    # rename is atomic: a concurrent colc sees the old harness or the whole new one
    os.replace(temporary, exe)
    return exe


def run_firmware(elf: str | Path, mcu: str, clock_hz: int, end_cycle: int,
                 inputs: Iterable[tuple[int, str, int, int]] = (),
                 cache_dir: str | Path | None = None, timeout: float | None = None) -> AvrRun:
    """Run `elf` in simavr until `end_cycle`, applying `inputs` [(cycle, port, bit,
    level)] at their cycles; CompileError if simavr cannot run it."""
    exe = harness_command(cache_dir)
    schedule = "".join(f"{c} {p} {b} {level}\n" for c, p, b, level in sorted(inputs))
    try:
        done = subprocess.run([str(exe), str(elf), mcu, str(clock_hz), str(end_cycle)],
                              input=schedule, capture_output=True, text=True,
                              errors="replace", timeout=timeout)
    except subprocess.TimeoutExpired:
        raise firmware_error(f"simavr did not finish {end_cycle / clock_hz:g} s of "
                             f"simulated time within {timeout:g} s and was stopped", code="E0713")
    except OSError as exc:
        raise firmware_error(f"cannot run the simavr harness: {exc.strerror}", code="E0713")
    if done.returncode != 0:
        notes = done.stderr.strip().splitlines()[-4:]
        if "libsimavr" in done.stderr:
            notes.append(install_hint(SIMAVR_PACKAGES))
        raise firmware_error(f"simavr could not run {Path(elf).name} (exit status "
                             f"{done.returncode})", notes=notes, code="E0713")
    return _parse(done.stdout, done.stderr)


def _parse(stdout: str, stderr: str) -> AvrRun:
    uart: list[tuple[int, int]] = []
    trace: list[tuple[int, int]] = []
    pins: list[tuple[int, str, int, int]] = []
    driven: list[tuple[int, str, int, int]] = []
    end_cycle, reason = 0, "time"
    for line in stdout.splitlines():
        parts = line.split()
        # simavr itself prints a few lines (e.g. "Loaded 3094 .text"): not events
        if len(parts) == 3 and parts[0] == "U":
            uart.append((int(parts[1]), int(parts[2])))
        elif len(parts) == 3 and parts[0] == "T":
            trace.append((int(parts[1]), int(parts[2])))
        elif len(parts) == 4 and parts[0] in ("P", "I") and len(parts[2]) == 2:
            entry = (int(parts[1]), parts[2][0], int(parts[2][1]), int(parts[3]))
            (pins if parts[0] == "P" else driven).append(entry)
        elif len(parts) == 3 and parts[0] == "END":
            end_cycle, reason = int(parts[1]), parts[2]
    return AvrRun(uart, trace, pins, driven, end_cycle, reason, stderr)
