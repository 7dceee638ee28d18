"""What the page sends, read with limits: a request body counted while it arrives,
and JSON read strictly.

A body larger than MAX_REQUEST_BYTES is refused as soon as its Content-Length says
so, or, without one (chunked), as soon as the bytes read pass the limit: the server
never holds more than the limit of one request. JSON that Python would accept but
the studio cannot use is refused with a message like any malformed JSON (400):
strings with a lone surrogate (`"\\ud800"`: not text, it cannot be saved or
compiled), nesting deeper than MAX_DEPTH, and NaN or Infinity.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from starlette.requests import Request

MAX_REQUEST_BYTES = 4_000_000
# a Blockly workspace nests about three levels per nested statement: 400 is a program
# nested over a hundred deep, beyond what a person writes or the compiler takes
MAX_DEPTH = 400


class RequestError(Exception):
    """A request the studio refuses; `status` is the HTTP status to answer with."""

    def __init__(self, status, message) -> None:
        super().__init__(message)
        self.status = status


async def read_body(request: Request, limit: int = MAX_REQUEST_BYTES) -> bytes:
    """The body of a Starlette request, refused (413) as soon as it is too large."""
    declared = request.headers.get("content-length")
    if declared is not None:
        if not declared.isdigit():
            raise RequestError(400, "the request's Content-Length is not a number")
        if int(declared) > limit:
            raise RequestError(413, f"the request is too large (at most {limit} bytes)")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise RequestError(413, f"the request is too large (at most {limit} bytes)")
        chunks.append(chunk)
    return b"".join(chunks)


def _refuse_constant(name):
    raise ValueError(f"{name} is not a JSON number")


def _check_values(data):
    """Refuse a lone surrogate in any string, and nesting deeper than MAX_DEPTH
    (iteratively: a deep value must not exhaust the stack here either)."""
    stack = [(data, 1)]
    while stack:
        value, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise RequestError(400, f"the request nests deeper than {MAX_DEPTH} levels")
        if isinstance(value, str):
            _check_text(value)
        elif isinstance(value, dict):
            for key, item in value.items():
                _check_text(key)
                stack.append((item, depth + 1))
        elif isinstance(value, list):
            stack.extend((item, depth + 1) for item in value)


def _check_text(text: str):
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise RequestError(400, f"the request has a lone surrogate "
                                f"(\\u{ord(text[exc.start]):04x}), which is not text") from None


def parse_object(raw: bytes | str) -> dict[str, Any]:
    """A JSON object from bytes or text, checked as the module says; RequestError
    (400) with the reason otherwise."""
    try:
        text = raw.decode("utf-8") if isinstance(raw, bytes) else raw
        data = json.loads(text or "null", parse_constant=_refuse_constant)
    except UnicodeDecodeError:
        raise RequestError(400, "the request is not UTF-8 text") from None
    except RecursionError:
        raise RequestError(400, f"the request nests deeper than {MAX_DEPTH} levels") from None
    except ValueError as exc:
        raise RequestError(400, f"the request is not JSON ({exc})") from None
    if not isinstance(data, dict):
        raise RequestError(400, "the request is not a JSON object")
    _check_values(data)
    return data
