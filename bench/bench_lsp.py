"""Language server responsiveness on a 2,000-line script, this code beside a reference.

    python bench/bench_lsp.py [--reference REV] [--lines 2000] [--edits 15] [--gap-ms 50]

Drives `python -m commonlang lsp` over stdio with a small LSP client of its own (the
Content-Length framing of the protocol, nothing else), twice in the same run: with
this checkout's code, and with the code of git revision REV (default `main`,
extracted with `git archive` into a temporary folder and put first on PYTHONPATH).

Figures, per server:
- *edit -> diagnostics*: one character changed inside a method (an incremental
  didChange, as editors send them), then the time until the diagnostics of that
  version are published; --edits times, waiting for each. Median and max.
- *burst*: 20 keystrokes typed --gap-ms apart (a statement typed character by
  character, so most versions do not parse), a hover sent after every fifth one
  without waiting for its answer (the last right after the last keystroke); the
  time each hover takes to be answered, and the time from the last keystroke to
  the diagnostics of the last version.

The issue's targets: edit -> diagnostics <= 100 ms median, any request during a
burst answered <= 100 ms.
"""

from __future__ import annotations

import argparse
import json
import os
import queue
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from bench_compiler import script  # noqa: E402


class StdioClient:
    """A language client reduced to what the bench needs: send, and wait for a
    response or a notification matching a test."""

    def __init__(self, argv, env, cwd):
        self.process = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        stderr=subprocess.DEVNULL, env=env, cwd=cwd)
        self.inbox = queue.Queue()
        self.seen = []
        self.next_id = 0
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        stream = self.process.stdout
        while True:
            length = None
            while True:
                header = stream.readline()
                if not header:
                    return
                header = header.strip()
                if not header:
                    break
                name, _, value = header.partition(b":")
                if name.lower() == b"content-length":
                    length = int(value)
            body = json.loads(stream.read(length))
            self.inbox.put((time.perf_counter(), body))

    def send(self, message):
        data = json.dumps({"jsonrpc": "2.0", **message}).encode()
        self.process.stdin.write(b"Content-Length: %d\r\n\r\n" % len(data) + data)
        self.process.stdin.flush()

    def request(self, method, params):
        self.next_id += 1
        self.send({"id": self.next_id, "method": method, "params": params})
        return self.next_id

    def notify(self, method, params):
        self.send({"method": method, "params": params})

    def wait(self, test, timeout=120):
        """The arrival time and body of the first message `test` accepts (messages
        seen earlier while waiting for something else count too)."""
        deadline = time.perf_counter() + timeout
        for stamp, body in self.seen:
            if test(body):
                self.seen.remove((stamp, body))
                return stamp, body
        while True:
            left = deadline - time.perf_counter()
            if left <= 0:
                raise TimeoutError("the server did not answer in time")
            stamp, body = self.inbox.get(timeout=left)
            if "method" in body and "id" in body:      # a request from the server
                self.send({"id": body["id"], "result": None})
                continue
            if test(body):
                return stamp, body
            if body.get("method") not in ("window/logMessage", "window/showMessage"):
                self.seen.append((stamp, body))

    def response(self, request_id):
        return self.wait(lambda b: b.get("id") == request_id and "method" not in b)

    def diagnostics(self, uri, version):
        return self.wait(lambda b: b.get("method") == "textDocument/publishDiagnostics"
                         and b["params"]["uri"] == uri
                         and b["params"].get("version") == version)

    def close(self):
        try:
            self.response(self.request("shutdown", None))
            self.notify("exit", None)
            self.process.wait(timeout=10)
        except Exception:  # noqa: BLE001 -- a bench: make sure the child goes
            self.process.kill()


def _insert(uri, version, line, character, text):
    return {"textDocument": {"uri": uri, "version": version},
            "contentChanges": [{"range": {"start": {"line": line, "character": character},
                                          "end": {"line": line, "character": character}},
                                "text": text}]}


def _replace(uri, version, line, character, text):
    return {"textDocument": {"uri": uri, "version": version},
            "contentChanges": [{"range": {"start": {"line": line, "character": character},
                                          "end": {"line": line,
                                                  "character": character + len(text)}},
                                "text": text}]}


def measure(label, pythonpath, folder, text, edits, gap):
    env = dict(os.environ, PYTHONPATH=pythonpath, COLC_PATH="")
    env.pop("COLC_PATH")
    client = StdioClient([sys.executable, "-m", "commonlang", "lsp", "--stdio"], env, folder)
    client.response(client.request("initialize", {"processId": os.getpid(), "rootUri": None,
                                                  "capabilities": {}}))
    client.notify("initialized", {})
    path = Path(folder) / "Big.commonlang"
    uri = path.as_uri()
    lines = text.split("\n")
    client.notify("textDocument/didOpen", {"textDocument": {
        "uri": uri, "languageId": "commonlang", "version": 1, "text": text}})
    started = time.perf_counter()
    opened, _ = client.diagnostics(uri, 1)
    open_time = opened - started
    version = 1

    # edit -> diagnostics: a digit of `total -= 100;` in method after method
    targets = [i for i, line in enumerate(lines) if "total -= 100;" in line]
    latencies = []
    for n in range(edits):
        row = targets[(n * 7) % len(targets)]
        col = lines[row].index("100") + 2
        version += 1
        digit = str((n + 1) % 10)
        sent = time.perf_counter()
        client.notify("textDocument/didChange", _replace(uri, version, row, col, digit))
        arrived, _ = client.diagnostics(uri, version)
        latencies.append(arrived - sent)
        time.sleep(0.05)

    # a burst: `counter += 12345678;` typed into a method near the middle
    row = targets[len(targets) // 2]
    indent = len(lines[row]) - len(lines[row].lstrip())
    hover_row = next(i for i in range(row, len(lines)) if "Touching()" in lines[i])
    hover_col = lines[hover_row].index("Touching") + 2
    version += 1
    client.notify("textDocument/didChange", _insert(uri, version, row, 0, " " * indent + "\n"))
    typed = "counter += 12345678;"
    hover_row += 1
    hovers, asked = [], []
    for k, ch in enumerate(typed):
        version += 1
        client.notify("textDocument/didChange", _insert(uri, version, row, indent + k, ch))
        if (k + 1) % 5 == 0:
            # asked in the middle of the typing; the answer is collected afterwards
            asked.append((time.perf_counter(), client.request("textDocument/hover", {
                "textDocument": {"uri": uri},
                "position": {"line": hover_row, "character": hover_col}})))
        if k < len(typed) - 1:
            time.sleep(gap)
    last = time.perf_counter()
    for sent, rid in asked:
        arrived, body = client.response(rid)
        hovers.append((arrived - sent, body.get("result") is not None))
    arrived, _ = client.diagnostics(uri, version)
    settle = arrived - last
    client.close()
    return {"label": label, "open": open_time, "edits": latencies, "hovers": hovers,
            "settle": settle}


def _ms(seconds):
    return f"{seconds * 1000:8.1f}"


def report(results):
    width = max(len(r["label"]) for r in results) + 2
    print(f"{'':{width}}{'open':>9}{'edit→diag':>11}{'(max)':>9}{'hover burst':>13}"
          f"{'(max)':>9}{'hover after':>13}{'settle':>9}   (ms; medians unless max)")
    for r in results:
        burst = [t for t, _ in r["hovers"][:-1]] or [0]
        print(f"{r['label']:{width}}{_ms(r['open'])} {_ms(statistics.median(r['edits']))}  "
              f"{_ms(max(r['edits']))}    {_ms(statistics.median(burst))} {_ms(max(burst))}"
              f"     {_ms(r['hovers'][-1][0])} {_ms(r['settle'])}")
    for r in results:
        answered = sum(1 for _, ok in r["hovers"] if ok)
        print(f"{r['label']}: {answered}/{len(r['hovers'])} hovers had content")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--reference", default="main",
                        help="git revision whose code is measured beside this checkout's")
    parser.add_argument("--lines", type=int, default=2000)
    parser.add_argument("--edits", type=int, default=15)
    parser.add_argument("--gap-ms", type=float, default=50,
                        help="time between two keystrokes of the burst")
    args = parser.parse_args()
    text = script(args.lines)
    print(f"script: {text.count(chr(10))} lines; reference: {args.reference}")
    results = []
    with tempfile.TemporaryDirectory() as work:
        reference = Path(work) / "reference"
        reference.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", args.reference],
                                 check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(reference)], input=archive, check=True)
        folder = Path(work) / "scripts"
        folder.mkdir()
        for label, code in ((f"reference ({args.reference})", reference),
                            ("this checkout", ROOT)):
            results.append(measure(label, str(code), str(folder), text, args.edits,
                                   args.gap_ms / 1000))
    report(results)


if __name__ == "__main__":
    main()
