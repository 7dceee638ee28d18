"""`colc flash X --target Maqueen1 [--drive PATH]`: the program into the firmware's
.hex (hex_image.py), copied onto the micro:bit's USB drive (found by itself,
drives.py) or written to a path; the micro:bit flashes itself and runs it. With
`--serial PORT` the program is copied instead onto a micro:bit that runs
MicroPython already (serial_copy.py). Every check happens before anything is
written, and a failure says what to do.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from colc_microbit import drives, memory, program_pieces, serial_copy
from colc_microbit.hex_image import program_hex
from colc_microbit.qemu_board import firmware_path
from commonlang.platform.deployer import Deployed, Deployer, DeployUsageError, Option
from commonlang.platform.errors import firmware_error

if TYPE_CHECKING:
    from commonlang.platform.deployer import Firmware, Output, Progress, Settings

HEX_NAME = "micropython.hex"


class MicrobitDeployer(Deployer):
    name = "microbit-hex"
    robots = "BBC micro:bit robots"
    options = (Option(("--drive",), {"metavar": "PATH",
                                     "help": "micro:bit: its USB drive, or a .hex file to "
                                             "write (default: the one MICROBIT drive "
                                             "mounted)"}),
               Option(("--serial",), {"metavar": "PORT",
                                      "help": "micro:bit: copy the program over this "
                                              "serial port onto a micro:bit that runs "
                                              "MicroPython already, instead of writing "
                                              "the .hex to its drive"}))

    def _destination(self, output, settings) -> Path:
        given = settings.get("drive")
        if given:
            path = Path(given)
            if path.suffix.lower() == ".hex":
                if not path.parent.is_dir():
                    raise firmware_error(f"cannot write {path}: the folder {path.parent} "
                                         f"does not exist", code="E0804")
                return path
            if not path.is_dir():
                raise firmware_error(f"{path} is neither a folder (the micro:bit's drive) "
                                     f"nor a .hex file to write", code="E0804")
            return path / HEX_NAME
        found = drives.microbit_drives()
        if not found:
            raise DeployUsageError(
                f"{output.config}: no micro:bit drive is mounted (a micro:bit plugged in "
                f"by USB shows a drive called MICROBIT); plug it in, or give the drive or "
                f"a .hex file with --drive")
        if len(found) > 1:
            raise DeployUsageError(f"{output.config}: {len(found)} micro:bit drives are "
                                   f"mounted ({', '.join(str(p) for p in found)}): choose "
                                   f"one with --drive")
        return found[0] / HEX_NAME

    def check(self, output: Output, program_path: Path, settings: Settings) -> None:
        if settings.get("serial"):
            if settings.get("drive"):
                raise DeployUsageError("give --drive or --serial, not both")
            return              # the port is opened when the program is written
        if not firmware_path().is_file():
            raise firmware_error(f"the micro:bit's MicroPython firmware is not at "
                                 f"{firmware_path()}",
                                 notes=["sudo apt install firmware-microbit-micropython, or "
                                        "set COLC_MICROBIT_FIRMWARE to a v1 firmware .hex"],
                                 code="E0803")
        destination = self._destination(output, settings)
        if not drives.writable(destination.parent):
            raise firmware_error(f"cannot write to {destination.parent}: no permission",
                                 notes=["a micro:bit drive is writable by the user who "
                                        "mounted it"], code="E0805")

    def deploy(self, output: Output, program_path: Path, firmware: Firmware | None,
               settings: Settings, progress: Progress) -> Deployed:
        if settings.get("serial"):
            program = Path(program_path).read_text(encoding="utf-8")
            count = serial_copy.copy(program, settings["serial"], progress)
            return Deployed(f"colc: copied {Path(program_path).name} ({count} file"
                            f"{'s' if count != 1 else ''}) to the micro:bit on "
                            f"{settings['serial']} and started it")
        destination = self._destination(output, settings)
        progress(f"colc: writing the firmware with {Path(program_path).name} to {destination}")
        program = Path(program_path).read_text(encoding="utf-8")
        text = program_hex(firmware_path(), program_pieces.files(
            program, memory.loads_in_pieces(program)))
        try:
            destination.write_text(text, encoding="ascii")
        except OSError as exc:
            raise firmware_error(f"writing {destination} failed: {exc.strerror}",
                                 notes=["the micro:bit's drive goes away while it flashes: "
                                        "wait for its light to stop blinking and try "
                                        "again"], code="E0805") from None
        return Deployed(f"colc: wrote {destination} (the micro:bit flashes it and runs "
                        f"the program)")
