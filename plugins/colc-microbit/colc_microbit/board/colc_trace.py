# colc sim on the micro:bit's real MicroPython firmware, in QEMU: the stand-in.
# The host sends it over the emulated UART with the tracing build of a program
# as main.py, which the firmware runs when it starts, as on a real micro:bit,
# and puts the run's SPEC at its top: (end in us, {pin: levels}, {echo pin: cm}),
# each series ((t_ms, value), ...). The tracing build imports it first: it sets
# the hooks the build calls; what QEMU does not emulate stands in at the
# program's call into it (colc_board.py: the motor driver's I2C bus, the sensor
# pins; colc_echo.py: an HC-SR04's echo), imported when the program first hands
# over its hardware. The rest of the microbit module, utime and print are the
# firmware's own. Every part is as small as it can be, and compiled apart: they
# come in while the program's bytecode fills half the heap, which by then has
# room only for small pieces, and their calls share the firmware's 1.8 KB stack.
# A record is a line, "\x1e" and fields after "\x1f" each, times in us since the
# program's setup (any other line is the program's own output):
#   meta t name repr(args)   i2c t address data   absent t name how
#   fault t line
import builtins
import utime

# the program's time is the firmware's since clock[0], less clock[1]: what the
# stand-in itself took (a record's print: about 1 ms); the program's own clock
# runs on. It is worked out where it is needed, never in a call of its own: the
# stack takes only a few calls past the program's deepest.
clock = [0, 0]
writes = []                 # the motor driver's, until the next record


def now():
    return utime.ticks_diff(utime.ticks_us(), clock[0]) - clock[1]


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
        import colc_part  # noqa: F401  (one small piece at a time: colc_board.py)
        import colc_board
        return colc_board.board()
    elif name == "machine.time_pulse_us":
        import colc_echo
        return colc_echo.pulse
    return real


builtins._colc_trace = trace
builtins._colc_hardware = hardware
builtins._colc_fault = lambda line: print("\x1e", "fault", now(), line, sep="\x1f")
try:
    import colc_absent  # noqa: F401  (sent only to a program that needs it)
except ImportError:
    pass
