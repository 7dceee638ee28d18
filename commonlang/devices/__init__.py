"""Devices: turning a written program into a program on its robot. Which way a
target goes is data: its target.toml names a deployer (deployer.py), registered
under `colc.deployers` -- avrdude_deployer.py, ssh_deployer.py here.

    compile_sketch  sketch folder -> .elf/.hex next to the .ino, with the size report
    flash           .hex -> board, through avrdude
    deploy_program  Python program -> a Linux robot (ev3dev, a Pi), through scp/ssh
    board_profile   what colc knows of a board (from the core's boards.txt)

Every failure is a `commonlang.diagnostics.CompileError`; nothing here prints.
"""

# Imported on first use: every colc start loads the deployer plug-ins (deployer.py),
# and none of the toolchain is needed until something is compiled or flashed.
_EXPORTS = {"FirmwareResult": "avr_compile", "compile_sketch": "avr_compile",
            "FlashResult": "avrdude", "avrdude_command": "avrdude", "flash": "avrdude",
            "BoardProfile": "boards", "board_names": "boards", "board_profile": "boards",
            "DeployResult": "ssh_deploy", "check_deploy": "ssh_deploy",
            "deploy_commands": "ssh_deploy", "deploy_program": "ssh_deploy",
            "SerialPort": "ports", "choose_port": "ports", "serial_ports": "ports"}
__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'commonlang.devices' has no attribute '{name}'")
    import importlib

    return getattr(importlib.import_module(f"commonlang.devices.{_EXPORTS[name]}"), name)
