"""The studio's locked door and what it reads (door.py, incoming.py), in-process
through Starlette's TestClient: the token (address, cookie, header), refusals
without it, bodies limited while they arrive, JSON Python would take but the studio
must not (lone surrogates, deep nesting, NaN), new files that must not overwrite."""

from __future__ import annotations

import json
import shutil

import pytest

from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from colc_testing import ROOT
from commonlang.studio.door import cookie_name, new_token
from commonlang.studio.incoming import MAX_DEPTH, MAX_REQUEST_BYTES
from commonlang.studio.server import create_app

PORT = 8124
BASE = f"http://127.0.0.1:{PORT}"
TOKEN = new_token()


@pytest.fixture
def folder(tmp_path):
    work = tmp_path / "work"
    (work / "scenarios").mkdir(parents=True)
    shutil.copy(ROOT / "examples" / "MyScript.commonlang", work)
    shutil.copy(ROOT / "examples" / "scenarios" / "whisker.toml", work / "scenarios")
    return work


@pytest.fixture
def app(folder):
    return create_app(folder, "MyScript.commonlang", port_of=lambda: PORT, token=TOKEN)


@pytest.fixture
def stranger(app):
    """A client without the token: another user of the same computer."""
    with TestClient(app, base_url=BASE) as c:
        yield c


@pytest.fixture
def client(app):
    with TestClient(app, base_url=BASE, headers={"Authorization": f"token {TOKEN}"}) as c:
        yield c


def test_tokens_are_random_per_launch():
    tokens = {new_token() for _ in range(50)}
    assert len(tokens) == 50 and all(len(t) >= 32 for t in tokens)


@pytest.mark.parametrize("path", ["/", "/api/session", "/static/studio.js",
                                  "/api/file?name=MyScript.commonlang", "/favicon.ico"])
def test_every_request_without_the_token_is_refused(stranger, path):
    answer = stranger.get(path)
    assert answer.status_code == 403
    assert "needs its token" in answer.text


def test_nothing_changes_without_the_token(stranger, folder):
    before = (folder / "MyScript.commonlang").read_text()
    answer = stranger.put("/api/file", json={"name": "MyScript.commonlang", "text": "x"})
    assert answer.status_code == 403
    assert stranger.put("/api/file", json={"name": "MyScript.commonlang", "text": "x"},
                        params={"token": TOKEN[:-1] + ("A" if TOKEN[-1] != "A" else "B")}) \
        .status_code == 403
    assert (folder / "MyScript.commonlang").read_text() == before
    with pytest.raises(WebSocketDisconnect):
        with stranger.websocket_connect(f"ws://127.0.0.1:{PORT}/ws") as ws:
            ws.receive_json()


def test_the_address_with_the_token_sets_a_cookie_that_lets_the_page_in(stranger):
    page = stranger.get("/", params={"token": TOKEN})
    assert page.status_code == 200
    cookie = page.headers["set-cookie"]
    assert cookie.startswith(f"{cookie_name(PORT)}={TOKEN};")
    assert "HttpOnly" in cookie and "SameSite=Strict" in cookie
    # the client now sends the cookie, as the browser does: the API and the websocket
    assert stranger.get("/api/session").status_code == 200
    with stranger.websocket_connect(f"ws://127.0.0.1:{PORT}/ws") as ws:
        ws.send_json({"id": 1, "kind": "nonsense", "name": "MyScript.commonlang"})
        assert ws.receive_json()["kind"] == "error"


def test_a_cookie_of_another_studios_port_does_not_open_this_one(app):
    with TestClient(app, base_url=BASE,
                    cookies={cookie_name(PORT + 1): TOKEN, "other": TOKEN}) as c:
        assert c.get("/api/session").status_code == 403
    with TestClient(app, base_url=BASE, cookies={cookie_name(PORT): TOKEN}) as c:
        assert c.get("/api/session").status_code == 200


def test_the_token_in_a_header_works_and_only_the_exact_one(app):
    for header, status in ((f"token {TOKEN}", 200), (f"Token {TOKEN}", 200),
                           (f"token {TOKEN}x", 403), (f"Bearer {TOKEN}", 403),
                           ("token ", 403)):
        with TestClient(app, base_url=BASE, headers={"Authorization": header}) as c:
            assert c.get("/api/session").status_code == status, header


def test_the_app_refuses_to_run_without_a_token(folder):
    with pytest.raises(ValueError):
        create_app(folder, None, port_of=lambda: PORT, token="")


BAD_JSON = [
    (b'{"name": "MyScript.commonlang", "text": "\\ud800"}', "lone surrogate"),
    (b'{"name": "MyScript.commonlang", "text": "ok", "\\udfff": 1}', "lone surrogate"),
    (b'{"name": "MyScript.commonlang", "text": "a\\ud83dz"}', "lone surrogate"),
    (b"[" * 100_000, "nests deeper"),
    (b'{"a": ' * 100_000, "nests deeper"),
    (b'{"a": ' + b"[" * (MAX_DEPTH + 5) + b"]" * (MAX_DEPTH + 5) + b"}", "nests deeper"),
    (b'{"name": "MyScript.commonlang", "duration_ms": NaN}', "not JSON"),
    (b'{"name": "MyScript.commonlang", "text": "\xff"}', "not UTF-8"),
]


BAD_JSON_IDS = ["lone-surrogate", "lone-surrogate-key", "lone-high-surrogate", "deep-list",
                "deep-object", "over-max-depth", "nan", "not-utf8"]


@pytest.mark.parametrize("body, reason", BAD_JSON, ids=BAD_JSON_IDS)
def test_json_the_studio_cannot_use_is_400_with_a_message(client, body, reason):
    for path in ("/api/text", "/api/simulate"):
        answer = client.post(path, content=body)
        assert answer.status_code == 400, (path, answer.text)
        assert reason in answer.json()["error"]
    answer = client.put("/api/file", content=body)
    assert answer.status_code == 400


@pytest.mark.parametrize("body, reason", BAD_JSON[:6], ids=BAD_JSON_IDS[:6])
def test_the_websocket_answers_bad_json_with_an_error_and_goes_on(client, folder, body, reason):
    with client.websocket_connect(f"ws://127.0.0.1:{PORT}/ws") as ws:
        ws.send_text(body.decode("utf-8"))
        answer = ws.receive_json()
        assert answer["kind"] == "error" and reason in answer["error"]
        assert "bug" not in answer["error"]
        ws.send_json({"id": 2, "kind": "text", "name": "MyScript.commonlang",
                      "text": (folder / "MyScript.commonlang").read_text()})
        assert ws.receive_json()["kind"] == "view"


def test_a_binary_websocket_frame_is_read_or_refused_like_text(client, folder):
    with client.websocket_connect(f"ws://127.0.0.1:{PORT}/ws") as ws:
        ws.send_bytes(b"\xff\xfe")
        answer = ws.receive_json()
        assert answer["kind"] == "error" and "not UTF-8" in answer["error"]
        ws.send_bytes(json.dumps({"id": 4, "kind": "text", "name": "MyScript.commonlang",
                                  "text": (folder / "MyScript.commonlang").read_text()})
                      .encode())
        assert ws.receive_json()["kind"] == "view"


def test_a_surrogate_pair_is_text_and_saved(client, folder):
    answer = client.put("/api/file", content=b'{"name": "MyScript.commonlang", '
                                             b'"text": "// \\ud83d\\ude00\\n"}')
    assert answer.status_code == 200
    assert (folder / "MyScript.commonlang").read_text(encoding="utf-8") == "// \U0001F600\n"


def test_a_chunked_body_over_the_limit_is_refused(client):
    """Without a Content-Length the body is counted as it comes (the TestClient
    hands it over whole; test_server_process.py checks the real server's memory)."""
    answer = client.post("/api/text", content=(b"x" * 100_000 for _ in range(50)))
    assert answer.status_code == 413
    assert "too large" in answer.json()["error"]


def test_a_declared_length_over_the_limit_is_refused_at_once(client):
    answer = client.post("/api/text", content=b"{}",
                         headers={"Content-Length": str(MAX_REQUEST_BYTES + 1)})
    assert answer.status_code == 413


def test_a_new_file_never_overwrites_one(client, folder):
    before = (folder / "MyScript.commonlang").read_text()
    answer = client.put("/api/file", json={"name": "MyScript.commonlang", "text": "",
                                           "create": True})
    assert answer.status_code == 409 and "exists" in answer.json()["error"]
    assert (folder / "MyScript.commonlang").read_text() == before
    answer = client.put("/api/file", json={"name": "Fresh.commonlang", "text": "// new\n",
                                           "create": True})
    assert answer.status_code == 200
    assert answer.json()["files"] == ["Fresh.commonlang", "MyScript.commonlang"]
    assert (folder / "Fresh.commonlang").read_text() == "// new\n"
