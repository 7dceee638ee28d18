"""Will a program fit the micro:bit's RAM? An estimate, before anything is written.

MicroPython on the micro:bit compiles a module on the board, the whole module at
once: its parse tree and its bytecode are in the heap together (of the nRF51822's
16 KB, the firmware leaves MicroPython a 10 KB heap, of which about 9.3 KB are
free when main.py starts), and a module whose compilation needs more stops with
MemoryError. So a program too big for that goes onto the board in pieces
(program_pieces.py), each compiled on its own after the ones before ran: what the
heap must hold is then what the earlier pieces keep (their functions' code and
strings, a third or so of what compiling them took) and the compilation of the
next. Whichever needs less is how the program is loaded. Compiling grows with a
piece's tokens and string constants; the factors are fitted on the real firmware
in QEMU (whole programs: MyScript's and Patrol's with a Maqueen, about 6.0 and
8.5 KB; a program of many distinct Log() lines, whose strings fill the rest; what
stays: the free heap after loading the examples' programs in pieces), and
tests/microbit checks the line from both sides on the firmware. The figures go
into the refusal.
"""

from __future__ import annotations

import io
import tokenize
from typing import TYPE_CHECKING

from colc_microbit import program_pieces
from commonlang.platform.diagnostics import Diagnostic, Severity

if TYPE_CHECKING:
    from colc_microbit.target_data import MicroPython

BYTES_PER_TOKEN = 11.7
BYTES_PER_STRING_CHARACTER = 1.1      # a string constant's characters stay in the heap
BASE_BYTES = 170
# what stays once a piece ran, fitted on the firmware (free heap after loading
# MyScript's, Patrol's, BumpCounter's and Messages' two programs, within 60 bytes):
# about a third of what compiling it took
RETAINED_BASE_BYTES = 180
RETAINED_BYTES_PER_TOKEN = 3.9
RETAINED_BYTES_PER_STRING_CHARACTER = 0.65
PIECE_FACTOR = 1.25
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


def compiling(text: str) -> float:
    """Bytes of heap compiling a piece of program text takes while it compiles (its
    parse tree and code, and the text itself, read into a string)."""
    return (len(text) + BYTES_PER_TOKEN * tokens(text) +
            BYTES_PER_STRING_CHARACTER * string_characters(text))


def kept(text: str) -> float:
    """Bytes of heap what a piece defines keeps once it ran (its functions' code,
    its strings, its globals)."""
    return (RETAINED_BYTES_PER_TOKEN * tokens(text) +
            RETAINED_BYTES_PER_STRING_CHARACTER * string_characters(text))


def whole(text: str) -> int:
    """Bytes of heap the firmware needs to compile the program as one main.py (read
    from its file system as it compiles: the text itself is not held)."""
    return int(BASE_BYTES + BYTES_PER_TOKEN * tokens(text) +
               BYTES_PER_STRING_CHARACTER * string_characters(text))


def in_pieces(text: str) -> int:
    """Bytes of heap the firmware needs to load the program in pieces
    (program_pieces.py): the most of what the pieces before one keep and that one's
    compilation, or at the end all they keep and the compilation of main.py's run.
    A piece's compilation counts PIECE_FACTOR times: exec holds its text, and by
    then the pieces before have cut the heap up (fitted where a program of one big
    function stops fitting in pieces, between 55 and 60 Log() lines)."""
    pieces, main = program_pieces.split(text)
    held: float = RETAINED_BASE_BYTES
    most = 0.0
    for piece in pieces:
        most = max(most, held + PIECE_FACTOR * compiling(piece))
        held += kept(piece)
    most = max(most, held + compiling(main))
    return int(BASE_BYTES + most)


def loads_in_pieces(text: str) -> bool:
    """Whether the program goes onto the board in pieces: when that needs less of
    the heap than one main.py (many small functions; one big one compiles better
    whole)."""
    return in_pieces(text) < whole(text)


def estimate(text: str) -> int:
    """Bytes of heap the firmware needs to load the program, the way it is loaded."""
    return min(whole(text), in_pieces(text))


def problems(text: str, path: str, micropython: MicroPython) -> list[Diagnostic]:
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
