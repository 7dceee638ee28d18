# colc sim on the firmware in QEMU (see colc_trace.py): the hooks of calls to
# metamethods the robot lacks, sent only for a program that makes such calls.
import builtins

import utime
from colc_trace import clock


def _now():
    return utime.ticks_diff(utime.ticks_us(), clock[0]) - clock[1]


builtins._colc_default = lambda name, v: print("\x1e", "absent", _now(), name, "default",
                                               sep="\x1f") or v
builtins._colc_skipped = lambda name: print("\x1e", "absent", _now(), name, "skipped",
                                            sep="\x1f")
