"""Semantic tokens: what the TextMate grammar cannot know from one line of text.

The grammar colours by shape (a capitalised name before '(' is a metamethod call);
these tokens come from the checked document: which names are variables, parameters,
user methods, metamethods (declared or not), scripts, robot kinds and robot
configurations. Standard LSP token types are used, so every theme colours them.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.editor.document_index import DocumentIndex

TOKEN_TYPES = ("class", "type", "enumMember", "function", "method", "variable", "parameter")
MODIFIERS = ("declaration", "defaultLibrary", "readonly")

_TYPE_OF = {"script": "class", "robot-kind": "type", "robot-configuration": "enumMember",
            "metamethod": "function", "method": "method"}


@dataclass(frozen=True)
class Token:
    line: int               # 1-based, characters
    col: int
    length: int
    type: int               # index into TOKEN_TYPES
    modifiers: int          # bit set over MODIFIERS


def tokens(index: DocumentIndex) -> list[Token]:
    """One token per name occurrence of the index, in text order."""
    out = []
    for occ in sorted(index.occurrences, key=lambda o: (o.line, o.col)):
        kind = _TYPE_OF.get(occ.kind)
        if occ.kind == "variable":
            role = getattr(occ.target, "role", "local")
            kind = "parameter" if role == "parameter" else "variable"
        if kind is None:
            continue
        modifiers = 0
        if occ.declaration:
            modifiers |= 1 << MODIFIERS.index("declaration")
        if occ.kind == "metamethod":
            # the robots implement it: it is the platform's library, not the script's
            modifiers |= 1 << MODIFIERS.index("defaultLibrary")
        out.append(Token(occ.line, occ.col, occ.length, TOKEN_TYPES.index(kind), modifiers))
    return out


def encode(places: Iterable[tuple[int, int, int, int, int]]) -> list[int]:
    """LSP's relative encoding of (line, start, length, type, modifiers) tuples
    (0-based, client units), which must be in text order."""
    data, last_line, last_start = [], 0, 0
    for line, start, length, token_type, modifiers in sorted(places):
        delta_line = line - last_line
        delta_start = start - last_start if delta_line == 0 else start
        data += [delta_line, delta_start, length, token_type, modifiers]
        last_line, last_start = line, start
    return data
