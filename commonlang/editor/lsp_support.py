"""What the language server and its request handlers share: the guard that keeps a
failing handler from reaching pygls's loop, LSP ranges of colc's positions, and
reading a file's lines for them. (Its own module so that the handlers, in
lsp_requests.py, and the server, in language_server.py, need not import each other.)"""

from __future__ import annotations

import functools
import logging
import traceback
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, TypeVar

from lsprotocol import types

if TYPE_CHECKING:
    from pygls.workspace import PositionCodec

# the server's logger: a handler's failure is logged as the server's
log = logging.getLogger("commonlang.editor.language_server")


# a request handler of lsp_requests.py
_Handler = TypeVar("_Handler", bound=Callable[..., object])


def guarded(default: object) -> Callable[[_Handler], _Handler]:
    """Catch everything a request handler raises: log it, answer `default`."""
    def wrap(handler):
        @functools.wraps(handler)
        def guarded(*args):
            try:
                return handler(*args)
            except Exception as exc:
                log.error("%s failed: %s", handler.__name__, short_traceback(exc))
                return default
        return guarded
    return wrap


def short_traceback(exc: BaseException, frames: int = 8) -> str:
    """The last few frames only: a RecursionError's full traceback is thousands of
    lines, and stderr is a pipe the client may read slowly."""
    return "".join(traceback.format_exception(exc, limit=-frames)).rstrip()


def client_range(lines: Sequence[str], codec: PositionCodec, line: int, col: int,
                 length: int) -> types.Range:
    """LSP range of a 1-based (line, col, length) in characters of `lines`."""
    if line <= 0 or line > max(len(lines), 1):
        first = lines[0] if lines else ""
        start, end = (0, 0), (0, len(first))
    elif col <= 0:
        text = lines[line - 1] if line <= len(lines) else ""
        start, end = (line - 1, 0), (line - 1, len(text.rstrip("\r\n")))
    else:
        start, end = (line - 1, col - 1), (line - 1, col - 1 + max(length, 1))
    return types.Range(
        start=codec.position_to_client_units(lines, types.Position(*start)),
        end=codec.position_to_client_units(lines, types.Position(*end)))


def read_lines(path: str) -> list[str]:
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            return handle.read().split("\n")
    except OSError:
        return []
