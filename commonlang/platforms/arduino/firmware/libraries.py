"""Arduino libraries a sketch needs: finding them by the headers it includes.

Library folders are searched in this order: the ones given by the caller (the
project's library folder, `--libraries DIR`), the user's sketchbook
(~/Arduino/libraries), then the core's bundled ones (EEPROM, SPI, Wire, ...). A
library is either the 1.5 layout (library.properties and src/, compiled recursively)
or the legacy one (sources at the top and in utility/). Includes are found by
scanning the text for `#include` lines, repeated over the sources of every library
taken in, so a library that needs another (e.g. one that uses Wire) brings it along.
Headers of the core, the variant, avr-libc or the sketch itself are not libraries and
are left to the compiler.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from commonlang.platforms.arduino.firmware.compile_units import SOURCE_SUFFIXES

_INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.MULTILINE)
_HEADER_SUFFIXES = (".h", ".hh", ".hpp")


@dataclass(frozen=True)
class Library:
    """One library folder and what of it gets compiled."""

    name: str
    folder: Path
    include_dirs: tuple[Path, ...]
    sources: tuple[Path, ...]


def sketchbook_libraries() -> Path:
    """The Arduino IDE's user library folder."""
    return Path.home() / "Arduino" / "libraries"


def library_search_dirs(given: Iterable[str | Path] = (), platform: Path | None = None
                        ) -> list[Path]:
    """The folders that hold libraries, highest priority first; missing ones skipped."""
    dirs = [Path(d).expanduser() for d in given]
    dirs.append(sketchbook_libraries())
    if platform is not None:
        dirs.append(platform / "libraries")
    seen, result = set(), []
    for folder in dirs:
        key = folder.resolve() if folder.exists() else folder
        if folder.is_dir() and key not in seen:
            seen.add(key)
            result.append(folder)
    return result


def load_library(folder: Path) -> Library | None:
    """The library in `folder`, or None if it does not look like one."""
    src = folder / "src"
    if (folder / "library.properties").is_file() and src.is_dir():
        sources = sorted(p for p in src.rglob("*")
                         if p.is_file() and p.suffix in SOURCE_SUFFIXES and p.suffix != ".ino")
        return Library(folder.name, folder, (src,), tuple(sources))
    top = [p for p in folder.iterdir() if p.is_file()]
    if not any(p.suffix in _HEADER_SUFFIXES for p in top):
        return None
    utility = folder / "utility"
    sources = [p for p in top if p.suffix in SOURCE_SUFFIXES and p.suffix != ".ino"]
    includes = [folder]
    if utility.is_dir():
        sources += [p for p in utility.iterdir() if p.is_file() and p.suffix in SOURCE_SUFFIXES]
        includes.append(utility)
    return Library(folder.name, folder, tuple(includes), tuple(sorted(sources)))


def _header_index(search_dirs) -> dict[str, Library]:
    """Header file name -> the library that provides it, by priority."""
    index: dict[str, Library] = {}
    for folder in search_dirs:
        libraries = [lib for lib in (load_library(p) for p in sorted(folder.iterdir())
                                     if p.is_dir() and not p.name.startswith("."))
                     if lib is not None]
        for library in libraries:
            headers = [p.name for p in library.include_dirs[0].iterdir()
                       if p.is_file() and p.suffix in _HEADER_SUFFIXES]
            for header in headers:
                current = index.get(header)
                # Within one folder a library named like the header wins (Foo.h ->
                # Foo/); an earlier folder always wins over a later one.
                if current is None or (current.folder.parent == folder
                                       and current.name != Path(header).stem
                                       and library.name == Path(header).stem):
                    index[header] = library
    return index


def _includes_of(path: Path) -> list[str]:
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return []
    return _INCLUDE.findall(text)


def _files_to_scan(library: Library) -> list[Path]:
    files = list(library.sources)
    for folder in library.include_dirs:
        files += [p for p in folder.rglob("*") if p.is_file() and p.suffix in _HEADER_SUFFIXES]
    return files


def resolve_libraries(sources: Iterable[str | Path], search_dirs: Sequence[Path],
                      builtin_dirs: Iterable[Path]) -> list[Library]:
    """The libraries `sources` need, directly or through each other, in the order found.

    `builtin_dirs` are the core and variant folders: a header there is never a library.
    """
    builtin = {p.name for folder in builtin_dirs if folder.is_dir()
               for p in folder.iterdir() if p.is_file()}
    index = _header_index(search_dirs)
    taken: list[Library] = []
    pending = [Path(s) for s in sources]
    scanned = set()
    while pending:
        path = pending.pop(0)
        if path in scanned:
            continue
        scanned.add(path)
        for name in _includes_of(path):
            if name in builtin or (path.parent / name).is_file():
                continue
            library = index.get(Path(name).name) if "/" not in name else None
            if library is not None and library not in taken:
                taken.append(library)
                pending.extend(_files_to_scan(library))
    return taken


def header_provider_note(search_dirs: Sequence[Path]) -> str:
    """What to tell a user whose sketch includes a header no library provides."""
    if not search_dirs:
        return "no library folder exists; pass --libraries DIR"
    return ("libraries were looked for in " + ", ".join(str(d) for d in search_dirs)
            + "; pass --libraries DIR to add a folder")
