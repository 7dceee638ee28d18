"""Firmware: turning a generated Arduino sketch into a flashed board, and a generated
EV3 program into a program on the brick.

    compile_sketch  sketch folder -> .elf/.hex next to the .ino, with the size report
    flash           .hex -> board, through avrdude
    deploy_ev3      Python program -> ev3dev brick, through scp/ssh
    board_profile   what colc knows of a board (from the core's boards.txt)

Every failure is a `commonlang.diagnostics.CompileError`; nothing here prints.
"""

from commonlang.devices.avr_compile import FirmwareResult, compile_sketch
from commonlang.devices.avrdude import FlashResult, avrdude_command, flash
from commonlang.devices.boards import BoardProfile, board_names, board_profile
from commonlang.devices.ev3_deploy import (DeployResult, check_deploy, deploy_commands,
                                             deploy_ev3)
from commonlang.devices.ports import SerialPort, choose_port, serial_ports

__all__ = ["BoardProfile", "DeployResult", "FirmwareResult", "FlashResult", "SerialPort",
           "avrdude_command", "board_names", "board_profile", "choose_port",
           "check_deploy", "compile_sketch", "deploy_commands", "deploy_ev3", "flash",
           "serial_ports"]
