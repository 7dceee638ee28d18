"""A program loaded onto the firmware in pieces: by `colc sim` in QEMU (the tracing
build, always) and by `colc flash` (a program too big to compile as one main.py,
memory.py decides).

MicroPython compiles a whole module before it runs a line of it, and on the
nRF51's 10 KB heap the compiler's working memory for a whole program can be more
than there is: Messages' Follower needed some 12 KB, and the tracing builds of
Patrol and BumpCounter, with the simulator's stand-in beside them, stopped with a
MemoryError before their first line. So the definitions go as a person pasting
them at the REPL would: each piece a file of its own, compiled and run by `exec`
into the one global namespace, the compiler's memory freed between pieces. What
the program defines and does is the same; only the compiler's peak is a piece's
instead of the program's.

Each piece starts with as many blank lines as the program has before it, and the
program's run (from the trace's start on) stays in main.py at its own line, so a
traceback's line numbers are the generated program's, in a piece ("<string>") as
in main.py ("__main__"). The run is not exec'd: every `exec` level costs the
firmware's small C stack, which the program's own calls need.
"""

from __future__ import annotations

import ast

# bytes of program text in a piece: reading a piece takes one block of the heap,
# which is fragmented by then; 1.5 KB pieces failed to allocate, 700 B ones load
PIECE_BYTES = 600
# where a tracing build's run begins (the trace's clock starts there)
RUN_STARTS = '_colc_hardware("start"'
_DEFINITIONS = (ast.FunctionDef, ast.ClassDef, ast.Assign, ast.AugAssign, ast.Import,
                ast.ImportFrom)


def split(text: str, limit: int = PIECE_BYTES) -> tuple[list[str], str]:
    """(pieces, main.py): the definitions in pieces of about `limit` bytes (a
    top-level statement is never cut), and main.py that loads them and then runs
    the program's run where it stands in the program."""
    lines = text.split("\n")
    body = ast.parse(text).body
    starts = [_first_line(node) for node in body] + [len(lines) + 1]
    run = next((i for i, node in enumerate(body)
                if ast.get_source_segment(text, node).startswith(RUN_STARTS)), None)
    if run is None:
        # a program without the trace: its run is what follows its last definition
        run = max((i + 1 for i, node in enumerate(body) if isinstance(node, _DEFINITIONS)),
                  default=0)
    pieces, current, first, size = [], [], 0, 0
    for index in range(run):
        statement = "\n".join(lines[starts[index] - 1:starts[index + 1] - 1])
        if current and size + len(statement) > limit:
            pieces.append("\n" * (first - 1) + "\n".join(current) + "\n")
            current, size = [], 0
        if not current:
            first = starts[index]
        current.append(statement)
        size += len(statement)
    if current:
        pieces.append("\n" * (first - 1) + "\n".join(current) + "\n")
    loader = _loader(len(pieces), "import colc_trace" in text)
    run_line = starts[run] if run < len(body) else len(lines) + 1
    if len(loader) >= run_line:
        raise ValueError("the program's run starts before the loader ends")
    main = "\n".join(loader) + "\n" * (run_line - len(loader)) + "\n".join(lines[run_line - 1:])
    return pieces, main


def piece_name(number: int) -> str:
    return f"colc_piece{number}.py"


def files(text: str, pieces: bool = True) -> dict[str, str]:
    """{file name: text} of a program on the board: its pieces and the main.py that
    loads them, or (pieces=False) the program as main.py."""
    if not pieces:
        return {"main.py": text}
    found, main = split(text)
    return {**{piece_name(n): piece for n, piece in enumerate(found)}, "main.py": main}


def _loader(count: int, traced: bool) -> list[str]:
    # the stand-in first, at main.py's own level: its imports are deep already
    # (a collection before each read: the piece's text needs one free block)
    return [*(["import colc_trace"] if traced else []),
            "import gc",
            "_g = globals()",
            f"for _n in range({count}):",
            "    gc.collect()",
            f"    _f = open('{piece_name(0).replace('0', '%d')}' % _n)",
            "    _s = _f.read()",
            "    _f.close()",
            "    exec(_s, _g)",
            "    _s = None",
            "del _g, _n, _f, _s"]


def _first_line(node) -> int:
    decorators = getattr(node, "decorator_list", None)
    return decorators[0].lineno if decorators else node.lineno
