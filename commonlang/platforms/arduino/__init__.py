"""The Arduino platform: boards programmed with a sketch (the Shield-Bot on an Uno).

    targets/arduino   the sketch target (target.toml, sketch template, core names)
    robots/           the Shield-Bot kinds and configurations (colc.robots)
    firmware/         sketch folder -> .elf/.hex with the real Arduino core and
                      avr-gcc, the size report, what colc knows of a board
    upload/           avrdude and the `avrdude` deployer, serial ports
    simavr/           the `simavr` simulator: the firmware in simavr through a
                      small C harness, alone or as a fleet member behind the bridge
    commands/         `colc boards`, `colc ports`, `colc monitor`, `colc bridge`

Every failure is a `commonlang.diagnostics.CompileError`; nothing here prints.
"""

# Imported on first use: every colc start loads the deployer plug-ins, and none of
# the toolchain is needed until something is compiled or flashed.
_EXPORTS = {"FirmwareResult": "firmware.avr_compile", "compile_sketch": "firmware.avr_compile",
            "FlashResult": "upload.avrdude", "avrdude_command": "upload.avrdude",
            "flash": "upload.avrdude",
            "BoardProfile": "firmware.boards", "board_names": "firmware.boards",
            "board_profile": "firmware.boards",
            "SerialPort": "upload.ports", "choose_port": "upload.ports",
            "serial_ports": "upload.ports"}
__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'commonlang.platforms.arduino' has no attribute '{name}'")
    import importlib

    module = importlib.import_module(f"commonlang.platforms.arduino.{_EXPORTS[name]}")
    return getattr(module, name)
