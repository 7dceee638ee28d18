"""Benchmark of `colc sim --fleet --broker`: the same fleet on the virtual broker and
on a real mosquitto, side by side.

    python bench/bench_fleet_real_broker.py [--seconds 10]

The fleet is examples/Messages.commonlang under examples/scenarios/fleet.toml (the
coordinator pressed at 2.5 s; an EV3 and a Shield-Bot follower), stretched to
--seconds. On the virtual broker the run goes as fast as the machine allows; on a
real broker (a mosquitto this script starts on a free loopback port) it is paced
to the wall clock. Figures per run: wall seconds, simulated seconds per wall
second, how far the simulation fell behind the wall clock at worst (the pacing's
cost: it should stay within a few lockstep steps, 10 ms each), and the messages
sent and received by every robot: the two brokers should carry the same
conversation. The exit status is 1 when the real-broker run fell behind by more
than a second or carried no message.
"""

from __future__ import annotations

import argparse
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from commonlang.messaging.bridge import BrokerAddress  # noqa: E402
from commonlang.sim.fleet import plan_fleet, run_fleet  # noqa: E402
from commonlang.sim.real_broker import RealNetwork  # noqa: E402

MESSAGES = ROOT / "examples" / "Messages.commonlang"
SCENARIO = ROOT / "examples" / "scenarios" / "fleet.toml"


def start_mosquitto(folder: Path):
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    conf = folder / "mosquitto.conf"
    conf.write_text(f"listener {port} 127.0.0.1\nallow_anonymous true\npersistence false\n")
    exe = shutil.which("mosquitto") or "/usr/sbin/mosquitto"
    process = subprocess.Popen([exe, "-c", str(conf)], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    for _ in range(200):
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.2):
                return process, port
        except OSError:
            time.sleep(0.05)
    process.kill()
    raise SystemExit("mosquitto did not start")


def counts(fleet) -> dict:
    return {name: (sum(e.source == "send" for e in run.events),
                   sum(e.source == "receive" for e in run.events))
            for name, run in zip(fleet.names, fleet.runs)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    args = parser.parse_args()
    duration_ms = args.seconds * 1000
    rows = []
    plan = plan_fleet(MESSAGES, SCENARIO, None, duration_ms)
    started = time.perf_counter()
    virtual = run_fleet(plan)
    rows.append(("virtual broker", time.perf_counter() - started, None, counts(virtual)))
    with tempfile.TemporaryDirectory(prefix="colc-bench-") as folder:
        process, port = start_mosquitto(Path(folder))
        try:
            network = RealNetwork(BrokerAddress("127.0.0.1", port))
            plan = plan_fleet(MESSAGES, SCENARIO, None, duration_ms)
            started = time.perf_counter()
            try:
                real = run_fleet(plan, network=network)
            finally:
                network.close()
            rows.append((f"mosquitto :{port}", time.perf_counter() - started,
                         network.broker.lag_ms, counts(real)))
        finally:
            process.terminate()
            process.wait()
    print(f"examples/Messages.commonlang, 3 robots, {args.seconds:g} s simulated")
    print(f"{'broker':<18} {'wall s':>7} {'sim/wall':>9} {'behind':>8}  sent/received per robot")
    for name, wall, lag, per_robot in rows:
        shown = ", ".join(f"{robot} {s}/{r}" for robot, (s, r) in per_robot.items())
        behind = "-" if lag is None else f"{lag:.0f} ms"
        print(f"{name:<18} {wall:7.2f} {args.seconds / wall:8.2f}x {behind:>8}  {shown}")
    lag, carried = rows[1][2], sum(s for s, _ in rows[1][3].values())
    return 0 if lag <= 1000 and carried else 1


if __name__ == "__main__":
    sys.exit(main())
