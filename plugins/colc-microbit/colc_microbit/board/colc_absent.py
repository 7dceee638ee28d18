# colc sim on the firmware in QEMU (see colc_trace.py): the hooks of calls to
# metamethods the robot lacks, sent only for a program that makes such calls.
import builtins
from colc_trace import now

builtins._colc_default = lambda name, v: print("\x1e", "absent", now(), name, "default",
                                               sep="\x1f") or v
builtins._colc_skipped = lambda name: print("\x1e", "absent", now(), name, "skipped",
                                            sep="\x1f")
