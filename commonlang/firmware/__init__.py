"""Firmware: turning a generated Arduino sketch into a flashed board, and a generated
EV3 program into a program on the brick.

    compile_sketch  sketch folder -> .elf/.hex next to the .ino, with the size report
    flash           .hex -> board, through avrdude
    deploy_ev3      Python program -> ev3dev brick, through scp/ssh
    board_profile   what colc knows of a board (from the core's boards.txt)

Every failure is a `commonlang.diagnostics.CompileError`; nothing here prints.
"""

from commonlang.firmware.avr_compile import FirmwareResult, compile_sketch
from commonlang.firmware.boards import BoardProfile, board_names, board_profile

__all__ = ["BoardProfile", "FirmwareResult", "board_names", "board_profile",
           "compile_sketch"]
