"""How much flash and RAM a firmware uses, said in arduino-cli's words, and whether it fits.

Sizes come from `avr-size -A` summed with the core's own regexes (platform.txt
`recipe.size.regex*`): flash is .text + .data + .bootloader (the initial values of
.data are stored in flash too), RAM is .data + .bss + .noinit. Percentages are rounded
down, as arduino-cli does.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.diagnostics import Diagnostic, Severity
from commonlang.platform.errors import firmware_error
from commonlang.platform.toolchain import run_tool
from commonlang.platforms.arduino.firmware.avr_toolchain import AvrToolchain
from commonlang.platforms.arduino.firmware.boards import BoardProfile
from commonlang.platforms.arduino.firmware.build_flags import BuildFlags

TIPS_URL = "https://support.arduino.cc/hc/en-us/articles/360013825179"


@dataclass(frozen=True)
class FirmwareSize:
    """Bytes of flash (program storage), RAM (globals) and EEPROM a firmware uses."""

    flash: int
    ram: int
    eeprom: int


def _sum(regex: str, text: str) -> int:
    return sum(int(number) for number in re.findall(regex, text, re.MULTILINE))


def parse_avr_size(text: str, flags: BuildFlags) -> FirmwareSize:
    """Sizes from the text of `avr-size -A`."""
    return FirmwareSize(_sum(flags.size_regex_flash, text), _sum(flags.size_regex_ram, text),
                        _sum(flags.size_regex_eeprom, text))


def measure(tools: AvrToolchain, flags: BuildFlags, elf: str | Path) -> FirmwareSize:
    """Run avr-size on `elf`."""
    result = run_tool([tools.size, "-A", str(elf)], timeout=60)
    if result.returncode != 0:
        raise firmware_error(f"avr-size could not read {elf}",
                             notes=[line for line in result.stderr.splitlines() if line])
    return parse_avr_size(result.stdout, flags)


def flash_line(used: int, maximum: int) -> str:
    """arduino-cli's program storage line."""
    return (f"Sketch uses {used} bytes ({used * 100 // maximum}%) of program storage "
            f"space. Maximum is {maximum} bytes.")


def ram_line(used: int, maximum: int) -> str:
    """arduino-cli's dynamic memory line."""
    return (f"Global variables use {used} bytes ({used * 100 // maximum}%) of dynamic "
            f"memory, leaving {maximum - used} bytes for local variables. "
            f"Maximum is {maximum} bytes.")


def check_fits(size: FirmwareSize, profile: BoardProfile, file: str | Path = ""
               ) -> list[Diagnostic]:
    """Raise a CompileError when the firmware is too big for the board; return the
    low-memory warning, if the board defines a threshold and it is passed."""
    board = f"{profile.title} ({profile.name})"
    if size.flash > profile.flash_max:
        raise firmware_error(
            f"the firmware does not fit the {board}: it needs {size.flash} bytes of "
            f"program storage space, {size.flash - profile.flash_max} more than the "
            f"{profile.flash_max} available",
            notes=[flash_line(size.flash, profile.flash_max),
                   f"Sketch too big; see {TIPS_URL} for tips on reducing it."],
            file=file, code="E0808")
    if size.ram > profile.ram_max:
        raise firmware_error(
            f"the firmware does not fit the {board}: its global variables need "
            f"{size.ram} bytes of dynamic memory, {size.ram - profile.ram_max} more than "
            f"the {profile.ram_max} available",
            notes=[ram_line(size.ram, profile.ram_max),
                   (f"Not enough memory; see {TIPS_URL} for tips on reducing your "
                   f"footprint.")],
            file=file, code="E0808")
    warnings = []
    threshold = profile.warn_data_percentage
    if threshold and size.ram > profile.ram_max * threshold // 100:
        warnings.append(Diagnostic(Severity.WARNING,
                                   "Low memory available, stability problems may occur.",
                                   str(file or ""), code="W0802"))
    return warnings
