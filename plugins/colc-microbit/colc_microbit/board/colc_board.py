# colc sim on the firmware in QEMU (see colc_trace.py): the program's `microbit`,
# the firmware's own but for the motor driver's I2C bus (each write kept for
# the next record, and still made: QEMU drops it) and the sensor pins (the
# scenario's levels). Small, in two files (colc_part.py): the parser finds only
# small pieces free in a heap the program's bytecode fills.
import microbit
from colc_part import Part
from colc_trace import SPEC

parts = {"i2c": Part(-1)}
for _n in list(SPEC[1]) + list(SPEC[2]):
    parts["pin%d" % _n] = Part(_n)
Part.parts = parts
Part.real = microbit


def board():
    return Part(0)
