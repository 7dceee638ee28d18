"""`colc sim --fleet --broker URL`: the simulated robots on a real MQTT broker, so
that simulated and real robots (or any MQTT client) can play together.

The fleet's coordinator (fleet.py) talks to its broker through five calls and
`advance`; this module answers them with one real paho-mqtt connection per
simulated robot instead of the virtual broker (broker.py):

    connect, subscribe, unsubscribe, publish, disconnect
                  the robot's packet, sent on its own connection at once
    advance(until_ms)
                  waits until the wall clock has caught up with the robots'
                  virtual time, then hands over what the broker sent each
                  connection since the last call (its CONNACK, messages, a drop)

A real broker lives in real time, so the simulation is paced to it: virtual time
runs at most as fast as the wall clock (each lockstep step of STEP_MS is one step
of wall time), and what arrives during a step reaches the robot at the start of
the next. A run is therefore no longer deterministic (the network and the other
clients decide), and the scenario's [network] latency, jitter and loss are not
applied: the real network has its own. A robot that publishes does so at most one
step (STEP_MS) before the wall clock reaches the publication's virtual time.

Messages a robot receives name their sender as the broker (`from mqtt://HOST:PORT`):
over a real broker nobody can tell who published.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.messaging.bridge import BrokerAddress, parse_broker
from commonlang.sim.broker import Delivery, Lost

if TYPE_CHECKING:
    from commonlang.sim.fleet import FleetPlan, FleetRun

STEP_MS = 10.0
KEEPALIVE_S = 30
REACH_TIMEOUT_S = 5.0


class BrokerUnreachable(CompileError):
    pass


@dataclass
class _Connection:
    client: Any                  # a paho-mqtt Client
    pending: list[Delivery]      # oldest first
    connected: bool = False


# The simulation is "behind" when the wall clock passed the robots' time by more than
# this at a step's end: what the robots send then reaches the broker that much late.
BEHIND_MS = 2 * STEP_MS


def broker_address(url: str, ca_file: str = "", cert_file: str = "", key_file: str = "",
                   insecure: bool = False) -> BrokerAddress:
    """The address of --broker URL (and its TLS files); a CompileError saying why
    it is not one."""
    from commonlang.messaging.bridge import BridgeError

    try:
        return parse_broker(url, ca_file, cert_file, key_file, insecure)
    except BridgeError as exc:
        raise CompileError([Diagnostic(Severity.ERROR, f"--broker: {exc}", code="E0710")]) from None


def _client(mqtt, address: BrokerAddress, client_id: str):
    """A paho client for address: its login and, for mqtts://, its TLS."""
    from commonlang.messaging.broker_socket import tls_context

    try:
        client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2, client_id=client_id)
    except AttributeError:
        client = mqtt.Client(client_id=client_id)
    if address.username:
        client.username_pw_set(address.username, address.password or None)
    context = tls_context(address)
    if context is not None:
        client.tls_set_context(context)
    return client


class RealNetwork:
    """What fleet.run_fleet takes as `network`: it builds the broker of a run
    (`network(links, seed)`) and closes its connections afterwards."""

    def __init__(self, address: BrokerAddress, mqtt_module=None, clock=time.monotonic) -> None:
        if mqtt_module is None:
            import paho.mqtt.client as mqtt_module
        self.address, self.mqtt, self.clock = address, mqtt_module, clock
        self.broker = None

    def check_reachable(self):
        """Raise now, before minutes of compiling and simulating, when the broker
        does not take an MQTT connection (TCP, TLS for mqtts://, CONNECT and its
        CONNACK): a TLS port taken for a plain one, or the reverse, is found here."""
        from commonlang.messaging.broker_socket import tls_problem

        url = self.address_text()
        where = f"{self.address.host}:{self.address.port}"
        answer = []
        client = _client(self.mqtt, self.address, f"colc-sim-{os.getpid()}-check")
        client.on_connect = lambda c, u, flags, reason, *rest: answer.append(
            int(getattr(reason, "value", reason)))

        def unreachable(why, note="is the broker running, and is the address right?"):
            return BrokerUnreachable([Diagnostic(
                Severity.ERROR, f"--broker: cannot use {url}: {why}", notes=(note,),
                code="E0710")])

        client.connect_timeout = REACH_TIMEOUT_S
        try:
            client.connect(self.address.host, self.address.port, KEEPALIVE_S)
        except (OSError, ValueError) as exc:     # ssl's errors among them
            problem = tls_problem(exc, where) if self.address.tls else None
            if problem is None:
                raise BrokerUnreachable([Diagnostic(
                    Severity.ERROR, f"--broker: cannot reach {url} "
                    f"({getattr(exc, 'strerror', None) or exc})",
                    notes=("is the broker running, and is the address right?",),
                    code="E0710")]) from None
            raise unreachable(problem, "with mqtts:// give --ca-file, or --insecure for a "
                              "self-signed test broker") from None
        deadline = time.monotonic() + REACH_TIMEOUT_S
        while not answer and time.monotonic() < deadline:
            if client.loop(0.05) != 0:
                break                            # the broker closed the connection
        try:
            client.disconnect()
        except Exception:
            pass
        if not answer:
            hint = "" if self.address.tls else " (a TLS port? then use mqtts://)"
            raise unreachable(f"no MQTT answer within {REACH_TIMEOUT_S:g} s{hint}")
        if answer[0] != 0:
            raise unreachable(f"the broker refused the connection (code {answer[0]})",
                              "is the login right? (username_env, password_env)")

    def address_text(self) -> str:
        return self.address.url

    def __call__(self, links, seed):
        self.broker = RealBroker(self.address, list(links), self.mqtt, self.clock)
        return self.broker

    def close(self) -> None:
        if self.broker is not None:
            self.broker.close()


class RealBroker:
    """The virtual broker's surface (connect ... advance, lost), over real MQTT."""

    def __init__(self, address: BrokerAddress, clients, mqtt, clock=time.monotonic) -> None:
        self.address, self.mqtt, self.clock = address, mqtt, clock
        self.url = address.url
        self.lost: list[Lost] = []      # a real network's losses cannot be seen
        self.started: float | None = None
        self.lag_ms = 0.0               # the most the simulation fell behind the wall
        self.behind_at_ms: float | None = None  # the robots' time when it fell behind most
        self.behind_steps = 0           # steps that ended more than BEHIND_MS late
        self.steps = 0
        self.connections = {name: self._connection(name) for name in clients}

    def _connection(self, name):
        client = _client(self.mqtt, self.address, f"colc-sim-{os.getpid()}-{name}")
        connection = _Connection(client, [])

        def on_connect(client, userdata, flags, reason, *rest) -> None:
            code = int(getattr(reason, "value", reason))
            if code == 0:
                connection.connected = True
                connection.pending.append(Delivery(0.0, name, "connack"))
            else:
                connection.pending.append(Delivery(
                    0.0, name, "disconnect",
                    reason=f"the broker refused the connection: {str(reason).lower()}"))

        def on_disconnect(client, userdata, *rest) -> None:
            if connection.connected:
                connection.connected = False
                connection.pending.append(Delivery(0.0, name, "disconnect",
                                                   reason="the broker closed the connection"))

        def on_message(client, userdata, message) -> None:
            payload = bytes(message.payload).decode("utf-8", "surrogateescape")
            connection.pending.append(Delivery(0.0, name, "message", message.topic,
                                               payload, self.url))

        client.on_connect, client.on_disconnect = on_connect, on_disconnect
        client.on_message = on_message
        return connection

    # ----- what a robot sends ---------------------------------------------------------

    def connect(self, client: str, t_ms: float) -> None:
        connection = self.connections[client]
        try:
            connection.client.connect(self.address.host, self.address.port, KEEPALIVE_S)
        except (OSError, ValueError) as exc:
            connection.pending.append(Delivery(0.0, client, "disconnect",
                                               reason=f"cannot reach {self.url}: {exc}"))

    def subscribe(self, client: str, topic_filter: str, t_ms: float) -> None:
        self.connections[client].client.subscribe(topic_filter)

    def unsubscribe(self, client: str, topic_filter: str, t_ms: float) -> None:
        self.connections[client].client.unsubscribe(topic_filter)

    def publish(self, client: str, topic: str, payload: str, t_ms: float) -> None:
        self.connections[client].client.publish(
            topic, payload.encode("utf-8", "surrogateescape"))

    def disconnect(self, client: str, t_ms: float) -> None:
        connection = self.connections[client]
        connection.connected = False
        connection.client.disconnect()

    # ----- time -----------------------------------------------------------------------

    def min_delay_ms(self) -> float:
        return STEP_MS

    def advance(self, until_ms: float) -> list:
        """What reached each robot by now, once the wall clock has reached the
        robots' time (until_ms - STEP_MS): at the start of the step that follows."""
        now = self.clock()
        if self.started is None:
            self.started = now
        robots_at = until_ms - STEP_MS
        while True:
            self._pump()
            wall_ms = (self.clock() - self.started) * 1000.0
            if wall_ms >= robots_at:
                late = wall_ms - robots_at
                self.steps += 1
                if late > BEHIND_MS:
                    self.behind_steps += 1
                if late > self.lag_ms:
                    self.lag_ms, self.behind_at_ms = late, robots_at
                break
            time.sleep(min(0.002, (robots_at - wall_ms) / 1000.0))
        due: list[Delivery] = []
        for connection in self.connections.values():
            due.extend(Delivery(robots_at, d.client, d.kind, d.topic, d.payload, d.sender,
                                reason=d.reason) for d in connection.pending)
            connection.pending.clear()
        return due

    def _pump(self) -> None:
        for connection in self.connections.values():
            try:
                connection.client.loop(0)
            except (OSError, ValueError):
                pass

    def close(self) -> None:
        for connection in self.connections.values():
            try:
                connection.client.disconnect()
                connection.client.loop(0)
            except Exception:
                pass


def run_on_real_broker(plan: FleetPlan, url: str, progress: Callable[[str], None],
                       tls: tuple[str, str, str, bool] = ("", "", "", False)) -> FleetRun:
    """fleet.run_fleet on the real broker at `url` (tls: its CA file, client
    certificate, key and the insecure flag); says where and how far the
    simulation fell behind the wall clock."""
    from commonlang.sim.fleet import run_fleet

    network = RealNetwork(broker_address(url, *tls))
    network.check_reachable()
    progress(f"colc sim: on the real broker {network.address_text()}, paced to the wall "
             f"clock (about {plan.duration_ms / 1000:g} s)")
    if any(plan.scenario.network.values()):
        progress("colc sim: the scenario's [network] latency, jitter and loss are not "
                 "applied on a real broker: the real network has its own")
    try:
        fleet = run_fleet(plan, network=network)
    finally:
        network.close()
    progress(pacing_report(network.broker))
    return fleet


def pacing_report(broker: RealBroker | None) -> str:
    """How well the paced run kept up with the wall clock, said plainly: a run that
    fell behind says by how much, when, and for how much of the run."""
    if broker is None or not broker.steps:
        return "colc sim: the simulation did not start on the real broker"
    if broker.lag_ms <= BEHIND_MS:
        return (f"colc sim: the simulation kept up with the wall clock within "
                f"{broker.lag_ms:.0f} ms")
    share = 100.0 * broker.behind_steps / broker.steps
    assert broker.behind_at_ms is not None      # set when it fell behind
    return (f"colc sim: warning: the simulation fell behind the wall clock, by up to "
            f"{broker.lag_ms:.0f} ms (at {broker.behind_at_ms / 1000:.1f} s of robot "
            f"time), for {share:.0f} % of the run: what the simulated robots sent "
            f"reached the broker that much late, and they saw the real clients that "
            f"much early; fewer robots or a shorter --duration keep up")
