"""A TCP proxy on loopback that adds latency between robots and their broker, and
can cut connections at random: the classroom Wi-Fi of the messaging fault tests.

`LatencyProxy(target_port)` listens on a free 127.0.0.1 port and forwards every
connection it accepts to 127.0.0.1:target_port. Each byte waits `delay_ms` (one
way, so the round trip is twice that) before it is passed on, in order, in both
directions; `delay_ms` may be changed while it runs. With `cut_after=(low, high)`
each connection is cut (both sides closed at once, as when a Wi-Fi link drops and
the access point resets it) after a lifetime drawn uniformly from that range in
seconds by a `random.Random(seed)`, so a run can be repeated exactly; with
`cut_limit=n` only the first n connections are cut. `cut_all()` cuts every open
connection now.

It counts what a test asks about: `connections` (TCP connections accepted since
the last `reset()`), `open` (currently open), `cuts`, and `cuts_pending` (open
connections that are still to be cut). When the broker is down
it accepts and then closes the connection at once (the client sees the end of
the stream, not a refusal).

The asyncio loop runs in a thread of its own, so a test (or an EV3 program
loaded into the test's process) can use it synchronously. Also a command:
`python tests/mqtt/latency_proxy.py --to 1883 --rtt-ms 30` (used by bench/).

`BlackHole()` is the other fault: a port whose TCP connects are never answered.
"""

from __future__ import annotations

import argparse
import asyncio
import random
import threading
import time


class LatencyProxy:
    def __init__(self, target_port: int, delay_ms: float = 0.0, cut_after=None, seed: int = 0,
                 target_host: str = "127.0.0.1", port: int = 0, cut_limit=None):
        self.target = (target_host, target_port)
        self.delay_ms = delay_ms
        self.cut_after = cut_after
        self.cut_limit = cut_limit
        self.rng = random.Random(seed)
        self.requested_port = port
        self.port = None
        self.connections = 0
        self.cuts = 0
        self.accepted_at = []          # time.monotonic() of each accepted connection
        self._pairs = set()            # (client writer, broker writer) of open connections
        self._doomed = set()           # the open ones with a cut to come
        self._loop = None
        self._server = None
        self._thread = None

    # ----- control, from any thread ---------------------------------------------------

    def start(self):
        """Start listening; returns self once the port is open."""
        ready = threading.Event()
        failure = []

        def run():
            self._loop = asyncio.new_event_loop()
            try:
                self._server = self._loop.run_until_complete(asyncio.start_server(
                    self._accept, "127.0.0.1", self.requested_port))
                self.port = self._server.sockets[0].getsockname()[1]
            except OSError as exc:
                failure.append(exc)
                ready.set()
                return
            ready.set()
            self._loop.run_forever()
            self._loop.close()

        self._thread = threading.Thread(target=run, name="latency-proxy", daemon=True)
        self._thread.start()
        ready.wait(5)
        if failure:
            raise failure[0]
        return self

    def stop(self):
        """Cut every connection and stop listening."""
        if self._loop is None or not self._loop.is_running():
            return

        async def shutdown():
            self._server.close()
            for pair in list(self._pairs):
                self._close(pair)
            tasks = [t for t in asyncio.all_tasks() if t is not asyncio.current_task()]
            for task in tasks:
                task.cancel()
            await asyncio.gather(*tasks, return_exceptions=True)
            await self._server.wait_closed()
            self._loop.stop()

        asyncio.run_coroutine_threadsafe(shutdown(), self._loop)
        self._thread.join(30)     # a proxy that saw thousands of connections takes a while

    def cut_all(self):
        """Cut every open connection now (both sides closed)."""
        done = threading.Event()

        def cut():
            for pair in list(self._pairs):
                self.cuts += 1
                self._close(pair)
            done.set()

        self._loop.call_soon_threadsafe(cut)
        done.wait(5)

    def reset(self):
        """Start counting connections and cuts from zero."""
        self.connections = 0
        self.cuts = 0
        self.accepted_at = []

    @property
    def open(self) -> int:
        return len(self._pairs)

    @property
    def cuts_pending(self) -> int:
        return len(self._doomed)

    # ----- inside the loop ----------------------------------------------------------

    async def _accept(self, client_reader, client_writer):
        try:
            await self._forward(client_reader, client_writer)
        except asyncio.CancelledError:
            pass         # the proxy stops; returning keeps asyncio from logging it

    async def _forward(self, client_reader, client_writer):
        self.connections += 1
        self.accepted_at.append(time.monotonic())
        try:
            broker_reader, broker_writer = await asyncio.open_connection(*self.target)
        except OSError:
            client_writer.close()
            return
        pair = (client_writer, broker_writer)
        self._pairs.add(pair)
        tasks = [asyncio.ensure_future(self._pump(client_reader, broker_writer, pair)),
                 asyncio.ensure_future(self._pump(broker_reader, client_writer, pair))]
        if self.cut_after is not None and (self.cut_limit is None
                                           or self.connections <= self.cut_limit):
            lifetime = self.rng.uniform(*self.cut_after)
            self._doomed.add(pair)
            tasks.append(asyncio.ensure_future(self._cut_later(pair, lifetime)))
        try:
            await asyncio.wait(tasks[:2])
        finally:
            for task in tasks[2:]:
                task.cancel()
            self._close(pair)

    async def _pump(self, reader, writer, pair):
        """Copy one direction, each chunk delivered delay_ms after it was read."""
        queue = asyncio.Queue()

        async def deliver():
            while True:
                due, data = await queue.get()
                wait = due - self._loop.time()
                if wait > 0:
                    await asyncio.sleep(wait)
                if data is None:
                    return
                writer.write(data)
                await writer.drain()

        delivery = asyncio.ensure_future(deliver())
        try:
            while True:
                data = await reader.read(65536)
                queue.put_nowait((self._loop.time() + self.delay_ms / 1000.0, data or None))
                if not data:
                    break
            await delivery       # everything read is delivered, then the stream ends
        except (OSError, asyncio.CancelledError):
            pass
        finally:
            delivery.cancel()
            self._close(pair)

    async def _cut_later(self, pair, lifetime):
        await asyncio.sleep(lifetime)
        if pair in self._pairs:
            self.cuts += 1
            self._close(pair)

    def _close(self, pair):
        if pair not in self._pairs:
            return
        self._pairs.discard(pair)
        self._doomed.discard(pair)
        for writer in pair:
            try:
                writer.transport.abort()
            except Exception:
                pass


class BlackHole:
    """A loopback port whose TCP connects are never answered: the switched-off or
    firewalled broker host. It listens with the smallest backlog and fills that
    backlog with connections of its own that it never accepts; with the accept
    queue full the kernel drops every further SYN, so a client's connect hangs
    exactly as it does towards a silent host (no refusal, no reset)."""

    def __init__(self):
        self._listener = None
        self._fillers = []
        self.port = None

    def start(self):
        import socket

        self._listener = socket.socket()
        self._listener.bind(("127.0.0.1", 0))
        self._listener.listen(0)
        self.port = self._listener.getsockname()[1]
        for _ in range(3):
            filler = socket.socket()
            filler.setblocking(False)
            filler.connect_ex(("127.0.0.1", self.port))
            self._fillers.append(filler)
        # the first filler's handshake completing fills the accept queue (a backlog
        # of 0 holds one connection); the others wait on SYNs the kernel drops
        import select

        select.select([], self._fillers, [], 2.0)
        return self

    def answers(self, seconds=0.5) -> bool:
        """Whether a connect to it completes within seconds (it must not)."""
        import socket

        with socket.socket() as probe:
            probe.settimeout(seconds)
            try:
                probe.connect(("127.0.0.1", self.port))
            except OSError:
                return False
            return True

    def stop(self):
        for sock in self._fillers + [self._listener]:
            if sock is not None:
                sock.close()


def main():
    parser = argparse.ArgumentParser(description="TCP latency proxy on 127.0.0.1")
    parser.add_argument("--to", type=int, required=True, help="the broker's port on 127.0.0.1")
    parser.add_argument("--port", type=int, default=0, help="port to listen on (0: a free one)")
    parser.add_argument("--rtt-ms", type=float, default=0.0, help="round trip added, ms")
    parser.add_argument("--cut", type=float, nargs=2, metavar=("LOW_S", "HIGH_S"),
                        help="cut each connection after a random lifetime in this range")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    proxy = LatencyProxy(args.to, args.rtt_ms / 2, args.cut, args.seed, port=args.port).start()
    print(f"listening on 127.0.0.1:{proxy.port} -> 127.0.0.1:{args.to}, "
          f"{args.rtt_ms:g} ms round trip", flush=True)
    try:
        while True:
            time.sleep(1)
    except KeyboardInterrupt:
        proxy.stop()


if __name__ == "__main__":
    main()
