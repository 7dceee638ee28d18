"""colc-raspberrypi: a Raspberry Pi robot for colc, from outside colc's core.

Registered in pyproject.toml under colc's plug-in points: the robot library
(robots/), the target python_pi (targets/), the deployer raspberrypi-ssh
(deployer.py), the simulator gpiozero-mock (simulator.py, sim_runner.py) and a textX
generator (textx_generator.py). colc imports this package to find the robot files
and targets, so it imports nothing itself.
"""

__version__ = "0.1.0"
