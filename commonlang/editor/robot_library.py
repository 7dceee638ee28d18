"""The metamethods the robot libraries offer, for the language server: what a
script can declare in metamethodscollection, and where each is implemented.

The robots a document's scripts target come first (they may be files next to the
script); then every robot kind of the same search path (robots/catalog.py: the
script's folder, --config-path, COLC_PATH, the installed robot libraries). A
broken robot file only loses its metamethods here; its errors are the document's
diagnostics when a script targets it.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.frontend import lexicon
from commonlang.robots.catalog import read_catalog
from commonlang.robots.files import SearchPath, search_path
from commonlang.robots.model import MetamethodImpl

if TYPE_CHECKING:
    from commonlang.editor.analysis import Analysis


@dataclass(frozen=True)
class Offer:
    """One robot kind's implementation of a metamethod, and where the kind is from."""

    kind: str
    source: str             # the library's package, or the folder
    impl: MetamethodImpl


def _search(analysis):
    if analysis is not None and isinstance(analysis.folders, SearchPath):
        return analysis.folders
    return search_path(analysis.path if analysis is not None else None)


def offers(analysis: Analysis | None) -> dict[str, list[Offer]]:
    """{metamethod name: [Offer]}: targeted kinds first, then the search path's."""
    found: dict[str, list[Offer]] = {}
    seen: set[str] = set()

    def add(kind, source) -> None:
        if kind.name in seen:
            return
        seen.add(kind.name)
        for impl in kind.metamethods.values():
            found.setdefault(impl.name, []).append(Offer(kind.name, source, impl))

    catalog = read_catalog(_search(analysis)).kinds
    for robot in (analysis.robots.values() if analysis is not None else ()):
        entry = catalog.get(robot.kind.name)
        source = entry.source if entry is not None and entry.robot.file == robot.kind.file \
            else str(Path(robot.kind.file).parent)
        add(robot.kind, f"{source}; targeted")
    for entry in catalog.values():
        add(entry.robot, entry.source)
    return found


def signatures(offered: Iterable[Offer]) -> dict[str, list[Offer]]:
    """{named signature: [Offer]} of one metamethod's offers, in first-seen order:
    kinds that agree on a signature are one choice."""
    grouped: dict[str, list[Offer]] = {}
    for offer in offered:
        grouped.setdefault(offer.impl.named_signature, []).append(offer)
    return grouped


def documentation(offered: Iterable[Offer]) -> str:
    """Markdown: each kind's <doc> of a metamethod, with where the kind comes from."""
    return "\n\n".join(f"**{o.kind}** ({o.source}): {o.impl.doc or '(no doc)'}"
                       for o in offered)


# ----- where the cursor is (from the text: it may not parse) ---------------------------

_COLLECTION = re.compile(r"\bmetamethodscollection\s*\{")
_DECLARED = re.compile(r"\bmeta\s+\w+\s+([A-Za-z_]\w*)\s*\(")


def _before(lines, line, col):
    text = "\n".join(lines[:line - 1] + [lines[line - 1][:col - 1]]) \
        if 0 < line <= len(lines) else "\n".join(lines)
    return lexicon.without_noise(text)


def in_collection(lines: Sequence[str], line: int, col: int) -> bool:
    """True when (line, col) is inside `metamethodscollection { ... }`."""
    text = _before(lines, line, col)
    collections = list(_COLLECTION.finditer(text))
    opened = collections[-1] if collections else None      # the last one opened
    return opened is not None and "}" not in text[opened.end():]


def declared_names(lines: Iterable[str]) -> set[str]:
    """The metamethod names the text declares already."""
    return set(_DECLARED.findall(lexicon.without_noise("\n".join(lines))))


def declaration_start(lines: Sequence[str], line: int, col: int) -> int:
    """The column where the declaration being typed at (line, col) starts: after the
    last `;` or `{` on the line before the cursor, past blanks."""
    text = lines[line - 1][:col - 1] if 0 < line <= len(lines) else ""
    start = max(text.rfind(";"), text.rfind("{")) + 1
    while start < len(text) and text[start] in " \t":
        start += 1
    return start + 1
