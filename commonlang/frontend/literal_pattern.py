"""The regular expression of a string literal, matched in bounded memory.

The obvious spelling, `"(?:\\.|[^"\\\n])*"`, repeats an alternation once per
character, and Python's regex engine keeps a backtracking entry for every
repetition: matching a 1 MiB literal took 153 MB and 0.2 s, and every scan of the
text (the bracket check, the tokenizer, the language server's cutter) did it again.
Unrolled — `"normal*(escape normal*)*"` — a run of ordinary characters is one step
of a single-character repeat, which the engine does without a stack; possessive
(Python 3.11 and later) the escapes cost none either, since no repetition is ever
given back.
"""

from __future__ import annotations

import sys

_KEEP = "+" if sys.version_info >= (3, 11) else ""     # possessive where it exists


def string_pattern(quote: str = '"', closed: bool = True) -> str:
    """A string literal in `quote` on one line, backslash escapes inside; with
    closed=False the closing quote may be missing (up to the end of the line)."""
    normal = f"[^{quote}\\\\\\n]*{_KEEP}"
    return f"{quote}{normal}(?:\\\\.{normal})*{_KEEP}{quote}{'' if closed else '?'}"
