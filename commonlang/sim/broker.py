"""A virtual MQTT broker in virtual time, for fleet simulations (`colc sim --fleet`).

Every robot (a client, named by the fleet: 'Follower/EV3_1') reaches the broker over
its own link, with a one-way latency, a jitter and a loss rate (LinkSettings, from
the scenario's [network] tables). A packet a robot sends at t reaches the broker at
t + latency; what the broker sends it arrives at + latency. A connection first
takes TCP's handshake, one round trip, before the CONNECT can go: CONNECT reaches
the broker at t + 3 latencies and the CONNACK the robot at t + 4, two round
trips after the attempt, as on a real network (docs/runtime.md). Only publications are
jittered and lost (connect, subscribe and disconnect ride the same TCP stream but
are short and rare; modelling their loss would only model reconnection, which the
robots' own code already handles): each publication, on each of its two hops,
draws whether it is lost and how much longer than the latency it takes, up to the
jitter, so that jittered messages can overtake each other (reordering).

What it keeps is what the robots use (docs/mqtt.md): QoS 0, clean sessions, no
retained messages (no robot kind publishes with the retain flag), `+` and `#`
filters, a publication delivered once to each client with a matching
subscription, the publisher included. A topic or filter MQTT refuses
(messaging/topics.py, the rules `colc check` and `colc bridge` apply) makes the
broker drop the client, as mosquitto does. The robots' own limits (queue length,
payload size, number of topics) are enforced by their own generated code, which the
fleet runs unchanged; the broker adds none.

Randomness comes from one generator per link and direction, seeded from the run's
seed and the client's name, so a run is the same for the same seed whatever order
the robots' processes happen to answer in.

The broker is driven by the fleet's coordinator: it reports what each robot sent,
with the robot's time (connect, subscribe, publish, disconnect), then asks for
everything due at the robots before a time (`advance`).
"""

from __future__ import annotations

import heapq
import random
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

from commonlang.messaging.topics import filter_problem, topic_matches, topic_problem

DEFAULT_LATENCY_MS = 5.0


@dataclass(frozen=True)
class LinkSettings:
    """One robot's link to the broker (each way)."""

    latency_ms: float = DEFAULT_LATENCY_MS
    jitter_ms: float = 0.0
    loss: float = 0.0          # the chance that a publication is lost on one hop


@dataclass(frozen=True)
class Delivery:
    """What reaches a robot at t_ms: 'connack', 'message' or 'disconnect' (the broker
    dropped it, `reason` says why)."""

    t_ms: float
    client: str
    kind: str
    topic: str = ""
    payload: str = ""
    sender: str = ""
    sent_ms: float = 0.0
    reason: str = ""


@dataclass(frozen=True)
class Lost:
    """A publication the network dropped: on its way up from the sender (`to` empty)
    or down to one receiver; t_ms is when it left that hop's start."""

    t_ms: float
    sender: str
    topic: str
    payload: str
    to: str = ""


@dataclass
class _Session:
    connected: bool = False
    filters: list[str] = field(default_factory=list)


class Broker(Protocol):
    """What a fleet run talks to: the VirtualBroker, or real_broker.RealBroker over
    real MQTT with the same surface."""

    lost: list[Lost]

    def connect(self, client: str, t_ms: float) -> None: ...

    def subscribe(self, client: str, topic_filter: str, t_ms: float) -> None: ...

    def unsubscribe(self, client: str, topic_filter: str, t_ms: float) -> None: ...

    def disconnect(self, client: str, t_ms: float) -> None: ...

    def publish(self, client: str, topic: str, payload: str, t_ms: float) -> None: ...

    def min_delay_ms(self) -> float: ...

    def advance(self, until_ms: float) -> list[Delivery]: ...


# makes a fleet run's broker from each robot's link and the run's seed
BrokerFactory = Callable[[dict[str, LinkSettings], int], Broker]


class VirtualBroker:
    """The broker and every robot's link to it."""

    def __init__(self, links: dict, seed: int = 0) -> None:
        self.links = dict(links)                  # client -> LinkSettings
        self.sessions = {name: _Session() for name in self.links}
        self.lost: list[Lost] = []                # in the order they happened
        self._queue: list[tuple[float, int, str, tuple[Any, ...]]] = []   # t_ms, seq, what, args
        self._seq = 0
        self._random = {}
        for name in self.links:
            for way in ("up", "down"):
                # a text seed is hashed the same way in every process (not hash())
                self._random[name, way] = random.Random(f"{seed}/{name}/{way}")

    # ----- what the robots send, at their own time ---------------------------------

    def connect(self, client: str, t_ms: float) -> None:
        # SYN and SYN-ACK first: the CONNECT leaves one round trip after the attempt
        self._push(t_ms + 3 * self.links[client].latency_ms, "connect", client)

    def subscribe(self, client: str, topic_filter: str, t_ms: float) -> None:
        self._push(t_ms + self.links[client].latency_ms, "subscribe", client, topic_filter)

    def unsubscribe(self, client: str, topic_filter: str, t_ms: float) -> None:
        self._push(t_ms + self.links[client].latency_ms, "unsubscribe", client,
                   topic_filter)

    def disconnect(self, client: str, t_ms: float) -> None:
        self._push(t_ms + self.links[client].latency_ms, "disconnect", client)

    def publish(self, client: str, topic: str, payload: str, t_ms: float) -> None:
        delay = self._hop(client, "up")
        if delay is None:
            self.lost.append(Lost(t_ms, client, topic, payload))
            return
        self._push(t_ms + delay, "publish", client, topic, payload, t_ms)

    # ----- time ---------------------------------------------------------------------

    def min_delay_ms(self) -> float:
        """The shortest time from anything a robot sends to anything it causes at a
        robot: a fleet's lockstep may run this long without exchanging traffic."""
        latencies = [link.latency_ms for link in self.links.values()]
        return 2 * min(latencies) if latencies else float("inf")

    def advance(self, until_ms: float) -> list:
        """Everything that reaches a robot before until_ms, in time order (ties in
        the order they were caused), once every robot has reported what it sent
        before until_ms - min_delay_ms()."""
        due = []
        while self._queue and self._queue[0][0] < until_ms:
            t_ms, _, what, args = heapq.heappop(self._queue)
            if what == "deliver":
                due.append(args[0])
            else:
                getattr(self, "_arrive_" + what)(t_ms, *args)
        return due

    # ----- at the broker ------------------------------------------------------------

    def _arrive_connect(self, t_ms, client) -> None:
        session = self.sessions[client]
        session.connected, session.filters = True, []     # a clean session
        self._deliver(t_ms, Delivery(0.0, client, "connack"))

    def _arrive_subscribe(self, t_ms, client, topic_filter) -> None:
        session = self.sessions[client]
        if not session.connected:
            return
        problem = filter_problem(topic_filter)
        if problem:
            self._drop(t_ms, client, f"subscribed to {topic_filter!r}: {problem}")
        elif topic_filter not in session.filters:
            session.filters.append(topic_filter)

    def _arrive_unsubscribe(self, t_ms, client, topic_filter) -> None:
        session = self.sessions[client]
        if topic_filter in session.filters:
            session.filters.remove(topic_filter)

    def _arrive_disconnect(self, t_ms, client) -> None:
        self.sessions[client] = _Session()

    def _arrive_publish(self, t_ms, client, topic, payload, sent_ms) -> None:
        if not self.sessions[client].connected:
            return                        # MQTT: nothing before CONNECT counts
        problem = topic_problem(topic)
        if problem:
            self._drop(t_ms, client, f"published to {topic!r}: {problem}")
            return
        for name, session in self.sessions.items():      # in the fleet's order
            if not (session.connected and
                    any(topic_matches(f, topic) for f in session.filters)):
                continue
            delay = self._hop(name, "down")
            if delay is None:
                self.lost.append(Lost(t_ms, client, topic, payload, name))
                continue
            self._push(t_ms + delay, "deliver",
                       Delivery(t_ms + delay, name, "message", topic, payload, client,
                                sent_ms))

    def _drop(self, t_ms, client, why) -> None:
        self.sessions[client] = _Session()
        self._deliver(t_ms, Delivery(0.0, client, "disconnect", reason=why))

    # ----- links --------------------------------------------------------------------

    def _deliver(self, t_ms, delivery) -> None:
        at = t_ms + self.links[delivery.client].latency_ms
        self._push(at, "deliver", Delivery(at, delivery.client, delivery.kind,
                                           reason=delivery.reason))

    def _hop(self, client, way):
        """The delay of one publication on one hop, or None when it is lost. Both
        draws are made every time, so a change of the loss rate does not change
        which messages are jittered."""
        link, generator = self.links[client], self._random[client, way]
        lost = generator.random() < link.loss
        extra = generator.random() * link.jitter_ms
        return None if lost else link.latency_ms + extra

    def _push(self, t_ms, what, *args) -> None:
        self._seq += 1
        heapq.heappush(self._queue, (t_ms, self._seq, what, args))
