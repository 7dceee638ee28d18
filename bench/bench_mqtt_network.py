"""Soak runs of the messaging runtimes on a slow, lossy network, side by side.

    python bench/bench_mqtt_network.py [--hold 30] [--login-window 60] [--soak 60]
                                       [--runtimes ev3,bridge,esp] [--paho1 PATH]

The runtimes and the network are those of tests/mqtt/test_network_faults.py (the
EV3 program on python-ev3dev2 with a fake sysfs, the broker side of `colc
bridge`, the WiFi Shield-Bot's sketch on the host stand-in; latency_proxy.py in
front of a real mosquitto), run longer. The runtimes run at the same time, each
through its own proxy to its own brokers. Figures per runtime:

- connect time (first attempt to CONNACK) at 0, 5, 30 and 200 ms round trip, and
  the TCP connections the proxy saw while the runtime stayed --hold seconds;
- connection attempts in --login-window seconds with a wrong password;
- a burst of 1000: published before the connection (kept and sent), sent to it
  faster than it takes them (kept in its queue; on the robots the command asking
  for the count takes one place of it), published while connected;
- --soak seconds with connections cut at random (seeded): cuts, connections,
  and whether it answered at the end.

Goals (docs/mqtt.md, issue 10): connected within 2 s at 30 and 200 ms with one
TCP connection that stays; at most 6 attempts a minute with a wrong login;
one connection per cut. The exit status is 1 when a runtime misses one.
--paho1 PATH runs the EV3 program with the paho-mqtt 1.x found in PATH (as on
the brick: `pip install --target PATH paho-mqtt==1.6.1`).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "mqtt"))

from latency_proxy import LatencyProxy  # noqa: E402
from mqtt_broker import Broker  # noqa: E402
from network_robots import CONNECTED, Fleet, runtimes  # noqa: E402

RTTS = (0, 5, 30, 200)


def each(names, work):
    """Run work(name) for every runtime at once; {name: result}."""
    results, threads = {}, []
    for name in names:
        def run(name=name):
            try:
                results[name] = work(name)
            except Exception as exc:  # a runtime that fails shows as its figure
                results[name] = exc
        threads.append(threading.Thread(target=run))
        threads[-1].start()
    for thread in threads:
        thread.join()
    return results


def latency(runtime, broker, fleet, folder, rtt, hold):
    proxy = LatencyProxy(broker.port, rtt / 2, port=runtime.proxy_port).start()
    robot = runtime.start(proxy.port, folder)
    try:
        at = robot.wait_for(CONNECTED, seconds=15)
        connect_ms = None if at is None else (at - proxy.accepted_at[0]) * 1000
        time.sleep(hold)
        works = robot.probe(fleet)
        return {"connect_ms": connect_ms, "connections": proxy.connections, "works": works}
    finally:
        robot.stop()
        proxy.stop()


def login(runtime, broker, folder, window):
    proxy = LatencyProxy(broker.port, 15, port=runtime.proxy_port).start()
    robot = runtime.start(proxy.port, folder, username="robot", password="wrong")
    try:
        deadline = time.monotonic() + 20
        while not proxy.accepted_at and time.monotonic() < deadline:
            time.sleep(0.01)
        if not proxy.accepted_at:
            return None
        time.sleep(max(0.0, proxy.accepted_at[0] + window - time.monotonic()))
        return sum(t < proxy.accepted_at[0] + window for t in proxy.accepted_at)
    finally:
        robot.stop()
        proxy.stop()


def burst(runtime, broker, folder):
    fleet = Fleet(broker.port)
    proxy = LatencyProxy(broker.port, 15, port=runtime.proxy_port).start()
    options = {}
    if runtime.name == "bridge":
        options["kept"] = [("probe/hello", f"h{n}") for n in range(1, 1001)]
    robot = runtime.start(proxy.port, folder, **options)
    try:
        robot.wait_for(CONNECTED, seconds=15)
        robot.probe(fleet)
        time.sleep(0.3)
        figures = {"offline": len(fleet.received("probe/hello"))}
        for n in range(1, 1001):
            fleet.client.publish("probe/burst", f"b{n}")
        if runtime.name == "bridge":
            deadline = time.monotonic() + 10
            while ("probe/burst", "b1000") not in list(robot.bridge.inbox) \
                    and time.monotonic() < deadline:
                time.sleep(0.01)
            figures["queue"] = sum(t == "probe/burst" for t, _ in list(robot.bridge.inbox))
            figures["online"] = None      # the board's serial line sets that pace
        else:
            fleet.publish("probe/cmd", "Report")
            report = fleet.wait_for("probe/status", lambda p: p.startswith("kept")) or "kept ?"
            figures["queue"] = report.split()[1]
            fleet.publish("probe/cmd", "Burst")
            deadline = time.monotonic() + 20
            while len(fleet.received("probe/out")) < 1000 and time.monotonic() < deadline:
                time.sleep(0.02)
            figures["online"] = len(fleet.received("probe/out"))
        return figures
    finally:
        robot.stop()
        proxy.stop()
        fleet.close()


def soak(runtime, broker, folder, seconds, seed):
    fleet = Fleet(broker.port)
    proxy = LatencyProxy(broker.port, 15, cut_after=(2.0, 12.0), seed=seed,
                         port=runtime.proxy_port).start()
    robot = runtime.start(proxy.port, folder)
    try:
        time.sleep(seconds)
        proxy.cut_after = None            # new connections stay; the last cuts still come
        deadline = time.monotonic() + 15
        while proxy.cuts_pending and time.monotonic() < deadline:
            time.sleep(0.05)
        robot.wait_for(CONNECTED, proxy.cuts + 1, seconds=40)
        works = robot.probe(fleet)
        return {"cuts": proxy.cuts, "connections": proxy.connections, "works": works}
    finally:
        robot.stop()
        proxy.stop()
        fleet.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hold", type=float, default=30.0,
                        help="seconds to stay connected at each latency (30)")
    parser.add_argument("--login-window", type=float, default=60.0,
                        help="seconds of attempts with a wrong password (60)")
    parser.add_argument("--soak", type=float, default=60.0,
                        help="seconds with connections cut at random (60)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--runtimes", default="ev3,bridge,esp")
    parser.add_argument("--paho1", metavar="PATH", help="run the EV3 program on this paho 1.x")
    args = parser.parse_args()
    names = args.runtimes.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        every = runtimes(folder / "runtimes", args.paho1)
        every = {name: every[name] for name in names}
        brokers, locked, fleets = {}, {}, {}
        for name in names:
            (folder / f"{name}-open").mkdir()
            (folder / f"{name}-locked").mkdir()
            brokers[name] = Broker(folder / f"{name}-open").start()
            locked[name] = Broker(folder / f"{name}-locked",
                                  users={"robot": "the-right-one"}).start()
            fleets[name] = Fleet(brokers[name].port)
        rows = {}
        try:
            for name, runtime in every.items():      # build first: builds are not figures
                if name == "esp":
                    runtime.program(runtime.proxy_port)
                    runtime.program(runtime.proxy_port, "robot", "wrong")
            for rtt in RTTS:
                print(f"... {rtt} ms round trip, {args.hold:g} s", file=sys.stderr)
                rows[rtt] = each(names, lambda n, rtt=rtt: latency(
                    every[n], brokers[n], fleets[n], folder / f"{n}-rtt{rtt}", rtt, args.hold))
            print(f"... wrong password, {args.login_window:g} s", file=sys.stderr)
            logins = each(names, lambda n: login(every[n], locked[n], folder / f"{n}-login",
                                                 args.login_window))
            print("... bursts", file=sys.stderr)
            bursts = each(names, lambda n: burst(every[n], brokers[n], folder / f"{n}-burst"))
            print(f"... random cuts, {args.soak:g} s", file=sys.stderr)
            soaks = each(names, lambda n: soak(every[n], brokers[n], folder / f"{n}-soak",
                                               args.soak, args.seed))
        finally:
            for name in names:
                fleets[name].close()
                brokers[name].stop()
                locked[name].stop()
    return report(names, every, rows, logins, bursts, soaks, args)


def report(names, every, rows, logins, bursts, soaks, args):
    """Print the table; 1 when a goal is missed."""
    missed = []

    def cell(name, value):
        return f"{value}" if not isinstance(value, Exception) else f"error: {value}"[:14]

    table = [("", *names)]
    for rtt in RTTS:
        line = [f"connect at {rtt} ms RTT (ms)"]
        hold = [f"  TCP connections in {args.hold:g} s"]
        for name in names:
            r = rows[rtt][name]
            if isinstance(r, Exception) or r["connect_ms"] is None:
                line.append(cell(name, r if isinstance(r, Exception) else "never"))
                hold.append("-")
                missed.append(f"{name}: no connection at {rtt} ms")
                continue
            line.append(f"{r['connect_ms']:.0f}")
            hold.append(f"{r['connections']}" + ("" if r["works"] else " (not answering)"))
            if rtt >= 30 and r["connect_ms"] > 2000:
                missed.append(f"{name}: {r['connect_ms']:.0f} ms to connect at {rtt} ms")
            if r["connections"] != 1 or not r["works"]:
                missed.append(f"{name}: {r['connections']} connections at {rtt} ms")
        table += [tuple(line), tuple(hold)]
    line = [f"attempts in {args.login_window:g} s, wrong login"]
    bound = 6 if args.login_window <= 60 else None
    for name in names:
        line.append(cell(name, logins[name]))
        if bound and not isinstance(logins[name], Exception) and (logins[name] or 99) > bound:
            missed.append(f"{name}: {logins[name]} attempts in {args.login_window:g} s")
    table.append(tuple(line))
    for key, title in (("offline", "kept of 1000 published offline"),
                       ("queue", "kept of 1000 sent to it (queue)"),
                       ("online", "arrived of 1000 published online")):
        line = [title]
        for name in names:
            b = bursts[name]
            line.append(cell(name, b) if isinstance(b, Exception)
                        else "-" if b[key] is None else f"{b[key]}")
        table.append(tuple(line))
    line = [f"cuts / connections in {args.soak:g} s"]
    for name in names:
        s = soaks[name]
        if isinstance(s, Exception):
            line.append(cell(name, s))
            continue
        line.append(f"{s['cuts']} / {s['connections']}" + ("" if s["works"] else " (dead)"))
        if s["connections"] != s["cuts"] + 1 or not s["works"]:
            missed.append(f"{name}: {s['connections']} connections for {s['cuts']} cuts")
    table.append(tuple(line))
    widths = [max(len(str(row[i])) for row in table) for i in range(len(table[0]))]
    for row in table:
        print("  ".join(str(c).ljust(w) if i == 0 else str(c).rjust(w)
                        for i, (c, w) in enumerate(zip(row, widths))))
    for problem in missed:
        print(f"missed: {problem}")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
