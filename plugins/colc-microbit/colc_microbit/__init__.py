"""colc-microbit: BBC micro:bit robots for colc, from outside colc's core.

Registered in pyproject.toml under colc's plug-in points: the robot library
(robots/: the DFRobot Maqueen), the target micropython_microbit (targets/), its
back end micropython (backend.py: colc's Python back end held to the firmware's
language, modules and RAM), the deployer microbit-hex (deployer.py, hex_image.py),
the simulator microbit (simulator.py: the real firmware in QEMU, qemu_*.py, or the
program on CPython over a microbit stand-in, sim_runner.py) and a textX generator.
colc imports this package to find the robot files and targets, so it imports
nothing itself.
"""

__version__ = "0.1.0"
