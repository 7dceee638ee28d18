"""The robot runtime's service layer (docs/runtime.md) beside the code before it.

    python bench/bench_runtime.py --today DIR --today-python PYTHON [--robots ev3,uno]
                                  [--quick]

DIR is a checkout of colc from before the service layer and PYTHON the
interpreter of an environment where it is installed, so that its entry points are
its own (e.g. `git worktree add --detach /tmp/today 4c0c445`, `python -m venv
--system-site-packages /tmp/venv-today`, `/tmp/venv-today/bin/pip install
--no-deps -e /tmp/today`): it builds "today's" programs and runs today's `colc
bridge`, this checkout's the new ones, and both run on the same harnesses,
brokers and network, one after the other in the same run:

- loop gap: the longest gap between two motor commands (the EV3's sysfs writes,
  the Uno's servo pulses) of tests/mqtt/fixtures/Runtime.commonlang's ShortSteps
  (a motor command every 20 ms) when the broker host never answers the TCP
  connect (the tests' BlackHole), over 8 s;
- connect time: LongDrive (a 6 s pass) at 30 and 200 ms round trip through the
  tests' latency proxy: how long after its first pass began the EV3 said it was
  connected (or "not in 8 s"), and the TCP connections;
- burst latency: Fresh after 10,000 messages on its topic: from publishing
  "fresh" to its answer (EV3; the Uno behind the real `colc bridge`);
- flash and RAM of the Uno firmware (avr-gcc, the real core) of a few scripts
  (Quiet neither logs nor talks).

Real time, real mosquitto, real python-ev3dev2 (fake sysfs), real simavr.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "tests" / "mqtt"))

from latency_proxy import BlackHole, LatencyProxy  # noqa: E402
from mqtt_broker import Broker  # noqa: E402
from network_robots import CONNECTED, EV3_RUNNER, Process  # noqa: E402
from runtime_checks import Listener  # noqa: E402

SCRIPT = ROOT / "tests" / "mqtt" / "fixtures" / "Runtime.commonlang"
HARNESS_SOURCE = ROOT / "tests" / "mqtt" / "avr_uart_pty.c"
SIZE = re.compile(r"Sketch uses (\d+) bytes.*\n.*Global variables use (\d+) bytes")


class Code:
    """One colc: this checkout's ("new") or an older one's ("today"), each in the
    Python environment it is installed in."""

    def __init__(self, label, python, root):
        self.label, self.python, self.root = label, str(python), str(root)

    def env(self):
        return dict(os.environ, PYTHONPATH=self.root)

    def colc(self, *args, timeout=300):
        return subprocess.run([self.python, "-m", "commonlang", *map(str, args)],
                              capture_output=True, text=True, timeout=timeout, check=False,
                              env=self.env(), cwd=self.root)   # -m looks in the cwd first

    def build(self, script, target, folder, *more):
        done = self.colc("build", SCRIPT, "-o", folder, "--target", f"{script}/{target}",
                         "-D", "MQTT_HOST=127.0.0.1", *more)
        if done.returncode != 0:
            raise RuntimeError(f"{self.label}: colc build failed:\n{done.stderr}")
        return done


def ev3_program(code, script, folder):
    code.build(script, "EV3_1", folder / "out")
    return next((folder / "out").glob(f"*/{script}EV3_1.py"))


def run_ev3(program, folder, port, seconds):
    env = {"COLC_MQTT_HOST": "127.0.0.1", "COLC_MQTT_PORT": str(port)}
    return Process([sys.executable, "-u", EV3_RUNNER, program, folder / "brick", "--real-time",
                    "--seconds", seconds, "--stop-file", folder / "stop",
                    "--writes", folder / "writes.json"], folder, env)


def ev3_motor_times(folder):
    record = json.loads((folder / "writes.json").read_text())
    return record["start"], [t for t, port, attribute, value in record["writes"]
                             if port == "outA" and attribute == "command" and value != "reset"]


def ev3_loop_gap(code, work):
    program = ev3_program(code, "ShortSteps", work)
    hole = BlackHole().start()
    robot = run_ev3(program, work / "run", hole.port, 8)
    robot.process.wait(30)
    robot.stop()
    hole.stop()
    _, times = ev3_motor_times(work / "run")
    return max(b - a for a, b in zip(times, times[1:])) * 1000.0


def ev3_connect(code, work, rtt_ms):
    program = ev3_program(code, "LongDrive", work)
    broker = Broker(_mkdir(work / "broker")).start()
    proxy = LatencyProxy(broker.port, delay_ms=rtt_ms / 2).start()
    robot = run_ev3(program, work / "run", proxy.port, 8)
    seen = robot.wait_for(CONNECTED, seconds=8)
    robot.process.wait(30)
    robot.stop()
    connections = proxy.connections
    proxy.stop()
    broker.stop()
    start, times = ev3_motor_times(work / "run")
    if seen is None:
        return "not in 8 s", connections
    return f"{(seen - start - times[0]) * 1000:.0f} ms", connections


def ev3_burst(code, work, count=10000):
    program = ev3_program(code, "Fresh", work)
    broker = Broker(_mkdir(work / "broker")).start()
    listener = Listener(broker.port, ["rt/out"])
    robot = run_ev3(program, work / "run", broker.port, 120)
    try:
        if robot.wait_for(CONNECTED, seconds=8) is None:
            return "never connected"
        time.sleep(0.5)
        return _burst(listener, count)
    finally:
        robot.stop()
        listener.close()
        broker.stop()


def _burst(listener, count, limit_s=60):
    for number in range(count):
        listener.client.publish("rt/in", "m%d" % number)
    listener.client.publish("rt/in", "fresh")
    sent = time.monotonic()
    try:
        return f"{listener.get(limit_s)[0] - sent:.2f} s"
    except Exception:
        return f"over {limit_s} s"


def _mkdir(path):
    path.mkdir(parents=True, exist_ok=True)
    return path


# ----- the Uno ------------------------------------------------------------------------

def uno_firmware(code, script, folder):
    done = code.build(script, "ShieldBot1", folder / "out", "--compile")
    sizes = SIZE.search(done.stdout + done.stderr)
    elf = next((folder / "out").glob("ArduinoShieldBot/*/*.elf"), None) or \
        next((folder / "out").rglob("*.elf"))
    return elf, (int(sizes.group(1)), int(sizes.group(2))) if sizes else (None, None)


class UnoBoard:
    def __init__(self, harness, elf, folder, run_ms):
        self.pin_log = folder / "pins.log"
        self.process = subprocess.Popen([str(harness), str(elf), str(run_ms),
                                         str(self.pin_log)], stdout=subprocess.PIPE, text=True)
        for line in self.process.stdout:
            if line.startswith("pty "):
                self.pty = line.split()[1]
                break

    def now_us(self):
        lines = self.pin_log.read_text().splitlines()
        return int(lines[-1].split()[0]) if lines else 0

    def pulse_starts(self):
        return [int(t) for t, p, level in (line.split() for line in
                                           self.pin_log.read_text().splitlines())
                if p == "13" and level == "1"]

    def stop(self):
        self.process.kill()
        self.process.wait()


def bridge(code, pty, url, seconds):
    return subprocess.Popen([code.python, "-m", "commonlang", "bridge", "--port", pty,
                             "--broker", url, "--duration", f"{seconds}s"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=code.env(), cwd=code.root)


def wait_board(board, us, seconds=40):
    deadline = time.monotonic() + seconds
    while board.now_us() < us and time.monotonic() < deadline:
        time.sleep(0.02)


def uno_loop_gap(code, work, harness):
    elf, _ = uno_firmware(code, "ShortSteps", work)
    hole = BlackHole().start()
    board = UnoBoard(harness, elf, _mkdir(work / "run"), 9000)
    relay = bridge(code, board.pty, f"mqtt://127.0.0.1:{hole.port}", 10)
    wait_board(board, 8_000_000)
    relay.terminate()
    relay.communicate(timeout=10)
    board.stop()
    hole.stop()
    starts = board.pulse_starts()
    return max(b - a for a, b in zip(starts, starts[1:])) / 1000.0


def uno_burst(code, work, harness, count=10000):
    elf, _ = uno_firmware(code, "Fresh", work)
    broker = Broker(_mkdir(work / "broker")).start()
    board = UnoBoard(harness, elf, _mkdir(work / "run"), 90000)
    relay = bridge(code, board.pty, f"mqtt://127.0.0.1:{broker.port}", 90)
    listener = Listener(broker.port, ["rt/out"])
    try:
        wait_board(board, 2_000_000)
        before = board.now_us()
        wall = _burst(listener, count)
        # simavr on a loaded machine runs slower than the wall: the board's own time
        return f"{wall} ({(board.now_us() - before) / 1e6:.2f} s board)"
    finally:
        listener.close()
        relay.terminate()
        relay.communicate(timeout=10)
        board.stop()
        broker.stop()


def build_harness(folder):
    exe = folder / "avr_uart_pty"
    subprocess.run(["gcc", "-O2", "-o", str(exe), str(HARNESS_SOURCE), "-I/usr/include/simavr",
                    "-lsimavr", "-lm"], check=True)
    return exe


# ----- the report ----------------------------------------------------------------------

def side_by_side(title, rows):
    print(f"\n{title}")
    width = max(len(r[0]) for r in rows) + 2
    print(f"  {'':<{width}}{'today':>26}{'new':>26}")
    for name, today, new in rows:
        print(f"  {name:<{width}}{today:>26}{new:>26}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--today", required=True, metavar="DIR",
                        help="a checkout of colc from before the change")
    parser.add_argument("--today-python", default=sys.executable, metavar="PYTHON",
                        help="the Python of an environment where DIR is installed")
    parser.add_argument("--robots", default="ev3,uno")
    parser.add_argument("--quick", action="store_true", help="1,000 messages, not 10,000")
    args = parser.parse_args()
    robots = args.robots.split(",")
    codes = [Code("today", args.today_python, args.today), Code("new", sys.executable, ROOT)]
    count = 1000 if args.quick else 10000
    with tempfile.TemporaryDirectory(prefix="colc-bench-runtime-") as tmp:
        work = Path(tmp)
        harness = build_harness(work) if "uno" in robots else None

        def each(name, measure, *more):
            results = []
            for code in codes:
                folder = _mkdir(work / f"{name}-{code.label}")
                results.append(measure(code, folder, *more))
            return results

        sizes = []
        if "uno" in robots:
            for script in ("Quiet", "ShortSteps", "LongDrive", "Fresh"):
                today, new = (uno_firmware(code, script, _mkdir(work / f"size-{script}-{code.label}"))[1]
                              for code in codes)
                sizes.append((f"{script} flash", f"{today[0]} B", f"{new[0]} B"))
                sizes.append((f"{script} RAM", f"{today[1]} B", f"{new[1]} B"))
            side_by_side("Uno firmware (ShieldBot1, avr-gcc, the real core)", sizes)
        if "ev3" in robots:
            gaps = each("ev3-gap", ev3_loop_gap)
            side_by_side("EV3: longest gap between motor commands, broker host silent (8 s)",
                         [("ShortSteps", *(f"{g:.0f} ms" for g in gaps))])
            rows = []
            for rtt in (30, 200):
                results = each(f"ev3-connect-{rtt}", ev3_connect, rtt)
                rows.append((f"LongDrive at {rtt} ms RTT: connected",
                             *(r[0] for r in results)))
                rows.append(("  TCP connections", *(str(r[1]) for r in results)))
            side_by_side("EV3: connect time after the first 6 s pass began", rows)
            bursts = each("ev3-burst", ev3_burst, count)
            side_by_side(f"EV3: a fresh message after {count} queued, answered after",
                         [("Fresh", *bursts)])
        if "uno" in robots:
            gaps = each("uno-gap", uno_loop_gap, harness)
            side_by_side("Uno behind colc bridge: longest gap between servo pulses, broker "
                         "host silent (8 s)", [("ShortSteps", *(f"{g:.0f} ms" for g in gaps))])
            bursts = each("uno-burst", uno_burst, harness, count)
            side_by_side(f"Uno behind colc bridge: a fresh message after {count} queued, "
                         "answered after", [("Fresh", *bursts)])


if __name__ == "__main__":
    main()
