"""The language server under a burst of edits, through a real `colc lsp` over stdio:
edits that queue up are checked once, at their newest version, and a request sent
in the middle of the burst is answered from the last version checked."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from test_framing import frame, initialized_server

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
from bench_compiler import script

TYPED = "counter += 12345678;"


@pytest.fixture
def raw_server(tmp_path):
    server = initialized_server(tmp_path)
    yield server
    server.stop()


def _burst(uri, text):
    """TYPED typed character by character into a method in the middle (most versions
    do not parse), then a hover on a call further down; all written at once.
    Returns (bytes, last version, (typed row, hover row))."""
    lines = text.split("\n")
    row = [i for i, line in enumerate(lines) if "total -= 100;" in line][len(lines) // 40]
    hover_row = next(i for i in range(row, len(lines)) if "Touching()" in lines[i]) + 1
    hover_col = lines[hover_row - 1].index("Touching") + 2
    version = 2
    out = frame({"method": "textDocument/didChange", "params": {
        "textDocument": {"uri": uri, "version": version},
        "contentChanges": [{"range": {"start": {"line": row, "character": 0},
                                      "end": {"line": row, "character": 0}},
                            "text": "        \n"}]}})
    for k, ch in enumerate(TYPED):
        version += 1
        at = {"line": row, "character": 8 + k}
        out += frame({"method": "textDocument/didChange", "params": {
            "textDocument": {"uri": uri, "version": version},
            "contentChanges": [{"range": {"start": at, "end": at}, "text": ch}]}})
    out += frame({"id": 5, "method": "textDocument/hover", "params": {
        "textDocument": {"uri": uri},
        "position": {"line": hover_row, "character": hover_col}}})
    return out, version, (row, hover_row)


def _open(server, uri, text):
    server.send(frame({"method": "textDocument/didOpen", "params": {"textDocument": {
        "uri": uri, "languageId": "commonlang", "version": 1, "text": text}}}))
    assert _diagnostics_until(server, uri, 1)[0] == [1]


def _diagnostics_until(server, uri, version):
    """The versions of `uri` whose diagnostics were published, up to `version`'s."""
    seen, answers = [], {}
    while not seen or seen[-1] != version:
        message = server.inbox.get(timeout=60)
        assert message is not None, b"".join(server.stderr).decode()
        if message.get("method") == "textDocument/publishDiagnostics" \
                and message["params"]["uri"] == uri:
            seen.append(message["params"]["version"])
        elif "id" in message and "method" not in message:
            answers[message["id"]] = message
    return seen, answers


def test_a_burst_is_checked_once_at_its_newest_version(raw_server, tmp_path):
    uri = (tmp_path / "Big.commonlang").as_uri()
    text = script(2000)
    _open(raw_server, uri, text)
    data, last, _ = _burst(uri, text)
    raw_server.send(data)
    seen, answers = _diagnostics_until(raw_server, uri, last)
    # the reader may hand the loop the burst in a few pieces, and each piece may cost
    # a check; never one check per edit
    assert len(seen) <= 4, seen
    if 5 not in answers:
        answers[5] = raw_server.answer(5)
    hover = answers[5]["result"]
    assert hover is not None and "Touching" in hover["contents"]["value"]


def test_the_checked_text_is_the_newest(raw_server, tmp_path):
    uri = (tmp_path / "Big.commonlang").as_uri()
    text = script(2000)
    _open(raw_server, uri, text)
    data, last, (row, _) = _burst(uri, text)
    # one more edit that breaks the newest text on purpose: its error must be what is
    # published last, at the line the burst typed on
    last += 1
    data += frame({"method": "textDocument/didChange", "params": {
        "textDocument": {"uri": uri, "version": last},
        "contentChanges": [{"range": {"start": {"line": row, "character": 8},
                                      "end": {"line": row, "character": 8 + len("counter")}},
                            "text": "countr"}]}})
    raw_server.send(data)
    seen = []
    while True:
        message = raw_server.inbox.get(timeout=60)
        assert message is not None, b"".join(raw_server.stderr).decode()
        if message.get("method") == "textDocument/publishDiagnostics" \
                and message["params"]["uri"] == uri:
            seen.append(message["params"])
            if message["params"]["version"] == last:
                break
    errors = [d for d in seen[-1]["diagnostics"] if d["severity"] == 1]
    assert [(d["range"]["start"]["line"], d["message"].split("\n")[0]) for d in errors] == \
        [(row, "unknown variable 'countr'")], json.dumps(errors)[:500]
