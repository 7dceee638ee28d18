"""Quick fixes for the diagnostics of a document, as text edits.

Each fix keys on a diagnostic's code and fields (diagnostic_codes.py), never on
its English text:
- a diagnostic with `suggestions` (an unknown name: "did you mean 'X'?") replaces
  the name it underlines with X;
- an unknown metamethod (E0202) that robot libraries implement gets one fix per
  signature they implement it with: its `meta` declaration, inserted at the end of
  metamethodscollection (robot_library.py);
- a method that must return on every path (E0314) gets a `return` of the type's
  default value before the method's closing brace.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.diagnostics import Diagnostic
from commonlang.editor import robot_library
from commonlang.editor.structure import _closing
from commonlang.frontend import lexicon
from commonlang.frontend import syntax as s
from commonlang.middle.lower import DEFAULT_TEXT

if TYPE_CHECKING:
    from commonlang.editor.analysis import Analysis

UNKNOWN_METAMETHOD, MISSING_RETURN = "E0202", "E0314"


@dataclass(frozen=True)
class Edit:
    """Replace line:col..end_line:end_col (1-based, characters) by text."""

    line: int
    col: int
    end_line: int
    end_col: int
    text: str


@dataclass(frozen=True)
class Fix:
    title: str
    diagnostic: Diagnostic  # what it fixes
    edits: tuple[Edit, ...]
    preferred: bool = False


def _overlaps(diag, start, end):
    if not diag.line:
        return False
    first = (diag.line, diag.col or 1)
    last = (diag.line, (diag.col or 1) + max(diag.length, 1))
    return first <= end and start <= last


def fixes(analysis: Analysis, start: tuple[int, int], end: tuple[int, int]) -> list[Fix]:
    """The fixes for the document's diagnostics that touch start..end (1-based)."""
    out = []
    for diag in analysis.diagnostics:
        if (diag.file and diag.file != analysis.path) or not _overlaps(diag, start, end):
            continue
        suggestions = diag.get("suggestions") if diag.col else None
        for name in suggestions if isinstance(suggestions, (list, tuple)) else ():
            out.append(Fix(f"Change to '{name}'", diag, (Edit(
                diag.line, diag.col, diag.line, diag.col + diag.length, name),),
                preferred=True))
        if diag.code == UNKNOWN_METAMETHOD and analysis.parsed:
            out += _declarations(analysis, diag, diag.get("name"))
        if diag.code == MISSING_RETURN and analysis.parsed:
            out += _missing_return(analysis, diag)
    return out


def _declarations(analysis, diag, name):
    offered = robot_library.offers(analysis).get(name, [])
    where = _collection_end(analysis.source)
    if where is None:
        return []
    out = []
    for group in robot_library.signatures(offered).values():
        kinds = ", ".join(o.kind for o in group)
        declaration = group[0].impl.declaration
        out.append(Fix(f"Declare '{declaration}' (implemented by {kinds})", diag,
                       (_insert_line(analysis.source, where, "    " + declaration),),
                       preferred=len(out) == 0))
    return out


def _collection_end(source):
    """Offset of metamethodscollection's closing brace, or None."""
    found = re.search(r"\bmetamethodscollection\b", lexicon.without_noise(source.text))
    if found is None:
        return None
    return _closing(source.text, found.end())


def _insert_line(source, brace, text):
    """An edit that puts `text` on a line of its own just before the brace at offset
    `brace` (on the brace's line when only blanks precede it)."""
    line, col = source.position(brace)
    before = source.lines[line - 1][:col - 1]
    if before.strip():
        return Edit(line, col, line, col, "\n" + text + "\n")
    return Edit(line, 1, line, 1, text + "\n")


def _missing_return(analysis, diag):
    for script in analysis.program.scripts:
        for method in script.methods:
            body = method.body
            if (body.end_line, body.end_col) != (diag.line, diag.col):
                continue
            if method.return_type == s.VOID:
                return []
            indent = re.match(r"\s*", analysis.source.lines[method.line - 1]).group()
            value = DEFAULT_TEXT[method.return_type]
            brace = analysis.source._line_starts[body.end_line - 1] + body.end_col - 1
            return [Fix(f"Add 'return {value};'", diag, (_insert_line(
                analysis.source, brace, f"{indent}    return {value};"),), preferred=True)]
    return []
