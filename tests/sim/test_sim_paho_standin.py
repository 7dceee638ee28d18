"""The stand-in for the network under paho-mqtt (commonlang/platform/paho_standin.py):
it must behave as a real connection does for the robots' MqttLink and the bridge."""

from __future__ import annotations

from commonlang.platform import paho_standin


class FakeNetwork:
    """A network whose time the test sets, and whose deliveries it hands over."""

    def __init__(self):
        self.now_ms, self.sent, self.pending = 0.0, [], []

    def send(self, op, *args):
        self.sent.append((self.now_ms, op) + args)

    def due(self):
        due = [d for d in self.pending if d[0] <= self.now_ms]
        self.pending = [d for d in self.pending if d[0] > self.now_ms]
        return [d[1:] for d in due]


def client_on(network, version=paho_standin.CallbackAPIVersion.VERSION2):
    mqtt = paho_standin.module_for(network)
    client = mqtt.Client(version, client_id="robot")
    calls = []
    client.on_connect = lambda *args: calls.append(("connect",) + args[2:])
    client.on_message = lambda c, u, m: calls.append(("message", m.topic, m.payload))
    client.on_disconnect = lambda *args: calls.append(("disconnect",) + args[2:])
    return client, calls


def test_nothing_before_the_connack():
    network = FakeNetwork()
    client, calls = client_on(network)
    assert client.subscribe("a")[0] == paho_standin.MQTT_ERR_NO_CONN
    assert client.publish("a", "x").rc == paho_standin.MQTT_ERR_NO_CONN
    client.connect("colc-sim-broker", 1883, 30)
    assert network.sent == [(0.0, "connect")]
    network.pending.append((10.0, "connack"))
    network.now_ms = 9.0
    client.loop(0)
    assert calls == [] and client.subscribe("a")[0] == paho_standin.MQTT_ERR_NO_CONN
    network.now_ms = 10.0
    client.loop(0)                      # callbacks run inside loop(), as in paho
    assert calls == [("connect", {"session present": 0}, 0, None)]
    assert client.subscribe("a/#")[0] == paho_standin.MQTT_ERR_SUCCESS
    client.publish("a/b", "hé")
    assert network.sent[1:] == [(10.0, "subscribe", "a/#"), (10.0, "publish", "a/b", "hé")]


def test_messages_and_a_drop_reach_the_callbacks():
    network = FakeNetwork()
    client, calls = client_on(network, paho_standin.CallbackAPIVersion.VERSION1)
    client.connect("h")
    network.pending += [(1.0, "connack"), (2.0, "message", "a/b", "go"),
                        (3.0, "disconnect")]
    network.now_ms = 5.0
    client.loop(0)
    assert calls == [("connect", {"session present": 0}, 0), ("message", "a/b", b"go"),
                     ("disconnect", 7)]
    assert client.publish("a", "x").rc == paho_standin.MQTT_ERR_NO_CONN


def test_a_disconnect_the_program_asks_for_calls_nothing():
    network = FakeNetwork()
    client, calls = client_on(network)
    client.connect("h")
    client.disconnect()
    client.disconnect()                 # once is enough
    assert [s[1] for s in network.sent] == ["connect", "disconnect"] and calls == []


def test_paho_1_style_construction_and_topic_matching():
    mqtt = paho_standin.module_for(FakeNetwork())
    client = mqtt.Client(client_id="x")
    assert client.client_id == "x"
    assert mqtt.topic_matches_sub("fleet/+", "fleet/follower")
    assert not mqtt.topic_matches_sub("fleet/+", "fleet/a/b")
