"""A stand-in for the network under paho-mqtt, for EV3 programs in a fleet simulation.

In `colc sim --fleet` the EV3 runner (runner.py) installs this module as
`paho.mqtt.client` before the generated program starts, so the program's
`import paho.mqtt.client as mqtt` and its robot file's MqttLink run exactly as
built. What would go over TCP to a broker goes instead to the fleet's coordinator,
which runs the virtual broker (broker.py) in the same virtual time:

    connect(), subscribe(), publish(), disconnect()  -> a record to the coordinator,
                                                       at the robot's virtual time
    loop()                                           <- CONNACK, messages, a drop by
                                                       the broker, each once the
                                                       robot's clock has reached it

The part of paho's surface this offers is what a robot's code uses (Client with
either callback API version, username_pw_set, the on_connect / on_disconnect /
on_message callbacks, topic_matches_sub, MQTTMessage), and it behaves as a real
connection does: connect() only sends CONNECT, the callbacks run inside loop(),
subscribe and publish before the CONNACK fail with MQTT_ERR_NO_CONN, and a
disconnect() the program asks for calls no on_disconnect here (MqttLink ignores it
then anyway).

`attach(network)` names the runner's link: `network.send(op, *args)` (at the
robot's virtual time) and `network.due()` (the deliveries the clock reached).
`module_for(network)` is the same surface bound to one network, for a process
that carries several connections (the fleet's coordinator, where each Arduino
robot's `colc bridge` runs).
"""

from __future__ import annotations

import enum
import types
from collections.abc import Callable, Sequence
from typing import Any, Protocol

from commonlang.messaging.topics import topic_matches

# colc's service layer (docs/runtime.md) opens no socket of its own on this
# module: the network under it is simulated
SIMULATED_NETWORK = True
MQTT_ERR_SUCCESS = 0
MQTT_ERR_NO_CONN = 4
CONNACK_ACCEPTED = 0



class Network(Protocol):
    """What carries a stand-in's connections (python_runner.FleetLink, or one robot's
    link at the fleet's coordinator)."""

    def send(self, op: str, *args: object) -> None: ...

    def due(self) -> Sequence[Sequence[Any]]: ...


# a callback a program sets on its Client (on_connect, on_message, ...)
Callback = Callable[..., object]

_network: Network | None = None


def attach(network: Network) -> None:
    """Use `network` for every Client from now on."""
    global _network
    _network = network


class CallbackAPIVersion(enum.Enum):
    VERSION1 = 1
    VERSION2 = 2


class MQTTMessage:
    def __init__(self, topic: str, payload: bytes) -> None:
        self.topic = topic
        self.payload = payload
        self.qos = 0
        self.retain = False
        self.mid = 0


class MQTTMessageInfo:
    def __init__(self, rc: int, mid: int | None) -> None:
        self.rc, self.mid = rc, mid

    def is_published(self) -> bool:
        return self.rc == MQTT_ERR_SUCCESS

    def wait_for_publish(self, timeout: float | None = None) -> None:
        pass


def module_for(network: Network) -> types.SimpleNamespace:
    """A `paho.mqtt.client` whose Clients all use `network`."""
    client = type("Client", (Client,), {"network": network})
    return types.SimpleNamespace(Client=client, CallbackAPIVersion=CallbackAPIVersion,
                                 MQTTMessage=MQTTMessage, topic_matches_sub=topic_matches_sub,
                                 MQTT_ERR_SUCCESS=MQTT_ERR_SUCCESS,
                                 SIMULATED_NETWORK=SIMULATED_NETWORK,
                                 MQTT_ERR_NO_CONN=MQTT_ERR_NO_CONN)


def topic_matches_sub(sub: str, topic: str) -> bool:
    return topic_matches(sub, topic)


def _payload_text(payload: object) -> str:
    """What travels to the coordinator: text; bytes that are not UTF-8 survive the
    trip through JSON as escaped surrogates."""
    if payload is None:
        return ""
    if isinstance(payload, (bytes, bytearray)):
        return bytes(payload).decode("utf-8", "surrogateescape")
    return str(payload)


class Client:
    """One connection of the robot's, carried by the fleet's coordinator."""

    IDLE, CONNECTING, CONNECTED = "idle", "connecting", "connected"
    network: Network | None = None      # module_for() binds one; else attach()'s

    def __init__(self, callback_api_version: CallbackAPIVersion | str = CallbackAPIVersion.VERSION1,
                 client_id: str = "", *args: object, **kwargs: object) -> None:
        if not isinstance(callback_api_version, CallbackAPIVersion):
            # paho 1.x: Client(client_id="", ...) with the id first
            client_id, callback_api_version = callback_api_version or client_id, \
                CallbackAPIVersion.VERSION1
        self.version = callback_api_version
        self.client_id = client_id
        self.userdata = kwargs.get("userdata")
        self.state = self.IDLE
        self.on_connect: Callback | None = None
        self.on_disconnect: Callback | None = None
        self.on_message: Callback | None = None
        self._mid = 0
        self._net = self.network or _network

    def _link(self) -> Network:
        # connect() makes sure there is one before any other call can need it
        assert self._net is not None
        return self._net

    def username_pw_set(self, username: str, password: str | None = None) -> None:
        self.username, self.password = username, password

    def _next_mid(self) -> int:
        self._mid += 1
        return self._mid

    def connect(self, host: str, port: int = 1883, keepalive: int = 60, *args: object,
                **kwargs: object) -> int:
        if self._net is None:
            raise OSError("no fleet network attached to the paho stand-in")
        self._net.send("connect")
        self.state = self.CONNECTING
        return MQTT_ERR_SUCCESS

    def disconnect(self, *args: object, **kwargs: object) -> int:
        if self.state != self.IDLE:
            self._link().send("disconnect")
            self.state = self.IDLE
        return MQTT_ERR_SUCCESS

    def subscribe(self, topic: str, qos: int = 0, *args: object,
                  **kwargs: object) -> tuple[int, int | None]:
        if self.state != self.CONNECTED:
            return MQTT_ERR_NO_CONN, None
        self._link().send("subscribe", topic)
        return MQTT_ERR_SUCCESS, self._next_mid()

    def unsubscribe(self, topic: str, *args: object,
                    **kwargs: object) -> tuple[int, int | None]:
        if self.state != self.CONNECTED:
            return MQTT_ERR_NO_CONN, None
        self._link().send("unsubscribe", topic)
        return MQTT_ERR_SUCCESS, self._next_mid()

    def publish(self, topic: str, payload: object = None, qos: int = 0, retain: bool = False,
                *args: object, **kwargs: object) -> MQTTMessageInfo:
        if self.state != self.CONNECTED:
            return MQTTMessageInfo(MQTT_ERR_NO_CONN, None)
        self._link().send("publish", topic, _payload_text(payload))
        return MQTTMessageInfo(MQTT_ERR_SUCCESS, self._next_mid())

    def loop(self, timeout: float = 1.0, *args: object, **kwargs: object) -> int:
        """Hand over what reached the robot by now, running the callbacks."""
        if self.state == self.IDLE:
            return MQTT_ERR_NO_CONN
        for delivery in self._link().due():
            kind = delivery[0]
            if kind == "connack" and self.state == self.CONNECTING:
                self.state = self.CONNECTED
                self._call(self.on_connect, {"session present": 0}, CONNACK_ACCEPTED)
            elif kind == "message" and self.state == self.CONNECTED:
                if self.on_message is not None:
                    message = MQTTMessage(delivery[1],
                                          delivery[2].encode("utf-8", "surrogateescape"))
                    self.on_message(self, self.userdata, message)
            elif kind == "disconnect" and self.state != self.IDLE:
                self.state = self.IDLE
                if self.on_disconnect is not None:
                    if self.version == CallbackAPIVersion.VERSION2:
                        self.on_disconnect(self, self.userdata, {}, 7, None)
                    else:
                        self.on_disconnect(self, self.userdata, 7)
        return MQTT_ERR_SUCCESS

    def _call(self, callback: Callback | None, flags: dict[str, int], reason: int) -> None:
        if callback is None:
            return
        if self.version == CallbackAPIVersion.VERSION2:
            callback(self, self.userdata, flags, reason, None)
        else:
            callback(self, self.userdata, flags, reason)
