"""The studio's door under load, each figure beside its reference from the same run
(these machines are noisy: compare within a run only).

    python bench/bench_studio_door.py

- the server's peak memory (VmHWM) growth while it refuses an 800 MB body, declared
  (Content-Length) and chunked (no length), beside the growth for a 1 MB body it
  accepts (issue 24: the refusals must stay within 10 MB);
- how long SIGTERM takes to end a studio while simavr runs a simulation, and the
  processes left behind, beside an idle studio's SIGTERM.
"""

from __future__ import annotations

import json
import re
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil
from websockets.sync.client import connect

ROOT = Path(__file__).resolve().parent.parent
MB = 1_000_000


def start(folder):
    process = subprocess.Popen(
        [shutil.which("colc") or "colc", "studio", "MyScript.commonlang", "--no-browser",
         "--http-port", "0"], cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
        text=True)
    found = re.search(r":(\d+)/\?token=(\S+)", process.stdout.readline())
    return process, int(found.group(1)), found.group(2)


def cmdline(process):
    try:
        return " ".join(process.cmdline())
    except psutil.Error:
        return ""


def peak(pid):
    with open(f"/proc/{pid}/status", encoding="ascii") as status:
        return next(int(line.split()[1]) * 1024 for line in status
                    if line.startswith("VmHWM:"))


def post(port, token, size, chunked):
    """POST `size` bytes of a JSON text field, until the server answers; its status."""
    head = (f"POST /api/text HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            f"Authorization: token {token}\r\nContent-Type: application/json\r\n")
    body_start = b'{"name": "MyScript.commonlang", "text": "'
    filler = size - len(body_start) - 2
    head += "Transfer-Encoding: chunked\r\n\r\n" if chunked else f"Content-Length: {size}\r\n\r\n"
    pieces = [body_start] + [b"/" * min(MB, filler - i) for i in range(0, filler, MB)] + [b'"}']
    with socket.create_connection(("127.0.0.1", port), timeout=120) as conn:
        conn.sendall(head.encode())
        try:
            for piece in pieces:
                if select.select([conn], [], [], 0)[0]:
                    break
                conn.sendall(b"%x\r\n%s\r\n" % (len(piece), piece) if chunked else piece)
            if chunked:
                conn.sendall(b"0\r\n\r\n")
        except (BrokenPipeError, ConnectionResetError):
            pass
        answer = conn.recv(4096).split(b"\r\n", 1)[0].decode()
    return answer.split(" ", 2)[1] if answer else "closed"


def memory(folder):
    print(f"{'body':<28}{'answer':>8}{'peak growth':>14}")
    for label, size, chunked in (("1 MB (reference, accepted)", MB, False),
                                 ("800 MB, Content-Length", 800 * MB, False),
                                 ("800 MB, chunked", 800 * MB, True)):
        process, port, token = start(folder)
        try:
            post(port, token, 1000, False)          # one request served first
            before = peak(process.pid)
            status = post(port, token, size, chunked)
            growth = peak(process.pid) - before
        finally:
            process.terminate()
            process.wait(30)
        print(f"{label:<28}{status:>8}{growth / MB:>11.1f} MB")


def stop_one(process, port, token, text, simulating):
    """SIGTERM the studio (after starting a Shield-Bot simulation, if asked): (seconds
    to its exit, the processes it had started that are still alive)."""
    seen = {}
    with connect(f"ws://127.0.0.1:{port}/ws",
                 additional_headers={"Authorization": f"token {token}"}) as ws:
        if simulating:
            ws.send(json.dumps({"id": 1, "kind": "simulate", "name": "MyScript.commonlang",
                                "text": text, "target": "ShieldBot1", "duration_ms": 600_000}))
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline and not any(
                    cmdline(p).startswith(("avr_harness", "/")) and "avr_harness" in
                    cmdline(p).split(" ")[0] and ".elf" in cmdline(p) for p in seen.values()):
                seen.update((p.pid, p) for p in
                            psutil.Process(process.pid).children(recursive=True))
                time.sleep(0.05)
        started = time.perf_counter()
        process.send_signal(signal.SIGTERM)
        process.wait(60)
        took = time.perf_counter() - started
    left = [p for p in seen.values() if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
    return took, left


def stopping(folder):
    print(f"\n{'SIGTERM':<28}{'exit after':>12}{'left behind':>13}")
    text = (folder / "MyScript.commonlang").read_text()
    for label, simulating in (("idle (reference)", False), ("during a simavr run", True)):
        process, port, token = start(folder)
        try:
            took, left = stop_one(process, port, token, text, simulating)
        finally:
            if process.poll() is None:
                process.kill()
        for p in left:
            p.kill()
        print(f"{label:<28}{took:>10.2f} s{len(left):>13}")


def main():
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch) / "work"
        shutil.copytree(ROOT / "examples", folder)
        memory(folder)
        stopping(folder)


if __name__ == "__main__":
    sys.exit(main())
