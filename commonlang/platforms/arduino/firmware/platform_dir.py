"""Finding the Arduino AVR platform folder (boards.txt, platform.txt, cores/, variants/).

Looked for, in order: the `--arduino-core` argument, the COLC_ARDUINO_DIR variable,
Debian's arduino-core-avr package, then an Arduino data folder of arduino-cli or the
Arduino IDE 2 (the newest installed `arduino:avr` version). The argument and variable
may name the platform folder itself, an Arduino IDE folder or an arduino-cli data
folder; all three layouts are tried, so users can pass whatever folder they know.
"""

from __future__ import annotations

import os
from pathlib import Path

from commonlang.platform.errors import firmware_error

ENV_VAR = "COLC_ARDUINO_DIR"
DEBIAN_PLATFORM = Path("/usr/share/arduino/hardware/arduino/avr")


def _is_platform(path: Path) -> bool:
    return (path / "boards.txt").is_file() and (path / "cores" / "arduino").is_dir()


def version_key(name: str) -> tuple[int, ...]:
    # "1.8.6" sorts after "1.8.10" as text; compare the numbers instead.
    return tuple(int(part) if part.isdigit() else -1 for part in name.split("."))


def _arduino_cli_platform(data_dir: Path):
    versions = data_dir / "packages" / "arduino" / "hardware" / "avr"
    if not versions.is_dir():
        return None
    found = sorted((p for p in versions.iterdir() if _is_platform(p)),
                   key=lambda p: version_key(p.name))
    return found[-1] if found else None


def _platform_in(folder: Path):
    """The platform folder for any of the three layouts rooted at `folder`."""
    for candidate in (folder, folder / "hardware" / "arduino" / "avr"):
        if _is_platform(candidate):
            return candidate
    return _arduino_cli_platform(folder)


def arduino_cli_data_dirs() -> list[Path]:
    """The Arduino data folders (arduino-cli's, and the Arduino IDE 2's, which is the
    same): arduino-cli's own variable first, then each system's default
    (docs/getting-started.md lists them)."""
    dirs = []
    if os.environ.get("ARDUINO_DIRECTORIES_DATA"):
        dirs.append(Path(os.environ["ARDUINO_DIRECTORIES_DATA"]))
    dirs += [Path.home() / ".arduino15", Path.home() / "Library" / "Arduino15"]
    if os.environ.get("LOCALAPPDATA"):
        dirs.append(Path(os.environ["LOCALAPPDATA"]) / "Arduino15")
    return dirs


def find_platform(arduino_dir: str | Path | None = None) -> Path:
    """The Arduino AVR platform folder to build with; a CompileError if none is found."""
    explicit = [(arduino_dir, "--arduino-core")] if arduino_dir else []
    if not explicit and os.environ.get(ENV_VAR):
        explicit = [(os.environ[ENV_VAR], ENV_VAR)]
    for folder, origin in explicit:
        platform = _platform_in(Path(folder).expanduser())
        if platform is None:
            raise firmware_error(
                f"no Arduino AVR core in '{folder}' (from {origin})",
                notes=[("expected boards.txt and cores/arduino there, or in "
                       "hardware/arduino/avr or packages/arduino/hardware/avr/<version> "
                       "below it")], code="E0803")
        return platform.resolve()
    if _is_platform(DEBIAN_PLATFORM):
        return DEBIAN_PLATFORM
    for data_dir in arduino_cli_data_dirs():
        platform = _arduino_cli_platform(data_dir)
        if platform is not None:
            return platform.resolve()
    raise firmware_error(
        "the Arduino AVR core is not installed",
        notes=[("install the Debian package arduino-core-avr "
               "(apt-get install arduino-core-avr)"),
               "or install it with the Arduino IDE or arduino-cli (arduino-cli core "
               "install arduino:avr)",
               f"or point --arduino-core or {ENV_VAR} at an Arduino AVR core"], code="E0803")
