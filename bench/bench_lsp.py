"""Language server responsiveness on big scripts, this code beside a reference.

    python bench/bench_lsp.py [--reference REV] [--lines 2000 10000] [--edits 10]
                              [--gap-ms 50]

Drives `python -m commonlang lsp` over stdio with a small LSP client of its own (the
Content-Length framing of the protocol, nothing else), for each size twice in the
same run: with this checkout's code, and with the code of git revision REV (default
`main`, extracted with `git archive` into a temporary folder and put first on
PYTHONPATH).

Figures, per server and size (a generated script like bench_compiler's):
- *edit -> diagnostics*: one character changed inside a method (an incremental
  didChange, as editors send them), then the time until the diagnostics of that
  version are published; --edits times, waiting for each. Median and max.
- *hover during a burst*: 20 keystrokes typed --gap-ms apart (a statement typed
  character by character, so most versions do not parse), a hover sent after every
  fifth one without waiting for its answer; the time each takes to be answered.
- *hover after 20 edits*, *completion after 20 edits*: the request sent right after
  the last keystroke of such a burst; the time to its answer.
- *settle*: from the last keystroke to the diagnostics of the last version.

Issue 26's targets: edit -> diagnostics <= 100 ms at 2k lines; hover and completion
after a burst of 20 edits <= 150 ms at 2k and <= 300 ms at 10k.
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


def _type(client, uri, version, row, col, typed, gap, every=None, where=None):
    """Type `typed` at (row, col) one character per didChange, `gap` apart; with
    `every`, a hover at `where` after each `every`-th keystroke (answers collected
    later). Returns (version, [(sent, request id)], time of the last keystroke)."""
    asked = []
    for k, ch in enumerate(typed):
        version += 1
        client.notify("textDocument/didChange", _insert(uri, version, row, col + k, ch))
        if every and (k + 1) % every == 0 and k < len(typed) - 1:
            asked.append((time.perf_counter(), client.request("textDocument/hover", {
                "textDocument": {"uri": uri},
                "position": {"line": where[0], "character": where[1]}})))
        if k < len(typed) - 1:
            time.sleep(gap)
    return version, asked, time.perf_counter()


def _answer(client, request):
    """(seconds from sending to the answer, its result) of an (sent, id) pair."""
    sent, rid = request
    arrived, body = client.response(rid)
    return arrived - sent, body.get("result")


def measure(label, pythonpath, folder, text, edits, gap):
    env = dict(os.environ, PYTHONPATH=pythonpath)
    env.pop("COLC_PATH", None)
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
        sent = time.perf_counter()
        client.notify("textDocument/didChange", _replace(uri, version, row, col,
                                                         str((n + 1) % 10)))
        arrived, _ = client.diagnostics(uri, version)
        latencies.append(arrived - sent)
        time.sleep(0.05)

    # a burst of 20 keystrokes into a method near the middle, hovers during it and
    # one right after it
    row = targets[len(targets) // 2]
    indent = len(lines[row]) - len(lines[row].lstrip())
    hover_row = next(i for i in range(row, len(lines)) if "Touching()" in lines[i]) + 2
    hover_col = lines[hover_row - 2].index("Touching") + 2
    version += 1
    client.notify("textDocument/didChange",
                  _insert(uri, version, row, 0, (" " * indent + "\n") * 2))
    version, asked, last = _type(client, uri, version, row, indent, "counter += 12345678;",
                                 gap, every=5, where=(hover_row, hover_col))
    after = (time.perf_counter(), client.request("textDocument/hover", {
        "textDocument": {"uri": uri}, "position": {"line": hover_row,
                                                   "character": hover_col}}))
    during = [_answer(client, request) for request in asked]
    hover_after = _answer(client, after)
    arrived, _ = client.diagnostics(uri, version)
    settle = arrived - last

    # another burst on the next line, and completion at its end
    typed = "MoveForward(total + "
    version, _, last = _type(client, uri, version, row + 1, indent, typed, gap)
    after = (time.perf_counter(), client.request("textDocument/completion", {
        "textDocument": {"uri": uri},
        "position": {"line": row + 1, "character": indent + len(typed)}}))
    completion_after = _answer(client, after)
    client.diagnostics(uri, version)
    client.close()
    return {"label": label, "open": open_time, "edits": latencies, "during": during,
            "hover": hover_after, "completion": completion_after, "settle": settle}


def _ms(seconds):
    return f"{seconds * 1000:8.0f}"


def _items(result):
    if isinstance(result, dict):
        result = result.get("items")
    return len(result or [])


def report(lines, results):
    width = max(len(r["label"]) for r in results) + 2
    print(f"\n{lines} lines{'':{width - len(str(lines)) - 6}}{'open':>9}{'edit→diag':>11}"
          f"{'(max)':>9}{'hover in burst':>16}{'(max)':>9}{'hover after':>13}"
          f"{'compl. after':>14}{'settle':>9}   (ms; medians unless max)")
    for r in results:
        during = [t for t, _ in r["during"]] or [0]
        print(f"{r['label']:{width}}{_ms(r['open'])} {_ms(statistics.median(r['edits']))}  "
              f"{_ms(max(r['edits']))}       {_ms(statistics.median(during))} "
              f"{_ms(max(during))}     {_ms(r['hover'][0])}      {_ms(r['completion'][0])} "
              f"{_ms(r['settle'])}")
    for r in results:
        answered = sum(1 for _, result in r["during"] + [r["hover"]] if result)
        print(f"  {r['label']}: {answered}/{len(r['during']) + 1} hovers had content, "
              f"completion after the burst: {_items(r['completion'][1])} items")
    target = 150 if lines < 5000 else 300
    print(f"  issue 26: edit→diag <= 100 ms at 2k; hover and completion after 20 edits "
          f"<= {target} ms at this size")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--reference", default="main",
                        help="git revision whose code is measured beside this checkout's")
    parser.add_argument("--lines", type=int, nargs="+", default=[2000, 10000])
    parser.add_argument("--edits", type=int, default=10)
    parser.add_argument("--gap-ms", type=float, default=50,
                        help="time between two keystrokes of a burst")
    args = parser.parse_args()
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", args.reference],
                            check=True, capture_output=True, text=True).stdout.strip()
    print(f"reference: {args.reference} ({commit}); this checkout: {ROOT}")
    with tempfile.TemporaryDirectory() as work:
        reference = Path(work) / "reference"
        reference.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", args.reference],
                                 check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(reference)], input=archive, check=True)
        folder = Path(work) / "scripts"
        folder.mkdir()
        for size in args.lines:
            text = script(size)
            results = [measure(label, str(code), str(folder), text, args.edits,
                               args.gap_ms / 1000)
                       for label, code in ((f"reference ({commit})", reference),
                                           ("this checkout", ROOT))]
            report(text.count("\n"), results)


if __name__ == "__main__":
    main()
