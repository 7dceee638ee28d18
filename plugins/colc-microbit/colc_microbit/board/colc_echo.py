# colc sim on the firmware in QEMU (see colc_trace.py): an HC-SR04's echo. It
# rises 450 us after the trigger and lasts the sound's round trip to the
# scenario's distance (58.27 us a cm).
import utime
from colc_trace import SPEC, clock


def pulse(pin, level, timeout):
    echo = timeout
    if getattr(pin, "n", 0) in SPEC[2]:
        t = (utime.ticks_diff(utime.ticks_us(), clock[0]) - clock[1]) // 1000
        for p in SPEC[2][pin.n]:
            if p[0] > t:
                break
            echo = int(p[1] * 58.27)
    utime.sleep_us(450 + min(echo, timeout))
    return echo if echo < timeout else -1
