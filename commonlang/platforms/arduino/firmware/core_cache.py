"""The Arduino core, built once per board, compiler and flags, kept in the user cache.

An entry lives in `<cache>/core/<board>-<key>/`, where the key hashes everything the
objects depend on: the compiler's identity, the flags, the core and variant folders
and the size and time of every file in them. A changed input gives a new key, so a
stale entry is never used. An entry is built in a temporary folder beside its final
place and renamed into it: rename is atomic, so a process sees a complete entry or
none, and two processes building the same entry at once both end up using one.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.cache import cache_root
from commonlang.platform.diagnostics import CompileError, Diagnostic, Severity
from commonlang.platform.errors import firmware_error
from commonlang.platform.toolchain import run_tool
from commonlang.platforms.arduino.firmware.avr_toolchain import AvrToolchain
from commonlang.platforms.arduino.firmware.boards import BoardProfile
from commonlang.platforms.arduino.firmware.build_flags import BuildFlags
from commonlang.platforms.arduino.firmware.compile_units import (
    SOURCE_SUFFIXES,
    Unit,
    compile_units,
    include_flags,
    language_of,
    object_name,
)
from commonlang.platforms.arduino.firmware.gcc_messages import failure_diagnostics

CACHE_FORMAT = 1          # bump when the layout of an entry changes
_ARCHIVE = "core.a"
_STAMP = "entry.json"


@dataclass(frozen=True)
class BuiltCore:
    """A usable core: the archive, the variant's objects (linked directly, as the
    Arduino tools do), and whether this call had to build it."""

    archive: Path
    variant_objects: tuple[Path, ...]
    folder: Path
    built_now: bool


def _sources(folder: Path) -> list[Path]:
    if not folder.is_dir():
        return []
    return sorted(p for p in folder.rglob("*")
                  if p.is_file() and p.suffix in SOURCE_SUFFIXES and language_of(p) != "ino")


def _listing(folder: Path) -> list:
    if not folder.is_dir():
        return []
    entries = []
    for path in sorted(folder.rglob("*")):
        if path.is_file():
            stat = path.stat()
            entries.append([str(path.relative_to(folder)), stat.st_size, stat.st_mtime_ns])
    return entries


def core_key(profile: BoardProfile, flags: BuildFlags, tools: AvrToolchain) -> str:
    """The hash that names the cache entry of this board's core."""
    material = {
        "format": CACHE_FORMAT,
        "compiler": tools.identity,
        "flags": flags.cache_material(),
        "core": str(profile.core_dir.resolve()),
        "variant": str(profile.variant_dir.resolve()),
        "core_files": _listing(profile.core_dir),
        "variant_files": _listing(profile.variant_dir),
    }
    text = json.dumps(material, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _entry(folder: Path, built_now: bool) -> BuiltCore:
    variant = folder / "variant"
    objects = tuple(sorted(variant.glob("*.o"))) if variant.is_dir() else ()
    return BuiltCore(folder / _ARCHIVE, objects, folder, built_now)


def _complete(folder: Path) -> bool:
    return (folder / _STAMP).is_file() and (folder / _ARCHIVE).is_file()


def core_build(profile: BoardProfile, flags: BuildFlags, tools: AvrToolchain,
               cache_dir: str | Path | None = None,
               progress: Callable[[str, int, int], None] | None = None) -> BuiltCore:
    """The core for `profile`, from the cache or built into it now; `progress(step,
    done, total)` hears about a build (it takes seconds, once per board and flags)."""
    if not profile.core_dir.is_dir():
        raise firmware_error(f"the core folder {profile.core_dir} does not exist",
                             file=profile.platform / "boards.txt")
    root = cache_root(cache_dir) / "core"
    key = core_key(profile, flags, tools)
    final = root / f"{profile.name}-{key[:24]}"
    if _complete(final):
        return _entry(final, built_now=False)
    try:
        root.mkdir(parents=True, exist_ok=True)
        _remove_abandoned_scratch(root)
        scratch = Path(tempfile.mkdtemp(prefix=f".{final.name}.", dir=root))
    except OSError as exc:
        raise firmware_error(f"cannot write the build cache {root}: {exc.strerror}",
                             notes=["set XDG_CACHE_HOME to a writable folder"])
    try:
        _build_into(scratch, profile, flags, tools, key, progress)
        if final.exists() and not _complete(final):
            # Left half-deleted by hand; an entry is only ever renamed in whole.
            shutil.rmtree(final, ignore_errors=True)
        try:
            os.rename(scratch, final)
        except OSError:
            # Another process renamed its complete entry there first: use that one.
            if not _complete(final):
                raise
    except OSError as exc:
        raise firmware_error(f"cannot write the build cache {root}: {exc.strerror}")
    finally:
        if scratch.exists():
            shutil.rmtree(scratch, ignore_errors=True)
    return _entry(final, built_now=True)


def _remove_abandoned_scratch(root: Path) -> None:
    """Scratch folders of builds that were killed; an hour is far longer than any build."""
    limit = time.time() - 3600
    for path in root.glob(".*"):
        try:
            if path.is_dir() and path.stat().st_mtime < limit:
                shutil.rmtree(path, ignore_errors=True)
        except OSError:
            continue


def _build_into(folder: Path, profile: BoardProfile, flags: BuildFlags,
                tools: AvrToolchain, key: str, progress=None):
    includes = include_flags([profile.core_dir, profile.variant_dir])
    core_units = [Unit(src, folder / object_name(src)) for src in _sources(profile.core_dir)]
    (folder / "variant").mkdir()
    variant_units = [Unit(src, folder / "variant" / object_name(src))
                     for src in _sources(profile.variant_dir)]
    try:
        step = f"building the Arduino core for {profile.name} (once; it is cached)"
        compile_units(tools, flags, core_units + variant_units, includes,
                      what="compiling the Arduino core file",
                      progress=(lambda done, total: progress(step, done, total))
                      if progress else None)
    except CompileError as exc:
        exc.diagnostics.append(Diagnostic(
            Severity.NOTE, f"while building the Arduino core {profile.core_dir} for "
                           f"{profile.name}; the core, not the sketch, failed to compile"))
        raise
    archive = folder / _ARCHIVE
    result = run_tool([tools.ar, *flags.ar, str(archive), *(str(u.object) for u in core_units)],
                      timeout=120)
    if result.returncode != 0:
        raise CompileError(failure_diagnostics(result.stderr, "archiving the Arduino core"))
    stamp = {"key": key, "board": profile.name, "core": str(profile.core_dir),
             "compiler": tools.gcc, "flags": flags.cache_material()}
    (folder / _STAMP).write_text(json.dumps(stamp, indent=2, sort_keys=True) + "\n")
