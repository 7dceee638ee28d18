"""Cutting the language server's input into JSON-RPC messages, and surviving bad frames.

LSP frames each message with headers (`Content-Length: N`, an empty line) and N
bytes of JSON. pygls' own reader waits for a Content-Length forever when a header
lacks one, and reads a wrong length into the next message, so one badly framed
message would stop the server for good. This reader never trusts a frame blindly:

- a header block without a usable Content-Length (missing, negative, not a number),
  or a body that is not the JSON it should be, is reported as a `Fault` (JSON-RPC's
  -32700 parse error, or -32600 invalid request when the JSON is there but the frame
  around it is wrong) and reading goes on at the next `Content-Length:` header;
- when a body is not JSON but a JSON object starts where it starts (the length was
  too small, or missing), that object is taken as the message's extent, so the
  request it holds is answered with an error instead of never.

`Framer.feed(bytes)` returns what the bytes completed; `Framer.close()` what is left
at the end of the input. Nothing here does I/O, so every case is tested directly.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from typing import Any

PARSE_ERROR = -32700          # JSON-RPC 2.0: invalid JSON was received
INVALID_REQUEST = -32600      # JSON-RPC 2.0: the JSON is not a valid request

_HEADER = re.compile(rb"content-length[ \t]*:", re.I)
_END = re.compile(rb"\r?\n\r?\n")
_ANYTHING = re.compile(rb"\S")
# a header block this long with no end is not one: give up on it
_MAX_HEADERS = 64 * 1024
_DECODER = json.JSONDecoder()


@dataclass(frozen=True)
class Message:
    """A well-framed message: its JSON, decoded."""

    body: Any               # what json.loads gives: a dict for any message worth answering


@dataclass(frozen=True)
class Fault:
    """A frame that could not be read: the error to answer (to `id`, None when it
    is not known) and what was wrong, for the log."""

    code: int
    reason: str
    id: int | str | None = None


def _request_id(value):
    if isinstance(value, dict):
        found = value.get("id")
        if isinstance(found, (int, str)) and not isinstance(found, bool):
            return found
    return None


_INCOMPLETE = "incomplete"


def _object_at(data: bytes, start: int):
    """(object, end) of the JSON object that starts at `start` (after blanks);
    _INCOMPLETE when what is there so far may still become one; else None. latin-1
    keeps one character per byte, so the end is a byte offset."""
    text = data[start:].decode("latin-1")
    stripped = len(text) - len(text.lstrip())
    if stripped == len(text):
        return _INCOMPLETE
    if text[stripped] != "{":
        return None
    try:
        value, end = _DECODER.raw_decode(text, stripped)
    except json.JSONDecodeError as exc:
        return _INCOMPLETE if _cut_short(text, exc) else None
    return value, start + end


def _cut_short(text, error) -> bool:
    """Whether decoding failed only because the text stops early (an unterminated
    string is reported where it starts, a cut `tru` where it starts)."""
    rest = text[error.pos:]
    return error.pos >= len(text) or error.msg.startswith("Unterminated string") \
        or any(word.startswith(rest) for word in ("true", "false", "null", "-"))


class Framer:
    """Incremental reader of LSP frames."""

    def __init__(self) -> None:
        self._buffer = bytearray()     # (appended to in place: a big body comes in pieces)
        self._body_at = None      # where the body of the frame being read starts
        self._length = None       # its Content-Length (None: none usable)
        self._fault = ""          # what was wrong with its headers
        self._no_header_to = 0    # its body holds no header up to here (searched)

    def feed(self, data: bytes) -> list:
        """The Messages and Faults `data` completes, in order."""
        self._buffer += data
        return self._drain(final=False)

    def close(self) -> list:
        """What the end of the input leaves: a frame cut short is a Fault."""
        return self._drain(final=True)

    def _drain(self, final):
        out = []
        while self._body_at is not None or _ANYTHING.search(self._buffer):
            item = self._step(final)
            if item is None:
                break
            out.append(item)
        return out

    def _step(self, final):
        """The next Message or Fault, or None when more input is needed."""
        if self._body_at is None:
            fault = self._read_headers(final)
            if fault is not None or self._body_at is None:
                return fault
        if self._length is None:
            return self._misframed(self._body_at, final, self._fault)
        return self._read_body(final)

    # ----- headers ------------------------------------------------------------------

    def _read_headers(self, final):
        """Find the next header block and set _body_at, _length (and _fault when it
        has no usable length); a Fault when there is no block to be found."""
        buffer = self._buffer
        start = len(buffer) - len(buffer.lstrip(b"\r\n"))
        end = _END.search(buffer, start)
        if end is None:
            if len(buffer) - start <= _MAX_HEADERS and not final:
                return None
            self._skip_to_header(start + 1)
            return Fault(PARSE_ERROR, "a header block without an end")
        block = buffer[start:end.start()]
        header = _HEADER.search(block)
        if header is not None and header.start() > 0 \
                and block[header.start() - 1:header.start()] != b"\n":
            # bytes before the header (what was left of a body longer than its
            # Content-Length said): they are dropped, the header read
            self._buffer = buffer[start + header.start():]
            return self._read_headers(final)
        self._body_at = end.end()
        self._length, self._fault = None, ""
        self._no_header_to = 0
        if header is None:
            self._fault = "a header without Content-Length"
            return None
        value = block[header.end():].split(b"\n", 1)[0].strip()
        if not value.isdigit():
            self._fault = f"Content-Length {value.decode('latin-1')!r} is not a length"
            return None
        self._length = int(value)
        return None

    def _skip_to_header(self, start) -> None:
        """Drop everything before the next `Content-Length:` at or after `start`
        (keeping a tail that may be the beginning of one still arriving)."""
        found = _HEADER.search(self._buffer, start)
        if found is None:
            self._buffer = self._buffer[max(start, len(self._buffer) - 15):]
        else:
            self._buffer = self._buffer[found.start():]
        self._body_at = self._length = None

    # ----- bodies -------------------------------------------------------------------

    def _read_body(self, final):
        buffer, at, length = self._buffer, self._body_at, self._length
        if len(buffer) - at >= length:
            try:
                value = json.loads(buffer[at:at + length])
            except ValueError:
                return self._misframed(at, final, f"the body of Content-Length {length} is "
                                                 "not JSON", resume=at + length)
            self._buffer = buffer[at + length:]
            self._body_at = self._length = None
            if not isinstance(value, dict):
                return Fault(INVALID_REQUEST, "the message is not a JSON object")
            return Message(value)
        # not all there yet; but a whole object followed by the next header means the
        # length was too large, and waiting would wait for ever (looked for only when
        # a header has come: a big body arrives in many pieces)
        header = _HEADER.search(buffer, max(at, self._no_header_to - 16))
        if header is None:
            self._no_header_to = len(buffer)
        found = _object_at(buffer, at) if header else None
        if isinstance(found, tuple) and _HEADER.match(buffer[found[1]:].lstrip()):
            return self._wrong_frame(found, f"Content-Length {length} is more than the body")
        if not final:
            return None
        self._buffer, self._body_at, self._length = bytearray(), None, None
        return Fault(PARSE_ERROR, f"the input ended inside a body of {length} bytes")

    def _misframed(self, at, final, reason, resume=None):
        """A body that cannot be taken as its frame says: the JSON object at its start
        when there is one (its request gets an answer), else a parse error, and
        reading goes on at the next header. None while the rest may still come."""
        found = _object_at(self._buffer, at)
        if isinstance(found, tuple):
            return self._wrong_frame(found, reason)
        if found is _INCOMPLETE and not final:
            return None
        if resume is None:
            resume = at
            if not final and _HEADER.search(self._buffer, at) is None:
                return None
        self._skip_to_header(resume)
        return Fault(PARSE_ERROR, reason)

    def _wrong_frame(self, found, reason):
        value, end = found
        self._buffer = self._buffer[end:]
        self._body_at = self._length = None
        return Fault(INVALID_REQUEST, reason, _request_id(value))
