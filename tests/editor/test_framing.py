"""Badly framed input to the language server: the frame reader on its own, then a real
`colc lsp` over stdio that must answer the next request normally."""

from __future__ import annotations

import json
import os
import queue
import shutil
import subprocess
import threading

import pytest

from commonlang.editor.framing import INVALID_REQUEST, PARSE_ERROR, Fault, Framer, Message


def _body(message):
    return json.dumps({"jsonrpc": "2.0", **message}).encode()


def frame(message, header=None):
    body = _body(message)
    if header is None:
        header = b"Content-Length: %d\r\n\r\n" % len(body)
    return header + body


NEXT = {"id": 9, "method": "next"}
BAD = {"id": 1, "method": "bad"}
LENGTH = len(_body(BAD))

# (what is sent before a good message, what the reader must make of it)
CASES = {
    "no Content-Length": (frame(BAD, b"Content-Type: text/plain\r\n\r\n"),
                          Fault(INVALID_REQUEST, "a header without Content-Length", 1)),
    "negative": (frame(BAD, b"Content-Length: -4\r\n\r\n"),
                 Fault(INVALID_REQUEST, "Content-Length '-4' is not a length", 1)),
    "not a number": (frame(BAD, b"Content-Length: 12a\r\n\r\n"),
                     Fault(INVALID_REQUEST, "Content-Length '12a' is not a length", 1)),
    "too small": (frame(BAD, b"Content-Length: 10\r\n\r\n"),
                  Fault(INVALID_REQUEST, "the body of Content-Length 10 is not JSON", 1)),
    "zero": (frame(BAD, b"Content-Length: 0\r\n\r\n"),
             Fault(INVALID_REQUEST, "the body of Content-Length 0 is not JSON", 1)),
    "too large": (frame(BAD, b"Content-Length: %d\r\n\r\n" % (LENGTH + 500)),
                  Fault(INVALID_REQUEST, f"Content-Length {LENGTH + 500} is more than the "
                                         "body", 1)),
    "not JSON": (b"Content-Length: 5\r\n\r\nhello",
                 Fault(PARSE_ERROR, "the body of Content-Length 5 is not JSON")),
    "no header at all": (b"hello there\r\n\r\n",
                         Fault(PARSE_ERROR, "a header without Content-Length")),
    "not an object": (b"Content-Length: 2\r\n\r\n[]",
                      Fault(INVALID_REQUEST, "the message is not a JSON object")),
}


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("chunk", [None, 1, 7])
def test_a_bad_frame_is_one_fault_and_the_next_message_is_read(name, chunk):
    sent, fault = CASES[name]
    data = sent + frame(NEXT)
    framer = Framer()
    got = []
    step = chunk or len(data)
    for i in range(0, len(data), step):
        got += framer.feed(data[i:i + step])
    got += framer.close()
    assert got == [fault, Message({"jsonrpc": "2.0", **NEXT})]


def test_good_frames_with_extra_headers_and_non_ascii_text():
    first = {"id": 1, "method": "a", "params": {"text": "é→😀"}}
    data = frame(first, b"Content-Length: %d\r\nContent-Type: application/vscode-jsonrpc; "
                        b"charset=utf-8\r\n\r\n" % len(_body(first))) + frame(NEXT)
    assert Framer().feed(data) == [Message({"jsonrpc": "2.0", **first}),
                                   Message({"jsonrpc": "2.0", **NEXT})]


def test_input_ending_inside_a_body_is_a_fault_not_a_wait():
    framer = Framer()
    assert framer.feed(b"Content-Length: 5000\r\n\r\n{\"a\":") == []
    assert framer.close() == [Fault(PARSE_ERROR, "the input ended inside a body of 5000 "
                                                 "bytes")]


def test_an_endless_header_block_is_dropped():
    framer = Framer()
    got = framer.feed(b"x" * (70 * 1024)) + framer.feed(frame(NEXT))
    assert got == [Fault(PARSE_ERROR, "a header block without an end"),
                   Message({"jsonrpc": "2.0", **NEXT})]


# ----- through a real server ------------------------------------------------------

class RawServer:
    """`colc lsp` on pipes, written to byte by byte as a test likes."""

    def __init__(self, cwd):
        colc = shutil.which("colc")
        if colc is None:
            pytest.fail("the colc command is not installed (pip install .)")
        env = dict(os.environ)
        env.pop("COLC_PATH", None)
        self.process = subprocess.Popen([colc, "lsp", "--stdio"], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                        cwd=cwd, env=env)
        self.inbox = queue.Queue()
        self.stderr = []
        threading.Thread(target=self._read, daemon=True).start()
        threading.Thread(target=lambda: self.stderr.extend(self.process.stderr),
                         daemon=True).start()

    def _read(self):
        stream = self.process.stdout
        while True:
            length = None
            while True:
                line = stream.readline()
                if not line:
                    self.inbox.put(None)
                    return
                if not line.strip():
                    break
                name, _, value = line.partition(b":")
                if name.strip().lower() == b"content-length":
                    length = int(value)
            self.inbox.put(json.loads(stream.read(length)))

    def send(self, data: bytes):
        self.process.stdin.write(data)
        self.process.stdin.flush()

    def answer(self, request_id, timeout=20):
        """The response to `request_id` (notifications in between are skipped)."""
        while True:
            message = self.inbox.get(timeout=timeout)
            assert message is not None, b"".join(self.stderr).decode()
            if message.get("id") == request_id and "method" not in message:
                return message

    def stop(self):
        self.send(frame({"id": 999, "method": "shutdown"}))
        self.answer(999)
        self.send(frame({"method": "exit"}))
        assert self.process.wait(timeout=20) == 0
        self.process.stdout.close()
        self.process.stdin.close()


def initialized_server(cwd) -> RawServer:
    """A `colc lsp` past its initialize handshake."""
    server = RawServer(cwd)
    server.send(frame({"id": 0, "method": "initialize",
                       "params": {"processId": None, "rootUri": None, "capabilities": {}}}))
    assert "capabilities" in server.answer(0)["result"]
    server.send(frame({"method": "initialized", "params": {}}))
    return server


@pytest.fixture
def raw_server(tmp_path):
    server = initialized_server(tmp_path)
    yield server
    server.stop()


def _hover(request_id):
    return {"id": request_id, "method": "textDocument/hover",
            "params": {"textDocument": {"uri": "file:///nowhere/X.commonlang"},
                       "position": {"line": 0, "character": 0}}}


@pytest.mark.parametrize("name", list(CASES))
def test_the_server_answers_the_request_after_a_bad_frame(raw_server, name):
    sent, fault = CASES[name]
    bad = sent.replace(b'"bad"', b'"textDocument/hover"')
    raw_server.send(bad + frame(_hover(2)))
    if fault.id is not None:
        error = raw_server.answer(fault.id)["error"]
        assert error["code"] == fault.code and fault.reason in error["message"]
    else:
        error = raw_server.answer(None)["error"]
        assert error["code"] == fault.code
    answer = raw_server.answer(2)
    assert "error" not in answer and answer["result"] is None


def test_a_request_with_params_of_the_wrong_shape_gets_an_error(raw_server):
    raw_server.send(frame({"id": 3, "method": "textDocument/hover", "params": {"x": 1}})
                    + frame(_hover(4)))
    assert raw_server.answer(3)["error"]["code"] == -32602
    assert raw_server.answer(4)["result"] is None


def test_a_big_body_in_many_pieces_holding_header_text_is_one_message():
    # the text of a document may say "Content-Length: 12": it is no header there
    text = ("x" * 1000 + "Content-Length: 12\r\n\r\n{}") * 300
    message = {"id": 3, "method": "textDocument/didOpen", "params": {"text": text}}
    data = frame(message) + frame(NEXT)
    framer, got = Framer(), []
    for i in range(0, len(data), 4096):
        got += framer.feed(data[i:i + 4096])
    assert got == [Message({"jsonrpc": "2.0", **message}), Message({"jsonrpc": "2.0", **NEXT})]
