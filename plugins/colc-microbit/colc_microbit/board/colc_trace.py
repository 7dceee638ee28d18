# colc sim on the micro:bit's real MicroPython firmware, in QEMU: the stand-in.
# The host sends it over the emulated UART with the tracing build of a program
# as main.py, which the firmware runs when it starts, as on a real micro:bit,
# and puts the run's SPEC at its top: (end in us, {pin: level or cm}),
# each series a flat tuple (t_ms, value, t_ms, value, ...) of small ints, which
# cost the heap nothing each. The host leaves out the lines between "# [if X]"
# and "# [end]" for a program that does not mention X. The tracing build imports it first: it sets
# the hooks the build calls; what QEMU does not emulate stands in at the
# program's call into it (colc_part.py): the motor driver's I2C writes are kept for the next
# record (and still made: QEMU drops them), the sensor pins read the scenario,
# an HC-SR04's echo lasts the scenario's distance. The rest of the microbit
# module, utime and print are the firmware's own. It is as small as it can be,
# with as few new names as can be: it is compiled while the program's bytecode
# fills half the heap, and its calls share the firmware's 1.8 KB stack with the
# program's.
# A record is a line, "\x1e" and fields after "\x1f" each, times in us since the
# program's setup (any other line is the program's own output):
#   meta t name repr(args)   i2c t address data   absent t name how
#   fault t line
import builtins
import gc

import microbit
import utime

# the program's time is the firmware's since clock[0], less clock[1]: what the
# stand-in itself took (a record's print: about 1 ms); the program's own clock
# runs on. It is worked out where it is needed, never in a call of its own: the
# stack takes only a few calls past the program's deepest.
clock = [0, 0]
writes = []                 # the motor driver's, until the next record


def trace(name, *a):
    start = utime.ticks_us()
    t = utime.ticks_diff(start, clock[0]) - clock[1]
    while writes:
        print("\x1e", "i2c", *writes.pop(0), sep="\x1f")
    print("\x1e", "meta", t, name, repr(a), sep="\x1f")
    clock[1] += utime.ticks_diff(utime.ticks_us(), start)


def hardware(name, real):
    if name == "start":
        clock[0] = utime.ticks_us()
    elif name == "microbit":
        real = colc_part.Part()
        real.i2c = colc_part.Part()
        real.i2c.n = -1
        # the configuration's pins looked up now (the scenario's are the
        # stand-in's): a lookup through Part.__getattr__ would be a call more at
        # the program's deepest, where the firmware's stack ends
        for n in SPEC[2]:
            setattr(real, "pin%d" % n, colc_part.pin(n) if n in SPEC[1] else
                    getattr(microbit, "pin%d" % n))
    elif name == "machine.time_pulse_us":
        real = colc_part.pulse
    return real




builtins._colc_trace = trace
builtins._colc_hardware = hardware
# the rest in a module of its own, compiled apart: the heap has room only for
# small pieces by now
gc.collect()
import colc_part  # noqa: E402

# [if _colc_fault(]
builtins._colc_fault = lambda line: print("\x1e", "fault", utime.ticks_diff(
    utime.ticks_us(), clock[0]) - clock[1], line, sep="\x1f")
# [end]
# [if _colc_default(|_colc_skipped(]
import colc_absent  # noqa: E402,F401  (sent only to a program that needs it)
# [end]
