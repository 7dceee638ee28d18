"""Devices: turning a written program into a program on its robot. Which way a
target goes is data: its target.toml names a deployer (deployer.py), registered
under `colc.deployers` -- avrdude_deployer.py, ssh_deployer.py here.

    compile_sketch  sketch folder -> .elf/.hex next to the .ino, with the size report
    flash           .hex -> board, through avrdude
    deploy_program  Python program -> a Linux robot (ev3dev, a Pi), through scp/ssh
    board_profile   what colc knows of a board (from the core's boards.txt)

Every failure is a `commonlang.diagnostics.CompileError`; nothing here prints.
"""

from commonlang.devices.avr_compile import FirmwareResult, compile_sketch
from commonlang.devices.avrdude import FlashResult, avrdude_command, flash
from commonlang.devices.boards import BoardProfile, board_names, board_profile
from commonlang.devices.ssh_deploy import (DeployResult, check_deploy, deploy_commands,
                                           deploy_program)
from commonlang.devices.ports import SerialPort, choose_port, serial_ports

__all__ = ["BoardProfile", "DeployResult", "FirmwareResult", "FlashResult", "SerialPort",
           "avrdude_command", "board_names", "board_profile", "choose_port",
           "check_deploy", "compile_sketch", "deploy_commands", "deploy_program", "flash",
           "serial_ports"]
