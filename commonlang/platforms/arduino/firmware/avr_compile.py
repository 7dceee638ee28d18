"""Compiling a sketch folder into firmware for one board: `compile_sketch`.

The steps are the Arduino IDE's, driven directly: the cached core (core_cache), the
libraries the sketch includes (libraries), compile every unit, link with LTO, make
the .hex, measure it and refuse what does not fit. Objects go to a temporary folder;
only a firmware that fits is copied next to the .ino, each file written under a
temporary name and renamed, so a failed build never replaces a good one.
"""

from __future__ import annotations

import dataclasses
import os
import re
import shutil
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.diagnostics import CompileError, Diagnostic, Severity
from commonlang.platform.errors import firmware_error
from commonlang.platform.toolchain import run_tool
from commonlang.platforms.arduino.firmware.avr_toolchain import avr_toolchain
from commonlang.platforms.arduino.firmware.boards import BoardProfile, board_profile
from commonlang.platforms.arduino.firmware.build_flags import build_flags
from commonlang.platforms.arduino.firmware.compile_units import Unit, compile_units, include_flags
from commonlang.platforms.arduino.firmware.core_cache import core_build
from commonlang.platforms.arduino.firmware.gcc_messages import failure_diagnostics
from commonlang.platforms.arduino.firmware.libraries import (
    header_provider_note,
    library_search_dirs,
    resolve_libraries,
)
from commonlang.platforms.arduino.firmware.size_report import (
    check_fits,
    flash_line,
    measure,
    ram_line,
)
from commonlang.platforms.arduino.firmware.sketch import Sketch, find_sketch, joined_inos

_OVERFLOW = re.compile(r"will not fit in region|is not within region|region .* overflowed")
_MISSING_HEADER = re.compile(r"^([\w./+-]+\.h(?:h|pp)?): No such file or directory")
LINK_TIMEOUT = 300


@dataclass(frozen=True)
class FirmwareResult:
    """A built firmware and its sizes (bytes)."""

    sketch: Path
    board: BoardProfile
    elf: Path
    hex: Path
    flash_used: int
    flash_max: int
    ram_used: int
    ram_max: int
    eeprom_used: int
    core_built: bool                 # False when the core came from the cache
    libraries: tuple[str, ...]
    warnings: tuple[Diagnostic, ...]

    def report(self) -> str:
        """The two size lines, worded exactly as arduino-cli prints them."""
        return (flash_line(self.flash_used, self.flash_max) + "\n"
                + ram_line(self.ram_used, self.ram_max))


def compile_sketch(sketch_dir: str | Path, board: str = "uno",
                   arduino_dir: str | Path | None = None,
                   libraries: str | Path | Iterable[str | Path] = (),
                   cache_dir: str | Path | None = None, extra_flags: Iterable[str] = (),
                   progress: Callable[[str, int, int], None] | None = None) -> FirmwareResult:
    """Build the sketch folder `sketch_dir` (X/X.ino) for `board`.

    `libraries` are extra library folders, searched before ~/Arduino/libraries and the
    core's own; `cache_dir` overrides the core cache location; `extra_flags` are added
    to every compile (and so to the core cache key); `progress(step, done, total)` hears
    about the steps that take seconds. Writes X.ino.elf and X.ino.hex next to X.ino.
    Raises CompileError with gcc's messages (pointing wherever the sketch's
    `#line` directives point) or when the firmware does not fit the board.
    """
    if isinstance(libraries, (str, os.PathLike)):
        libraries = [libraries]          # one folder, not a sequence of characters
    sketch = find_sketch(sketch_dir)
    profile = board_profile(board, arduino_dir)
    tools = avr_toolchain(profile.platform)
    flags = build_flags(profile, tools.major_version, extra_flags)
    try:
        return _build(sketch, profile, tools, flags, libraries, cache_dir, progress)
    except CompileError as exc:
        raise CompileError(_anchor(exc.diagnostics, sketch.folder)) from None


def _build(sketch: Sketch, profile: BoardProfile, tools, flags, libraries,
           cache_dir, progress=None) -> FirmwareResult:
    core = core_build(profile, flags, tools, cache_dir, progress)
    search_dirs = library_search_dirs(libraries, profile.platform)
    builtin = [profile.core_dir, profile.variant_dir]
    needed = resolve_libraries(list(sketch.inos) + list(sketch.sources), search_dirs, builtin)

    with tempfile.TemporaryDirectory(prefix="colc-sketch-") as scratch:
        build = Path(scratch)
        units, includes = _units(sketch, needed, build)
        includes = include_flags(builtin) + includes
        try:
            warnings = compile_units(tools, flags, units, includes, what="compiling")
        except CompileError as exc:
            raise CompileError(_explain_missing_headers(exc.diagnostics, search_dirs))
        elf, hex_file = build / f"{sketch.name}.ino.elf", build / f"{sketch.name}.ino.hex"
        objects = [u.object for u in units] + list(core.variant_objects)
        link = [tools.gcc, *flags.link, "-o", str(elf), *map(str, objects),
                str(core.archive), f"-L{build}", "-lm"]
        if progress is not None:
            progress(f"linking {sketch.name}.ino.elf", 0, 1)
        result = run_tool(link, timeout=LINK_TIMEOUT)
        if result.returncode != 0:
            _link_failed(result.stderr, link, elf, tools, flags, profile, sketch)
        result = run_tool([tools.objcopy, *flags.elf2hex, str(elf), str(hex_file)], timeout=60)
        if result.returncode != 0:
            raise CompileError(failure_diagnostics(result.stderr, "making the .hex file"))
        size = measure(tools, flags, elf)
        warnings += check_fits(size, profile, file=sketch.main)
        elf_out = _install(elf, sketch.folder / elf.name)
        hex_out = _install(hex_file, sketch.folder / hex_file.name)
    return FirmwareResult(
        sketch=sketch.main, board=profile, elf=elf_out, hex=hex_out,
        flash_used=size.flash, flash_max=profile.flash_max, ram_used=size.ram,
        ram_max=profile.ram_max, eeprom_used=size.eeprom, core_built=core.built_now,
        libraries=tuple(lib.name for lib in needed),
        warnings=tuple(_anchor(warnings, sketch.folder)))


def _anchor(diagnostics, folder: Path):
    """Tie file names that `#line "X.ino"` gave without a folder to the sketch folder
    (every path colc itself passes to gcc is absolute, so only those are relative)."""
    result = []
    for diag in diagnostics:
        if diag.file and not os.path.isabs(diag.file) and (folder / diag.file).is_file():
            diag = dataclasses.replace(diag, file=str(folder / diag.file))
        result.append(diag)
    return result


def _units(sketch: Sketch, needed, build: Path):
    """The sketch's and libraries' units, and the include flags they add."""
    includes = []
    if len(sketch.inos) == 1:
        main = sketch.main
    else:
        main = build / sketch.main.name
        main.write_text(joined_inos(sketch), encoding="utf-8")
        # The joined file lives elsewhere; its #include "x.h" must still find the
        # sketch's headers, but <math.h> must not find a sketch's math.h.
        includes += ["-iquote", str(sketch.folder)]
    units = [Unit(main, build / f"{sketch.name}.ino.o")]
    for source in sketch.sources:
        relative = source.relative_to(sketch.folder)
        units.append(Unit(source, build / "sketch" / _flat(relative)))
    for library in needed:
        includes += include_flags(library.include_dirs)
        for source in library.sources:
            relative = source.relative_to(library.folder)
            units.append(Unit(source, build / "libraries" / library.name / _flat(relative)))
    for unit in units:
        unit.object.parent.mkdir(parents=True, exist_ok=True)
    return units, includes


def _flat(relative: Path) -> str:
    return str(relative).replace(os.sep, "__") + ".o"


def _explain_missing_headers(diagnostics, search_dirs):
    result = []
    for diag in diagnostics:
        match = _MISSING_HEADER.match(diag.message)
        if match and diag.severity is Severity.ERROR and "avr/" not in match.group(1):
            note = f"no library provides {match.group(1)}; " + header_provider_note(search_dirs)
            diag = dataclasses.replace(diag, notes=diag.notes + (note,))
        result.append(diag)
    return result


def _link_failed(stderr, link, elf, tools, flags, profile, sketch):
    """Raise the right error for a failed link: a size error with arduino-cli's numbers
    when the only problem is that the firmware overflows the chip, gcc's otherwise."""
    diagnostics = failure_diagnostics(stderr, "linking")
    errors = [d for d in diagnostics if d.severity is Severity.ERROR]
    if errors and all(_OVERFLOW.search(d.message) for d in errors):
        # The linker knows the chip's size but not its numbers' meaning to a user:
        # link once more keeping the oversized output, and measure that.
        oversized = elf.with_name("oversized.elf")
        relink = [arg if arg != str(elf) else str(oversized) for arg in link]
        relink.insert(1, "-Wl,--noinhibit-exec")
        if run_tool(relink, timeout=LINK_TIMEOUT).returncode == 0 and oversized.is_file():
            check_fits(measure(tools, flags, oversized), profile, file=sketch.main)
    raise CompileError(diagnostics)


def _install(built: Path, destination: Path) -> Path:
    """Copy `built` to `destination` atomically (a temporary name, then rename)."""
    try:
        handle, temporary = tempfile.mkstemp(prefix=f".{destination.name}.",
                                             dir=destination.parent)
        os.close(handle)
        try:
            shutil.copyfile(built, temporary)
            os.chmod(temporary, 0o644)
            os.replace(temporary, destination)
        finally:
            if os.path.exists(temporary):
                os.unlink(temporary)
    except OSError as exc:
        raise firmware_error(f"cannot write {destination}: {exc.strerror}", file=destination)
    return destination
