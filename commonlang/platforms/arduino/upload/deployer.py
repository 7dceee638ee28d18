"""The avrdude deployer: an Arduino sketch is compiled with avr-gcc against the real
core (avr_compile.py) and written to the board over its serial port by avrdude."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.platform.deployer import Deployed, Deployer, Option
from commonlang.platform.options import DeprecatedAlias

if TYPE_CHECKING:
    from commonlang.platform.deployer import Output, Progress, Settings
    from commonlang.platforms.arduino.firmware.avr_compile import FirmwareResult

# the core to build with (platform_dir.py; its avr-gcc and avrdude come with it when
# an Arduino IDE or arduino-cli installed it), and its old spelling for one release
ARDUINO_CORE_OPTIONS = (
    Option(("--arduino-core",), {"metavar": "DIR", "dest": "arduino_dir",
                                 "help": "Arduino: the AVR core (and the avr-gcc and "
                                         "avrdude installed with it): its folder, an "
                                         "Arduino IDE's or an Arduino data folder "
                                         "(default: COLC_ARDUINO_DIR, Debian's, or "
                                         "arduino-cli's)"}, build=True),
    Option(("--arduino-dir",), {"metavar": "DIR", "dest": "arduino_dir",
                                "action": DeprecatedAlias, "new": "--arduino-core DIR",
                                "help": argparse.SUPPRESS}, build=True),
)


class AvrdudeDeployer(Deployer):
    name = "avrdude"
    robots = "Arduino boards"
    builds_firmware = True
    options = (
        # (not argparse choices: naming them would read boards.txt at every start; an
        # unknown board is reported with the known ones)
        # (-b and -p as arduino-cli spells them; docs/cli.md)
        Option(("-b", "--board"), {"metavar": "NAME",
                              "help": "Arduino: the board: uno, nano, mega2560 (default: "
                                      "the robot kind's board, else uno)"}, build=True),
        *ARDUINO_CORE_OPTIONS,
        Option(("--libraries",), {"metavar": "DIR", "action": "append", "default": [],
                                  "help": "Arduino: a folder of Arduino libraries (may be "
                                          "repeated)"}, build=True),
        Option(("-p", "--port"), {"default": "auto",
                                  "help": "Arduino: the serial port of the board, or auto: "
                                          "the one connected Arduino-like port (default: "
                                          "auto)"}),
    )

    def board(self, output: Output, settings: Settings) -> str:
        return settings.get("board") or output.program.kind.board or "uno"

    def board_memory(self, board: str) -> tuple[int, int] | None:
        from commonlang.platform.diagnostics import CompileError
        from commonlang.platforms.arduino import board_profile

        try:
            profile = board_profile(board)
        except CompileError:        # no Arduino core installed, or an unknown board
            return None
        return profile.flash_max, profile.ram_max

    def check(self, output: Output, program_path: Path, settings: Settings) -> None:
        from commonlang.platforms.arduino import board_profile

        # an unknown board fails here, before any program is written
        board_profile(self.board(output, settings), settings.get("arduino_dir"))

    def firmware(self, output: Output, program_path: Path, settings: Settings,
                 progress: Progress) -> FirmwareResult:
        from commonlang.platforms.arduino import compile_sketch

        sketch = Path(program_path).parent
        board = self.board(output, settings)
        progress(f"colc: compiling {sketch.name} for {board} with avr-gcc")

        def steps(step, done, total) -> None:
            # the slow steps (the core's first compile, the link) say when they start,
            # and a step of many files when it is through
            if done == 0 or done >= total > 1:
                progress(f"colc: {step}" + (f": {done}/{total} files" if done else ""))

        return compile_sketch(sketch, board=board, arduino_dir=settings.get("arduino_dir"),
                              libraries=settings.get("libraries") or (), progress=steps)

    # (install, artifacts and deploy are handed only what firmware() built: a
    # FirmwareResult, narrower than the protocol's Firmware)
    def install(self, firmware: FirmwareResult,  # type: ignore[override]
                built_from: Path, program_path: Path) -> FirmwareResult:
        import dataclasses

        sketch = Path(program_path).parent
        return dataclasses.replace(firmware, sketch=sketch / firmware.sketch.name,
                                   elf=_install(firmware.elf, sketch),
                                   hex=_install(firmware.hex, sketch))

    def artifacts(self, firmware: FirmwareResult) -> list[Path]:  # type: ignore[override]
        return [firmware.hex, firmware.elf]

    def deploy(self, output: Output, program_path: Path,  # type: ignore[override]
               firmware: FirmwareResult | None, settings: Settings, progress: Progress
               ) -> Deployed:
        from commonlang.platforms.arduino import flash

        assert firmware is not None     # this deployer builds firmware before it deploys
        done = flash(firmware.hex, board=firmware.board.name,
                     port=settings.get("port") or "auto",
                     arduino_dir=settings.get("arduino_dir"))
        return Deployed(f"colc: flashed {firmware.hex.name} to {done.port}")


def _install(built: Path, folder: Path) -> Path:
    """Copy a built file into `folder` under a temporary name, then rename it (atomic)."""
    import os
    import shutil

    destination = folder / built.name
    temporary = folder / f".{built.name}.tmp"
    shutil.copyfile(built, temporary)
    os.replace(temporary, destination)
    return destination
