"""Source files: reading them safely and mapping offsets to line:col."""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field

from commonlang.diagnostics import CompileError, Diagnostic, Severity


@dataclass
class SourceFile:
    """The text of one input file and the table that turns offsets into positions."""

    path: str
    text: str
    _line_starts: list[int] = field(default_factory=list, repr=False)

    def __post_init__(self) -> None:
        starts = [0]
        find = self.text.find
        pos = find("\n")
        while pos != -1:
            starts.append(pos + 1)
            pos = find("\n", pos + 1)
        self._line_starts = starts

    @property
    def lines(self) -> list[str]:
        return self.text.split("\n")

    def position(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of a character offset."""
        index = bisect.bisect_right(self._line_starts, offset) - 1
        return index + 1, offset - self._line_starts[index] + 1


# The largest input colc reads: 2 MiB is some 60,000 lines of script, more than any
# robot program needs (parsing 50,000 lines takes ~430 MB of memory); without a
# limit `colc build /dev/zero` would read until memory runs out.
MAX_SOURCE_BYTES = 2 * 1024 * 1024


def read_source(path: str, what: str = "file") -> SourceFile:
    """Read a UTF-8 text file; unreadable, undecodable or oversized input (more than
    MAX_SOURCE_BYTES) is a CompileError."""
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_SOURCE_BYTES + 1)
    except FileNotFoundError:
        raise CompileError([Diagnostic(Severity.ERROR, f"no such {what}: '{path}'", path,
                                        code="E0001")])
    except IsADirectoryError:
        raise CompileError([Diagnostic(Severity.ERROR, f"'{path}' is a directory, not a {what}",
                                        path, code="E0002")])
    except OSError as exc:
        raise CompileError([Diagnostic(Severity.ERROR, f"cannot read {what}: {exc.strerror}",
                                        path, code="E0003")])
    if len(data) > MAX_SOURCE_BYTES:
        raise CompileError([Diagnostic(
            Severity.ERROR, f"{what} is larger than {MAX_SOURCE_BYTES // (1024 * 1024)} MiB, "
            "the most colc reads", path,
            notes=("split the program, or check that this is the file you meant",),
            code="E0004")])
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise CompileError([Diagnostic(
            Severity.ERROR, f"{what} is not valid UTF-8 (byte 0x{data[exc.start]:02x})",
            path, line, col, code="E0005")])
    if text.startswith("\ufeff"):
        text = text[1:]
    return SourceFile(path, text.replace("\r\n", "\n"))
