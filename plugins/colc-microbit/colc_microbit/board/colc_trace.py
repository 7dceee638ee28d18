# colc sim on the micro:bit's real MicroPython firmware, in QEMU: the stand-in.
# Sent over the emulated UART with the tracing build of a program as main.py,
# which the firmware runs when it starts, as on a real micro:bit; the tracing
# build imports this first (the host puts the run's SPEC at its top). This sets
# the hooks a tracing build calls, and stands in at the
# program's call into what QEMU does not emulate: the motor driver's I2C writes
# are recorded (and still made: QEMU drops them), the sensor pins read the
# scenario, an HC-SR04's echo lasts the scenario's distance. The rest of the
# microbit module, utime and print are the firmware's own. It is as small as it
# can be: it is compiled while the program's bytecode fills half the heap, and
# its calls share the firmware's 1.8 KB stack with the program's.
# A record is a line, "\x1e" and fields after "\x1f" each, times in us since the
# program's first line (any other line is the program's own output):
#   meta t name repr(args)   i2c t address repr(data)   absent t name how
#   fault t line
# The spec: (program, end in us, {pin: levels}, {echo pin: cm}), each series
# ((t_ms, value), ...). The host ends the run at the first record past the end.
import builtins
import microbit
import utime

_t0 = 0
_lost = 0


def now():
    # the program's time: the firmware's, less what the stand-in itself took
    return utime.ticks_diff(utime.ticks_us(), _t0) - _lost


def took(start):
    # the stand-in's own time (a record's print: about 1 ms on the firmware) is no
    # time of the program's: reported times leave it out (the program's own
    # clock, ticks_ms, runs on: its durations are the firmware's)
    global _lost
    _lost += utime.ticks_diff(utime.ticks_us(), start)


def at(series):
    # the scenario's value now: the last point at or before it
    t = now() // 1000
    v = series[0][1]
    for p in series:
        if p[0] > t:
            break
        v = p[1]
    return v


class Board:
    # the program's `microbit` (n = 0: the module's names as attributes, sensor
    # pins replaced; no __getattr__, whose calls the stack cannot take), one of its
    # sensor pins, or (n = -1) the I2C bus
    def __init__(self, n):
        self.n = n

    def read_digital(self):
        start = utime.ticks_us()
        level = at(SPEC[2][self.n])
        took(start)
        return level

    def write_digital(self, v):
        pass

    def write(self, a, d, r=False):
        # the records are printed where they are made: the firmware's 1.8 KB stack
        # holds few calls, and the program's own take most of them
        start = utime.ticks_us()
        print("\x1e", "i2c", now(), a, repr(d), sep="\x1f")
        took(start)
        microbit.i2c.write(a, d, r)


def pulse(pin, level, timeout):
    # the HC-SR04: the echo rises 450 us after the trigger and lasts the sound's
    # round trip to the scenario's distance (58.27 us a cm)
    echo = int(at(SPEC[3][pin.n]) * 58.27) if getattr(pin, "n", -1) in SPEC[3] else timeout
    utime.sleep_us(450 + min(echo, timeout))
    return echo if echo < timeout else -1


def hardware(name, real):
    global _t0
    if name == "start":             # the program's first line: the clock starts
        _t0 = utime.ticks_us()
    if name == "microbit":
        board = Board(0)
        for attribute in dir(microbit):
            setattr(board, attribute, getattr(microbit, attribute))
        for n in list(SPEC[2]) + list(SPEC[3]):
            setattr(board, "pin%d" % n, Board(n))
        board.i2c = Board(-1)
        return board
    return pulse if name == "machine.time_pulse_us" else real


def trace(name, *a):
    start = utime.ticks_us()
    print("\x1e", "meta", now(), name, repr(a), sep="\x1f")
    took(start)


builtins._colc_trace = trace
builtins._colc_fault = lambda line: print("\x1e", "fault", now(), line, sep="\x1f")
builtins._colc_default = lambda name, v: print("\x1e", "absent", now(), name, "default",
                                               sep="\x1f") or v
builtins._colc_skipped = lambda name: print("\x1e", "absent", now(), name, "skipped",
                                            sep="\x1f")
builtins._colc_hardware = hardware
