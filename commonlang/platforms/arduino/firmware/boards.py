"""Board profiles: what colc needs to know about a board, read from the core's boards.txt.

colc names three boards; each maps to a boards.txt board id and, where boards.txt has
a `cpu` menu, the option colc picks. Every number (MCU, clock, flash and RAM limits,
upload protocol and speed, USB ids) comes from boards.txt, so a newer core's values
are used as they are.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

from commonlang.platform.errors import firmware_error
from commonlang.platforms.arduino.firmware.platform_dir import find_platform
from commonlang.platforms.arduino.firmware.properties import read_properties, subtree

# colc board name -> (boards.txt board id, cpu menu option or None, why that option).
_PROFILES = {
    "uno": ("uno", None, ""),
    "nano": ("nano", "atmega328",
             ("cpu option 'atmega328': the new (optiboot) bootloader at 115200 baud, the "
             "Arduino IDE's default; a Nano with the old bootloader (57600 baud, "
             "'atmega328old') is not a colc board")),
    "mega2560": ("mega", "atmega2560", "cpu option 'atmega2560'"),
}


@dataclass(frozen=True)
class BoardProfile:
    """One board as colc builds and flashes for it."""

    name: str                 # colc's name: uno, nano, mega2560
    board_id: str             # the id in boards.txt
    cpu_option: str | None    # the chosen `menu.cpu` option, if the board has that menu
    cpu_note: str             # why that option, said to the user
    title: str                # boards.txt name, e.g. "Arduino UNO"
    cpu_label: str            # the cpu option's label, e.g. "ATmega328P", or ""
    mcu: str                  # e.g. atmega328p
    f_cpu: str                # as boards.txt writes it, e.g. 16000000L
    build_board: str          # e.g. AVR_UNO (becomes -DARDUINO_AVR_UNO)
    core: str
    variant: str
    flash_max: int            # bytes of program storage space (flash minus bootloader)
    ram_max: int              # bytes of dynamic memory (SRAM)
    protocol: str             # avrdude programmer id, e.g. arduino, wiring
    speed: int                # upload baud rate
    platform: Path
    warn_data_percentage: int | None = None
    usb_ids: tuple[tuple[int, int], ...] = field(default=())

    @property
    def clock_hz(self) -> int:
        return int(self.f_cpu.rstrip("Ll"))

    @property
    def core_dir(self) -> Path:
        return self.platform / "cores" / self.core

    @property
    def variant_dir(self) -> Path:
        return self.platform / "variants" / self.variant


def board_names() -> tuple[str, ...]:
    """The board names colc knows, in the order it lists them."""
    return tuple(_PROFILES)


@functools.lru_cache(maxsize=8)
def _boards_txt(platform: Path) -> dict[str, str]:
    return read_properties(platform / "boards.txt")


def board_properties(board_id: str, cpu_option: str | None, platform: Path) -> dict:
    """The boards.txt keys of one board with its cpu menu option merged over them."""
    board = subtree(_boards_txt(platform), board_id)
    merged = {key: value for key, value in board.items() if not key.startswith("menu.")}
    if cpu_option:
        merged.update(subtree(board, f"menu.cpu.{cpu_option}"))
    return merged


def _usb_ids(board: dict) -> tuple[tuple[int, int], ...]:
    ids = []
    for key, vid in board.items():
        if key.startswith("vid.") and f"pid.{key[4:]}" in board:
            try:
                ids.append((int(vid, 16), int(board[f"pid.{key[4:]}"], 16)))
            except ValueError:
                continue
    return tuple(sorted(set(ids)))


def board_profile(name: str, arduino_dir: str | Path | None = None) -> BoardProfile:
    """The profile of board `name` (see `board_names()`), read from boards.txt."""
    if name not in _PROFILES:
        import difflib

        close = difflib.get_close_matches(name, board_names(), n=1, cutoff=0.6)
        raise firmware_error(f"unknown board '{name}'",
                             notes=([f"did you mean '{close[0]}'?"] if close else []) +
                             [f"known boards: {', '.join(board_names())}"], code="E0807")
    board_id, cpu_option, cpu_note = _PROFILES[name]
    platform = find_platform(arduino_dir)
    props = board_properties(board_id, cpu_option, platform)
    boards_txt = platform / "boards.txt"

    def need(key):
        if not props.get(key):
            raise firmware_error(f"{boards_txt} has no {board_id}.{key}"
                                 + (f" (cpu option {cpu_option})" if cpu_option else ""),
                                 file=boards_txt)
        return props[key]

    def number(key):
        try:
            return int(need(key))
        except ValueError:
            raise firmware_error(f"{boards_txt}: {board_id}.{key} is not a number: "
                                 f"'{props[key]}'", file=boards_txt)

    cpu_label = ""
    if cpu_option:
        labels = subtree(_boards_txt(platform), f"{board_id}.menu.cpu")
        cpu_label = labels.get(cpu_option, cpu_option)
    warn = props.get("build.warn_data_percentage")
    return BoardProfile(
        name=name, board_id=board_id, cpu_option=cpu_option, cpu_note=cpu_note,
        title=props.get("name", board_id), cpu_label=cpu_label, mcu=need("build.mcu"),
        f_cpu=need("build.f_cpu"),
        build_board=need("build.board"), core=need("build.core"),
        variant=need("build.variant"), flash_max=number("upload.maximum_size"),
        ram_max=number("upload.maximum_data_size"), protocol=need("upload.protocol"),
        speed=number("upload.speed"), platform=platform,
        warn_data_percentage=int(warn) if warn and warn.isdigit() else None,
        usb_ids=_usb_ids(props))


def usb_board_titles(platform: Path) -> dict[tuple[int, int], str]:
    """USB (vid, pid) -> board name, for every board of boards.txt that lists ids."""
    names: dict[tuple[int, int], str] = {}
    boards = {key.split(".", 1)[0] for key in _boards_txt(platform)}
    for board_id in sorted(boards):
        board = subtree(_boards_txt(platform), board_id)
        for usb_id in _usb_ids(board):
            names.setdefault(usb_id, board.get("name", board_id))
    return names
