"""`colc studio` as a process, over real sockets: the token in the printed address,
`--token`, an 800 MB body refused before the server's memory grows, and SIGTERM or
Ctrl+C during a simulation ending the simulation's child processes, then the
server."""

from __future__ import annotations

import json
import select
import signal
import socket
import time
import urllib.error
import urllib.request

import psutil
import pytest
from websockets.sync.client import connect

BODY_BYTES = 800_000_000
CHUNK = b"x" * 1_000_000
MAX_GROWTH = 10_000_000


def peak_rss(pid) -> int:
    """The process's peak resident memory (VmHWM), in bytes."""
    with open(f"/proc/{pid}/status", encoding="ascii") as status:
        for line in status:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    raise AssertionError("no VmHWM")


def get(url, headers=None):
    try:
        with urllib.request.urlopen(urllib.request.Request(url, headers=headers or {}),
                                    timeout=30) as answer:
            return answer.status, answer.read().decode(), answer.headers
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read().decode(), exc.headers


def test_the_printed_address_carries_the_token_and_only_it_opens_the_studio(start_studio):
    studio = start_studio()
    status, text, _ = get(f"{studio.base}api/session")
    assert status == 403 and "needs its token" in text
    status, page, headers = get(studio.url)
    assert status == 200 and "static/studio.js" in page
    cookie = headers["set-cookie"].split(";")[0]
    status, text, _ = get(f"{studio.base}api/session", {"Cookie": cookie})
    assert status == 200 and json.loads(text)["file"] == "MyScript.commonlang"
    # a second launch has another token: the first one's does not open it
    other = start_studio()
    assert other.token != studio.token
    assert get(f"{other.base}api/session", {"Cookie": cookie})[0] == 403
    assert get(f"{other.base}?token={studio.token}")[0] == 403


def test_token_sets_the_token(start_studio):
    studio = start_studio(extra=("--token", "classroom-42"))
    assert studio.token == "classroom-42"
    assert get(f"{studio.base}api/session",
               {"Authorization": "token classroom-42"})[0] == 200
    assert get(f"{studio.base}api/session", {"Authorization": "token classroom-4"})[0] == 403


def test_a_token_that_cannot_go_into_an_address_is_wrong_usage(studio_folder):
    from colc_testing import run_colc

    result = run_colc("studio", "--no-browser", "--token", "a b", cwd=studio_folder)
    assert result.returncode == 2 and "--token" in result.stderr


def send_huge_body(studio, chunked):
    """POST 800 MB (declared, or chunked without a length) until the server answers;
    (its status line, the bytes sent)."""
    head = (f"POST /api/text HTTP/1.1\r\nHost: 127.0.0.1:{studio.port}\r\n"
            f"Authorization: token {studio.token}\r\nContent-Type: application/json\r\n")
    head += "Transfer-Encoding: chunked\r\n\r\n" if chunked else \
        f"Content-Length: {BODY_BYTES}\r\n\r\n"
    sent = 0
    with socket.create_connection(("127.0.0.1", studio.port), timeout=30) as conn:
        conn.sendall(head.encode())
        try:
            while sent < BODY_BYTES:
                if select.select([conn], [], [], 0)[0]:
                    break                   # the server has answered
                piece = (b"%x\r\n" % len(CHUNK) + CHUNK + b"\r\n") if chunked else CHUNK
                conn.sendall(piece)
                sent += len(CHUNK)
        except (BrokenPipeError, ConnectionResetError):
            pass                            # it closed the connection on us: answered
        answer = b""
        while b"\r\n" not in answer:
            part = conn.recv(4096)
            if not part:
                break
            answer += part
    return answer.split(b"\r\n", 1)[0].decode(), sent


@pytest.mark.parametrize("chunked", [False, True], ids=["declared", "chunked"])
def test_an_800_mb_body_is_refused_before_the_server_grows(start_studio, chunked):
    studio = start_studio()
    assert get(studio.url)[0] == 200            # the server is up and has served once
    before = peak_rss(studio.process.pid)
    status_line, sent = send_huge_body(studio, chunked)
    after = peak_rss(studio.process.pid)
    assert status_line == "HTTP/1.1 413 Request Entity Too Large" or \
        status_line.startswith("HTTP/1.1 413"), status_line
    assert after - before <= MAX_GROWTH, (before, after, sent)
    # and it still serves
    assert get(f"{studio.base}api/session", {"Authorization": f"token {studio.token}"})[0] \
        == 200


def wait_for(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = predicate()
        if found:
            return found
        time.sleep(0.05)
    pytest.fail(f"timed out waiting for {what}")


def cmdline(process):
    try:
        return process.cmdline()
    except psutil.Error:
        return []


def simavr_run(args) -> bool:
    """The avr harness running a firmware (not the compiler building the harness,
    whose command line names it too)."""
    return bool(args) and "avr_harness" in args[0] and any(a.endswith(".elf") for a in args)


def tree(pid):
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "Ctrl+C"])
def test_stopping_during_a_simulation_leaves_no_process_behind(start_studio, studio_folder,
                                                               sig):
    studio = start_studio()
    text = (studio_folder / "MyScript.commonlang").read_text()
    with connect(f"ws://127.0.0.1:{studio.port}/ws",
                 additional_headers={"Authorization": f"token {studio.token}"}) as ws:
        # the Shield-Bot's firmware in simavr (the avr harness): a child that, unlike
        # the EV3's runner, does not end with its parent
        ws.send(json.dumps({"id": 1, "kind": "simulate", "name": "MyScript.commonlang",
                            "text": text, "scenario": "scenarios/whisker.toml",
                            "target": "ShieldBot1", "duration_ms": 600_000}))
        children = wait_for(lambda: [p for p in tree(studio.process.pid)
                                     if simavr_run(cmdline(p))],
                            120, "the simulation's simavr")
        seen = {p.pid: p for p in children}
        studio.process.send_signal(sig)
        deadline = time.monotonic() + 30
        while studio.process.poll() is None and time.monotonic() < deadline:
            seen.update((p.pid, p) for p in tree(studio.process.pid))
            time.sleep(0.05)
        assert studio.process.poll() is not None, "the server is still running"
    alive = [p for p in seen.values() if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
    assert alive == [], [(p.pid, p.cmdline()) for p in alive]
    assert "Traceback" not in studio.process.stderr.read()
