# colc sim on the firmware in QEMU: what QEMU does not emulate, at the program's
# call into it (see colc_trace.py, which imports this).
import microbit
import utime
from colc_trace import SPEC, clock, writes


def level(series):
    # the scenario's value now: the last (t_ms, value) at or before it
    t = (utime.ticks_diff(utime.ticks_us(), clock[0]) - clock[1]) // 1000
    i, v = 0, series[1]
    while i < len(series) and series[i] <= t:
        v = series[i + 1]
        i += 2
    return v


class Part:
    # the program's microbit (n = 0), a sensor pin (n > 0), the I2C bus (n < 0)
    n = 0

    def __getattr__(self, name):
        # (the scenario's pins are attributes of their own: colc_trace.hardware)
        return getattr(microbit, name)

    def read_digital(self):
        # the firmware's own read takes 0.1 ms; the stand-in's more is left out
        start = utime.ticks_us()
        v = level(SPEC[1][self.n])
        clock[1] += utime.ticks_diff(utime.ticks_us(), start) - 100
        return v

    def write(self, a, d, r=False):
        # kept for the next record: a print in the program's deepest call would
        # overflow the stack
        start = utime.ticks_us()
        writes.append((utime.ticks_diff(start, clock[0]) - clock[1], a, d))
        clock[1] += utime.ticks_diff(utime.ticks_us(), start)
        microbit.i2c.write(a, d, r)


def pin(n):
    # a sensor pin the scenario drives
    part = Part()
    part.n = n
    return part


def pulse(pin, value, timeout):
    # the HC-SR04: the echo rises 450 us after the trigger and lasts the sound's
    # round trip to the scenario's distance (58.27 us a cm)
    echo = level(SPEC[1][pin.n]) * 5827 // 100 if pin.n in SPEC[1] else timeout
    utime.sleep_us(450 + min(echo, timeout))
    return echo if echo < timeout else -1
