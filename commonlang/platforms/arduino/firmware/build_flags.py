"""Compiler and linker flags for one board, taken from the core's platform.txt.

platform.txt's recipes are reproduced here with two changes: dependency files (-MMD)
are not written, since colc never rebuilds incrementally, and gcc is asked for plain,
caret-less messages so that gcc_messages can read them. The `compiler.*.flags` values
themselves are read from the core, so a newer core's flags are used as they are.
"""

from __future__ import annotations

import shlex
from collections.abc import Iterable
from dataclasses import dataclass

from commonlang.platform.errors import firmware_error
from commonlang.platforms.arduino.firmware.boards import BoardProfile, board_properties
from commonlang.platforms.arduino.firmware.properties import expand, read_properties

# The IDE version the core is told it is built by (-DARDUINO=...); 1.8.7 is the
# version Debian's arduino-core-avr was tested with.
ARDUINO_IDE_VERSION = "10807"

_MESSAGE_FLAGS = ["-fno-diagnostics-show-caret", "-fdiagnostics-color=never"]
_DROPPED = {"-MMD"}

# platform.txt keys the build needs, and the size regexes' fallbacks (arduino-cli's).
_REQUIRED = ("compiler.c.flags", "compiler.cpp.flags", "compiler.S.flags",
             "compiler.c.elf.flags")
_SIZE_DEFAULTS = {
    "recipe.size.regex": r"^(?:\.text|\.data|\.bootloader)\s+([0-9]+).*",
    "recipe.size.regex.data": r"^(?:\.data|\.bss|\.noinit)\s+([0-9]+).*",
    "recipe.size.regex.eeprom": r"^(?:\.eeprom)\s+([0-9]+).*",
}


@dataclass(frozen=True)
class BuildFlags:
    """Everything, besides sources and include folders, that goes on a command line."""

    defines: tuple[str, ...]     # -mmcu, -DF_CPU, -DARDUINO..., board extra flags
    c: tuple[str, ...]
    cpp: tuple[str, ...]
    asm: tuple[str, ...]
    link: tuple[str, ...]
    ar: tuple[str, ...]
    elf2hex: tuple[str, ...]
    size_regex_flash: str
    size_regex_ram: str
    size_regex_eeprom: str

    def for_language(self, language: str) -> tuple[str, ...]:
        """Compile flags (without includes) for 'c', 'cpp' or 'asm'."""
        return {"c": self.c, "cpp": self.cpp, "asm": self.asm}[language] + self.defines

    def cache_material(self) -> dict:
        """What of these flags decides the content of a built core."""
        return {"defines": self.defines, "c": self.c, "cpp": self.cpp, "asm": self.asm,
                "ar": self.ar}


def _split(value: str) -> list[str]:
    return [flag for flag in shlex.split(value) if flag not in _DROPPED]


def build_flags(profile: BoardProfile, compiler_major: int, extra_flags: Iterable[str] = ()
                ) -> BuildFlags:
    """The flags for `profile` built by avr-gcc `compiler_major`; `extra_flags` (e.g.
    -DNAME=1) go to every compile."""
    platform_txt = profile.platform / "platform.txt"
    props = read_properties(platform_txt)
    # arduino-cli's default warning level is "none".
    props["compiler.warning_flags"] = props.get("compiler.warning_flags.none", "-w")
    for key in _REQUIRED:
        if key not in props:
            raise firmware_error(f"{platform_txt} has no {key}", file=platform_txt)

    def flags(key, default=""):
        return _split(expand(props.get(key, default), props))

    # docs/language.md#integers-wrap: ints wrap. For the whole image, core included, so that no
    # function differs in its options (that would stop inlining across them);
    # COLC_WRAPV tells the sketch it need not ask for it itself.
    extra = ["-fwrapv", "-DCOLC_WRAPV", *extra_flags]
    defines = [f"-mmcu={profile.mcu}", f"-DF_CPU={profile.f_cpu}",
               f"-DARDUINO={ARDUINO_IDE_VERSION}", f"-DARDUINO_{profile.build_board}",
               "-DARDUINO_ARCH_AVR"]
    board_extra = profile_extra_flags(profile, props)
    cpp_fixes = []
    if compiler_major and compiler_major < 7:
        # Debian's avr-gcc 5.4 lacks DECIMAL_DIG in C++ mode; WString.cpp needs it.
        cpp_fixes.append("-DDECIMAL_DIG=9")
    return BuildFlags(
        defines=tuple(defines + board_extra),
        c=tuple(flags("compiler.c.flags") + _MESSAGE_FLAGS + extra),
        cpp=tuple(flags("compiler.cpp.flags") + cpp_fixes + _MESSAGE_FLAGS + extra),
        asm=tuple(flags("compiler.S.flags") + _MESSAGE_FLAGS + extra),
        link=tuple(flags("compiler.c.elf.flags") + _MESSAGE_FLAGS
                   + [f"-mmcu={profile.mcu}"] + flags("compiler.ldflags")),
        ar=tuple(flags("compiler.ar.flags", "rcs")),
        elf2hex=tuple(flags("compiler.elf2hex.flags", "-O ihex -R .eeprom")),
        size_regex_flash=props.get("recipe.size.regex") or _SIZE_DEFAULTS["recipe.size.regex"],
        size_regex_ram=(props.get("recipe.size.regex.data")
                        or _SIZE_DEFAULTS["recipe.size.regex.data"]),
        size_regex_eeprom=(props.get("recipe.size.regex.eeprom")
                           or _SIZE_DEFAULTS["recipe.size.regex.eeprom"]),
    )


def profile_extra_flags(profile: BoardProfile, platform_props: dict) -> list[str]:
    """The board's `build.extra_flags` (USB ids on boards with native USB; empty on the
    three colc boards), expanded against the board's and platform's keys."""
    board = board_properties(profile.board_id, profile.cpu_option, profile.platform)
    value = board.get("build.extra_flags", "")
    if not value:
        return []
    scope = dict(platform_props)
    scope.update(board)
    return _split(expand(value, scope))
