"""Will a program fit the micro:bit's RAM? An estimate, before anything is written.

MicroPython on the micro:bit compiles main.py on the board: the parse tree, the
bytecode of every function and the program's own objects all live in the heap
(about 10 KB of the nRF51822's 16 KB), and a program that needs more fails with
MemoryError before its first line runs. The estimate counts what the compiler
keeps (calibrated on the real firmware in QEMU, see COSTS) and compares it with
the heap the target declares; the figures go into the refusal.
"""

from __future__ import annotations

import io
import tokenize

from commonlang.platform.diagnostics import Diagnostic, Severity

# bytes of heap per unit of the program, fitted on the firmware in QEMU
# (tests/microbit/test_microbit_memory.py runs programs on both sides of the line)
COSTS = {"token": 6.0, "function": 60.0, "name": 12.0}


def estimate(text: str) -> int:
    """Bytes of heap the program needs to load and start, estimated."""
    tokens = functions = 0
    names = set()
    for token in tokenize.generate_tokens(io.StringIO(text).readline):
        if token.type in (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT,
                          tokenize.DEDENT, tokenize.ENDMARKER):
            continue
        tokens += 1
        if token.type == tokenize.NAME:
            names.add(token.string)
            if token.string in ("def", "class", "lambda"):
                functions += 1
    return int(COSTS["token"] * tokens + COSTS["function"] * functions +
               COSTS["name"] * len(names))


def problems(text: str, path: str, micropython) -> list:
    """An error with the figures when the program will not fit, else []."""
    needed = estimate(text)
    free = micropython.heap_bytes - micropython.runtime_bytes
    if needed <= free:
        return []
    return [Diagnostic(Severity.ERROR, (
        f"the program needs about {needed} bytes of RAM to load, and "
        f"{micropython.firmware} leaves it {free} bytes "
        f"({micropython.heap_bytes} bytes of heap of {micropython.ram_bytes // 1024} KB RAM, "
        f"less {micropython.runtime_bytes} for the runtime)"), path,
        notes=("on the micro:bit the program is compiled in RAM: it would stop with "
               "MemoryError before its first line",
               "make the script smaller, or use fewer metamethods (each one used "
               "brings its robot code)"))]
