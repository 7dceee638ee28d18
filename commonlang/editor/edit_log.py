"""Where a place of an older version of a document is now, after some edits.

Requests are answered from the last version that parsed; while someone types a
statement, the versions in between do not parse, and the one that did may be a few
edits old. An edit above a name moves it (a new line pushes every later name one
line down), so a position of the current text is mapped back to that version
before looking it up, and what is found is mapped forward again to be shown.

Positions are (line, character) pairs, 0-based, in the client's units, as the
edits arrive in didChange. A place inside a changed stretch has no counterpart.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from lsprotocol import types


def _end_of(start, text):
    """Where inserting `text` at `start` ends."""
    lines = text.split("\n")
    if len(lines) == 1:
        return start[0], start[1] + len(text)
    return start[0] + len(lines) - 1, len(lines[-1])


class EditLog:
    """The edits since a version (`mark` starts over; a whole-text change loses the
    thread, and positions are then taken as they are)."""

    def __init__(self) -> None:
        # (start, old_end, new_end), each a (line, character)
        self.edits: list[tuple[tuple[int, int], tuple[int, int], tuple[int, int]]] = []
        self.known = True

    def mark(self) -> None:
        self.edits = []
        self.known = True

    def record(self, changes: Iterable[types.TextDocumentContentChangeEvent]) -> None:
        """The content changes of one didChange, in order."""
        for change in changes:
            change_range = getattr(change, "range", None)
            if change_range is None:
                self.edits = []
                self.known = False
                continue
            start = (change_range.start.line, change_range.start.character)
            old_end = (change_range.end.line, change_range.end.character)
            self.edits.append((start, old_end, _end_of(start, change.text)))

    def back(self, position: tuple[int, int]) -> tuple[int, int] | None:
        """The place in the marked version of a place of the current text, or None."""
        if not self.known:
            return position
        for start, old_end, new_end in reversed(self.edits):
            position = _move(position, start, new_end, old_end)
            if position is None:
                return None
        return position

    def forward(self, position: tuple[int, int]) -> tuple[int, int] | None:
        """The place in the current text of a place of the marked version, or None."""
        if not self.known:
            return position
        for start, old_end, new_end in self.edits:
            position = _move(position, start, old_end, new_end)
            if position is None:
                return None
        return position


def _move(position, start, end_before, end_after):
    """Across one edit that turned start..end_before into start..end_after."""
    if position < start:
        return position
    if position < end_before:          # inside what was replaced
        return position if position == start else None
    line, character = position
    if line == end_before[0]:
        return end_after[0], end_after[1] + character - end_before[1]
    return line + end_after[0] - end_before[0], character
