"""The language server's stdio loop: read every message as it arrives, check when idle.

pygls' own loop reads one message, handles it, and only then reads the next, so the
server cannot see what is waiting behind a slow check, and its reader never
recovers from a badly framed message. This loop replaces it (pygls still structures
and dispatches each message):

- a thread reads stdin as fast as it comes and cuts it into messages (framing.py);
  each goes into the loop's queue at once;
- the loop handles the queued messages in order — a didChange only records the new
  text, a request is answered from the last checked version — and when the queue is
  empty it runs the checks the changes asked for (`server.run_idle_checks`). So a
  burst of edits that arrived during a slow check costs one check, of the newest
  text, and nothing waits behind a check that is already out of date;
- a frame that cannot be read is logged and answered with its JSON-RPC error
  (-32700, -32600), and reading goes on at the next header.
"""

from __future__ import annotations

import asyncio
import json
import logging
import os
import threading
from collections.abc import Callable
from typing import IO, TYPE_CHECKING, Any, Protocol

from pygls.exceptions import JsonRpcException

from commonlang.editor.framing import INVALID_REQUEST, Fault, Framer, Message

if TYPE_CHECKING:
    from pygls.protocol import JsonRPCProtocol

log = logging.getLogger(__name__)
_CHUNK = 64 * 1024


class _Writer:
    """stdout as pygls writes to it: whole frames, flushed at once."""

    def __init__(self, stdout) -> None:
        self._stdout = stdout

    def close(self) -> None:
        self._stdout.close()

    def write(self, data: bytes) -> None:
        self._stdout.write(data)
        self._stdout.flush()


def _send(server, payload: dict) -> None:
    body = json.dumps({"jsonrpc": "2.0", **payload}).encode()
    server.protocol.writer.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)


def _error(server, request_id, code, message) -> None:
    _send(server, {"id": request_id, "error": {"code": code, "message": message}})


def _read(stdin, loop, inbox, arrived) -> None:
    """The reader thread: the frames of each read from stdin into the loop's queue,
    as one list (so what arrived together is seen together); None at the end."""
    framer = Framer()
    fd = stdin.fileno()
    try:
        while True:
            try:
                data = os.read(fd, _CHUNK)
            except OSError:
                data = b""
            items = framer.feed(data) if data else framer.close()
            if items:
                # counted at once, so the loop's thread sees it even in the middle of
                # its work (the queue itself only fills when the loop gets to it)
                arrived.read += 1
                loop.call_soon_threadsafe(inbox.put_nowait, items)
            if not data:
                loop.call_soon_threadsafe(inbox.put_nowait, None)
                return
    except RuntimeError:      # the loop is closed: the server has exited
        return


def handle(server: _Served, item: Message | Fault) -> None:
    """Handle one item of the queue: a Message or a Fault of framing.py."""
    if isinstance(item, Fault):
        log.warning("a badly framed message was skipped: %s", item.reason)
        what = "Parse error" if item.code != INVALID_REQUEST else "Invalid Request"
        _error(server, item.id, item.code, f"{what}: {item.reason}")
        return
    body = item.body
    request_id = body.get("id") if "method" in body else None
    if body.get("jsonrpc") != "2.0" or not isinstance(body.get("method", ""), str):
        log.warning("a message that is no JSON-RPC 2.0 request was skipped")
        _error(server, request_id if isinstance(request_id, (int, str)) else None,
               INVALID_REQUEST, "Invalid Request: not a JSON-RPC 2.0 message")
        return
    try:
        message = server.protocol.structure_message(body)
    except JsonRpcException as exc:
        log.warning("a message could not be read: %s", body.get("method"))
        if request_id is not None:
            _error(server, request_id, exc.CODE, f"{exc.MESSAGE}: {body.get('method')}")
        return
    server.protocol.handle_message(message)


class _Counts:
    """Batches read by the reader thread, and taken by the loop (each counter
    written by one thread only)."""

    read = 0
    taken = 0


class _Served(Protocol):
    """What the loop needs of its server (a CommonLangServer): a pygls LanguageServer
    that checks documents when it is idle."""

    queued_checks: bool

    @property
    def protocol(self) -> JsonRPCProtocol: ...

    def run_idle_checks(self, idle: Callable[[], bool]) -> None: ...

    def shutdown(self) -> None: ...


async def _run(server: _Served, stdin: IO[bytes]) -> None:
    loop = asyncio.get_running_loop()
    # each a batch of messages the reader thread framed; None when stdin ended
    inbox: asyncio.Queue[list[Any] | None] = asyncio.Queue()
    arrived = _Counts()
    threading.Thread(target=_read, args=(stdin, loop, inbox, arrived), daemon=True,
                     name="colc-lsp-reader").start()

    def idle() -> bool:
        return arrived.read == arrived.taken

    while True:
        items = await inbox.get()
        if items is None:
            return
        arrived.taken += 1
        for item in items:
            try:
                handle(server, item)
            except (SystemExit, KeyboardInterrupt, BrokenPipeError):
                raise
            except Exception:
                log.exception("handling a message failed")
            # what the handler scheduled (pygls' own replies, exit) runs before the
            # next one
            await asyncio.sleep(0)
        if inbox.empty() and idle():
            server.run_idle_checks(idle)


def serve_stdio(server: _Served, stdin: IO[bytes], stdout: IO[bytes]) -> None:
    """Run `server` (a pygls LanguageServer with run_idle_checks) on stdin/stdout
    until the client says exit or closes stdin."""
    server.protocol.set_writer(_Writer(stdout))
    server.queued_checks = True
    try:
        asyncio.run(_run(server, stdin))
    except BrokenPipeError:
        log.error("the client closed the connection")
    except (KeyboardInterrupt, SystemExit):
        pass
    finally:
        server.shutdown()

