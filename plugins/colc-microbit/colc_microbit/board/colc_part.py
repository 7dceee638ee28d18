# colc sim on the firmware in QEMU: the board (n = 0), a sensor pin (n > 0) or
# the I2C bus (n = -1) as the program sees it (see colc_board.py)
import utime
from colc_trace import SPEC, clock, writes


class Part:
    def __init__(self, n):
        self.n = n

    def __getattr__(self, name):
        # the board's other names are the firmware's; robot code looks each pin
        # up once (the stack would not take this call often, deep in a script)
        return self.parts.get(name) or getattr(self.real, name)

    def read_digital(self):
        # the scenario's level now: the last point at or before it (written out
        # here and in colc_echo.py: one call more and the stack would not take it)
        t = (utime.ticks_diff(utime.ticks_us(), clock[0]) - clock[1]) // 1000
        v = 0
        for p in SPEC[1][self.n]:
            if p[0] > t:
                break
            v = p[1]
        return v

    def write(self, a, d, r=False):
        # kept, and printed at the next trace record: a print here, in the
        # program's deepest call, would overflow the stack
        writes.append((utime.ticks_diff(utime.ticks_us(), clock[0]) - clock[1], a, d))
        self.real.i2c.write(a, d, r)
