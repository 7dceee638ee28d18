"""The shape of a document for an editor: the outline (document symbols) and the
regions that fold.

LSP wants each symbol's range to hold its children's and its selection range:
a script's range runs from `script` to its closing brace, a method's from its type
to the end of its body, and metamethodscollection is a symbol of its own that holds
the metamethod declarations. The syntax tree has no end for a script or a
declaration, so those ends are found in the text by matching braces.

Folding is read from the text alone (braces and block comments), so it keeps
working while the text does not parse.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from commonlang.frontend import lexicon
from commonlang.frontend import syntax as s

if TYPE_CHECKING:
    from commonlang.frontend.source import SourceFile

# comments and strings are skipped (closed or not: the text may be half typed);
# braces and ';' are what counts
_TOKENS = lexicon.code_pattern(r"[{};]")


@dataclass
class Symbol:
    """One outline entry; positions are 1-based (line, column) in characters."""

    name: str
    kind: str               # 'script', 'global', 'method', 'collection', 'metamethod'
    line: int
    col: int
    end_line: int
    end_col: int
    name_line: int
    name_col: int
    detail: str = ""
    children: list[Symbol] = field(default_factory=list)


def _closing(text, offset):
    """Offset of the brace that closes the block opened at or after `offset`, or of
    the ';' that ends a declaration before any block opens; len(text) - 1 if none."""
    depth = 0
    for match in _TOKENS.finditer(text, offset):
        token = match.group()
        if token == "{":
            depth += 1
        elif token == "}":
            depth -= 1
            if depth <= 0:
                return match.start()
        elif token == ";" and depth == 0:
            return match.start()
    return max(len(text) - 1, 0)


def outline(program: s.Program, source: SourceFile) -> list[Symbol]:
    """The symbols of a parsed program, nested as LSP wants them."""
    text = source.text

    def offset(line, col):
        return source._line_starts[line - 1] + col - 1

    def symbol(name, kind, line, col, name_line, name_col, detail="", children=()):
        end_line, end_col = source.position(_closing(text, offset(line, col)))
        return Symbol(name, kind, line, col, end_line, end_col, name_line, name_col, detail,
                      list(children))

    out = []
    for script in program.scripts:
        members = [symbol(g.name, "global", g.line, g.col, g.line, g.name_col or g.col, g.type)
                   for g in script.globals if not s.generated(g)]
        for m in script.methods:
            if s.generated(m):
                continue
            params = ", ".join(f"{p.type} {p.name}" for p in m.params)
            members.append(Symbol(m.name, "method", m.line, m.col, m.body.end_line,
                                  m.body.end_col, m.line, m.name_col or m.col,
                                  f"{m.return_type} {m.name}({params})"))
        members.sort(key=lambda sym: (sym.line, sym.col))
        targets = ", ".join(f"({p.kind}, {p.config})" for p in script.targets)
        out.append(symbol(script.name, "script", script.line, script.col, script.line,
                          script.name_col or script.col, targets, members))
    found = re.search(r"\bmetamethodscollection\b", lexicon.without_noise(text))
    if found is not None:
        line, col = source.position(found.start())
        metas = [symbol(m.name, "metamethod", m.line, m.col, m.line, m.name_col or m.col,
                        m.signature) for m in program.metamethods]
        out.append(symbol("metamethodscollection", "collection", line, col, line, col,
                          children=metas))
    return out


@dataclass(frozen=True)
class Fold:
    start: int              # 1-based lines
    end: int
    comment: bool = False


def folding_ranges(text: str) -> list[Fold]:
    """A fold for every block and block comment that spans lines (the closing
    brace's line stays visible, as editors show folded C-like code)."""
    out, opened = [], []
    line_of = _LineIndex(text)
    for match in _TOKENS.finditer(text):
        token = match.group()
        if token.startswith(lexicon.BLOCK_COMMENT[0]) and "comment" in (match.lastgroup or ""):
            first, last = line_of(match.start()), line_of(match.end() - 1)
            if last > first:
                out.append(Fold(first, last, True))
        elif token == "{":
            opened.append(line_of(match.start()))
        elif token == "}" and opened:
            first, last = opened.pop(), line_of(match.start())
            if last - 1 > first:
                out.append(Fold(first, last - 1))
    return sorted(out, key=lambda f: (f.start, f.end))


class _LineIndex:
    def __init__(self, text) -> None:
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def __call__(self, offset):
        import bisect
        return bisect.bisect_right(self.starts, offset)
