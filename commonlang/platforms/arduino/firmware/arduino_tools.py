"""The tools an Arduino IDE or arduino-cli installed with its AVR core: where avr-gcc
and avrdude are when Debian's packages are not (macOS, Windows, any Linux without
gcc-avr), so that a core found there is compiled with the compiler it came with.

    arduino-cli, Arduino IDE 2   <data>/packages/arduino/tools/<tool>/<version>/bin
                                 (<data>: platform_dir.arduino_cli_data_dirs)
    Arduino IDE 1.x              <ide>/hardware/tools/avr/bin

`tool_dirs` gives the folders to search before PATH (those of the installation the
core comes from) and after it (those of every Arduino data folder); the order is
documented in docs/getting-started.md ("Beyond Debian").
"""

from __future__ import annotations

from pathlib import Path

from commonlang.platforms.arduino.firmware.platform_dir import (
    arduino_cli_data_dirs,
    version_key,
)


def _installed_bins(data_dir: Path, tool: str) -> list:
    """`<data>/packages/arduino/tools/<tool>/<version>/bin`, newest version first."""
    versions = data_dir / "packages" / "arduino" / "tools" / tool
    if not versions.is_dir():
        return []
    found = [v / "bin" for v in versions.iterdir() if (v / "bin").is_dir()]
    return sorted(found, key=lambda b: version_key(b.parent.name), reverse=True)


def _installation_bins(platform: Path, tool: str) -> list:
    """The tool folders of the installation a core folder belongs to, if it does."""
    if platform.parts[-5:-1] == ("packages", "arduino", "hardware", "avr"):
        return _installed_bins(platform.parents[4], tool)     # <data>/packages/.../<v>
    if platform.name == "avr" and platform.parent.name == "arduino" and \
            platform.parents[1].name == "hardware":           # an Arduino IDE 1.x folder
        ide_bin = platform.parents[1] / "tools" / "avr" / "bin"
        return [ide_bin] if ide_bin.is_dir() else []
    return []


def tool_dirs(tool: str, platform: Path | None = None) -> tuple[list, list]:
    """(the folders to look in before PATH, those after it) for `tool` ('avr-gcc' or
    'avrdude', as arduino-cli names its tool packages): first the installation of the
    core `platform`, after PATH every Arduino data folder."""
    first = _installation_bins(Path(platform), tool) if platform is not None else []
    after = [b for data_dir in arduino_cli_data_dirs()
             for b in _installed_bins(data_dir, tool) if b not in first]
    return first, after
