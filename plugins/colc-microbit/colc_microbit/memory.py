"""Will a program fit the micro:bit's RAM? An estimate, before anything is written.

MicroPython on the micro:bit compiles main.py on the board, the whole module at
once: its parse tree and its bytecode are in the heap together (of the nRF51822's
16 KB, the firmware leaves MicroPython a 10 KB heap, of which about 9.3 KB are
free when main.py starts), and a program whose compilation needs more stops with
MemoryError before its first line runs. What the compilation needs grows with the
program's tokens and with its string constants, which stay in the heap; the
factors are fitted on the real firmware in QEMU (the compilation of the examples'
programs, MyScript's and Patrol's with a Maqueen, about 6.0 and 8.5 KB; a program
of many distinct Log() lines, whose strings fill the rest), and tests/microbit
checks the line from both sides on the firmware. The figures go into the refusal.
"""

from __future__ import annotations

import io
import tokenize

from commonlang.platform.diagnostics import Diagnostic, Severity

BYTES_PER_TOKEN = 11.7
BYTES_PER_STRING_CHARACTER = 1.1      # a string constant's characters stay in the heap
BASE_BYTES = 170
_NOT_TOKENS = (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT,
               tokenize.DEDENT, tokenize.ENDMARKER)


def tokens(text: str) -> int:
    """The program's tokens as MicroPython's parser sees them (comments, line ends
    and indentation cost its heap nothing)."""
    return sum(1 for token in tokenize.generate_tokens(io.StringIO(text).readline)
               if token.type not in _NOT_TOKENS)


def string_characters(text: str) -> int:
    """The characters of the program's string constants."""
    total = 0
    for token in tokenize.generate_tokens(io.StringIO(text).readline):
        if token.type == tokenize.STRING:
            total += len(token.string)
    return total


def estimate(text: str) -> int:
    """Bytes of heap the firmware needs to compile the program, estimated."""
    return int(BASE_BYTES + BYTES_PER_TOKEN * tokens(text) +
               BYTES_PER_STRING_CHARACTER * string_characters(text))


def problems(text: str, path: str, micropython) -> list:
    """An error with the figures when the program will not fit, else []."""
    needed = estimate(text)
    free = micropython.heap_bytes - micropython.runtime_bytes
    if needed <= free:
        return []
    return [Diagnostic(Severity.ERROR, (
        f"the program needs about {needed} bytes of RAM to load ({tokens(text)} tokens), "
        f"and {micropython.firmware} has {free} bytes free for it "
        f"({micropython.heap_bytes} bytes of heap in {micropython.ram_bytes // 1024} KB "
        f"of RAM, less {micropython.runtime_bytes} the firmware takes before main.py)"),
        path,
        notes=("the micro:bit compiles the program in its RAM: it would stop with "
               "MemoryError before its first line",
               "make the script smaller, or call fewer metamethods (each one brings "
               "its robot code)"), code="E0808")]
