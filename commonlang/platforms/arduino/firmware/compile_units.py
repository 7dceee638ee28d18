"""Compiling C, C++, assembler and .ino files to objects with avr-gcc, several at once.

The core and a sketch are both sets of independent translation units; compiling them
in parallel is what makes a cold build take about a second. Every failing unit's
messages are collected, so one run reports all broken files, not just the first.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.diagnostics import CompileError, Diagnostic, Severity
from commonlang.platform.toolchain import run_tool
from commonlang.platforms.arduino.firmware.avr_toolchain import AvrToolchain
from commonlang.platforms.arduino.firmware.build_flags import BuildFlags
from commonlang.platforms.arduino.firmware.gcc_messages import failure_diagnostics, parse_gcc_output

_LANGUAGES = {".c": "c", ".cpp": "cpp", ".cc": "cpp", ".cxx": "cpp", ".S": "asm",
              ".ino": "ino"}
SOURCE_SUFFIXES = tuple(_LANGUAGES)

# A single unit must not hang a build forever (e.g. a compiler stuck on a huge array).
UNIT_TIMEOUT = 300


@dataclass(frozen=True)
class Unit:
    """One source file and the object it becomes."""

    source: Path
    object: Path


def language_of(path: Path) -> str | None:
    """'c', 'cpp', 'asm' or 'ino' for a source file; None for anything else."""
    return _LANGUAGES.get(path.suffix)


def object_name(source: Path) -> str:
    """The object file name for `source`."""
    # wiring_pulse.c and wiring_pulse.S both exist in the core: keep the suffix.
    return source.name + ".o"


def include_flags(folders: Iterable[str | Path]) -> list[str]:
    """-I flags for `folders`, in order."""
    return [f"-I{folder}" for folder in folders]


def unit_command(tools: AvrToolchain, flags: BuildFlags, unit: Unit,
                 include_flags: Sequence[str]) -> list[str]:
    """The avr-gcc command line that compiles `unit`; `include_flags` are -I/-iquote."""
    language = language_of(unit.source)
    if language == "ino":
        # A sketch is C++ with Arduino.h in front; colc's sketches declare their own
        # prototypes, so the IDE's prototype generation is not needed.
        return [tools.gxx, *flags.for_language("cpp"), *include_flags,
                "-x", "c++", "-include", "Arduino.h", str(unit.source),
                "-o", str(unit.object)]
    assert language is not None             # (units are made of SOURCE_SUFFIXES only)
    compiler = tools.gxx if language == "cpp" else tools.gcc
    return [compiler, *flags.for_language(language), *include_flags,
            str(unit.source), "-o", str(unit.object)]


def compile_units(tools: AvrToolchain, flags: BuildFlags, units: Iterable[Unit],
                  include_flags: Sequence[str], what: str = "compiling",
                  progress: Callable[[int, int], None] | None = None) -> list[Diagnostic]:
    """Compile every unit; returns the warnings, raises CompileError with all errors.

    `progress(done, total)`, when given, is called as units finish (from worker
    threads, one call at a time)."""
    units = list(units)
    if not units:
        return []
    finished = [0]
    lock = threading.Lock()
    if progress is not None:
        progress(0, len(units))

    def run(unit):
        result = run_tool(unit_command(tools, flags, unit, include_flags), timeout=UNIT_TIMEOUT)
        if progress is not None:
            with lock:
                finished[0] += 1
                progress(finished[0], len(units))
        return result

    workers = min(len(units), os.cpu_count() or 1)
    with ThreadPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(run, units))
    warnings: list[Diagnostic] = []
    errors: list[Diagnostic] = []
    for unit, result in zip(units, results):
        if result.returncode != 0:
            errors.extend(failure_diagnostics(result.stderr, f"{what} {unit.source}"))
        else:
            warnings.extend(d for d in parse_gcc_output(result.stderr)
                            if d.severity is not Severity.ERROR)
    if errors:
        raise CompileError(errors + warnings)
    return warnings
