"""The fleet's virtual MQTT broker (commonlang/sim/broker.py): routing, links, seeds."""

import pytest

from commonlang.messaging.topics import topic_matches
from commonlang.sim.broker import LinkSettings, VirtualBroker


def connected(links, seed=0, filters=()):
    """A broker whose clients are all connected and subscribed, at t = 100 ms."""
    broker = VirtualBroker(links, seed)
    for name in links:
        broker.connect(name, 0.0)
    for name, topic_filter in filters:
        broker.subscribe(name, topic_filter, 50.0)
    broker.advance(100.0)
    return broker


@pytest.mark.parametrize("topic_filter, topic, expected", [
    ("a/b", "a/b", True), ("a/b", "a/c", False), ("a/+", "a/b", True),
    ("a/+", "a/b/c", False), ("a/#", "a", True), ("a/#", "a/b/c", True),
    ("#", "x", True), ("+/+", "a/b", True), ("+", "/a", False), ("a/+", "a/", True),
    ("#", "$SYS/load", False), ("+/load", "$SYS/load", False),
    ("$SYS/#", "$SYS/load", True), ("a", "a/b", False)])
def test_filters_match_as_mqtt_says(topic_filter, topic, expected):
    assert topic_matches(topic_filter, topic) is expected


def test_connack_comes_back_after_two_round_trips():
    # TCP's handshake (SYN, SYN-ACK), then CONNECT and CONNACK: 4 latencies
    broker = VirtualBroker({"A": LinkSettings(latency_ms=7)})
    broker.connect("A", 3.0)
    assert broker.advance(30.9) == []
    [connack] = broker.advance(31.1)
    assert (connack.kind, connack.client, connack.t_ms) == ("connack", "A", 31.0)


def test_a_publication_reaches_every_subscriber_after_both_links():
    broker = connected({"A": LinkSettings(5), "B": LinkSettings(20), "C": LinkSettings(1)},
                       filters=[("B", "fleet/+"), ("C", "other"), ("A", "#")])
    broker.publish("A", "fleet/follower", "go", 200.0)
    due = broker.advance(1000.0)
    assert [(d.client, d.t_ms, d.topic, d.payload, d.sender, d.sent_ms) for d in due] == [
        ("A", 210.0, "fleet/follower", "go", "A", 200.0),        # its own, 5 + 5
        ("B", 225.0, "fleet/follower", "go", "A", 200.0)]        # 5 up, 20 down


def test_no_retained_messages_and_clean_sessions():
    broker = connected({"A": LinkSettings(5), "B": LinkSettings(5)}, filters=[("B", "t")])
    broker.publish("A", "u", "before", 100.0)     # nobody subscribed to u yet
    broker.subscribe("B", "u", 200.0)
    broker.publish("A", "u", "after", 300.0)
    assert [d.payload for d in broker.advance(400.0)] == ["after"]
    broker.disconnect("B", 400.0)
    broker.connect("B", 500.0)
    broker.publish("A", "t", "lost with the session", 600.0)
    assert [d.kind for d in broker.advance(700.0)] == ["connack"]


def test_one_copy_for_overlapping_subscriptions():
    broker = connected({"A": LinkSettings(1), "B": LinkSettings(1)},
                       filters=[("B", "a/#"), ("B", "a/+"), ("B", "a/b")])
    broker.publish("A", "a/b", "once", 100.0)
    assert len(broker.advance(200.0)) == 1


def test_a_topic_mqtt_refuses_drops_the_client():
    broker = connected({"A": LinkSettings(5), "B": LinkSettings(5)}, filters=[("B", "t")])
    broker.publish("A", "t/+", "x", 100.0)
    [drop] = broker.advance(200.0)
    assert (drop.client, drop.kind, drop.t_ms) == ("A", "disconnect", 110.0)
    assert "wildcard" in drop.reason
    broker.publish("A", "t", "not connected any more", 200.0)
    assert broker.advance(300.0) == []


def test_advance_never_returns_what_is_not_due():
    broker = connected({"A": LinkSettings(5), "B": LinkSettings(5)}, filters=[("B", "t")])
    broker.publish("A", "t", "1", 100.0)
    assert broker.advance(109.999) == []
    assert [d.payload for d in broker.advance(110.001)] == ["1"]


def run_traffic(seed, links, count=200):
    broker = connected(links, seed, filters=[("B", "t")])
    for index in range(count):
        broker.publish("A", "t", str(index), 100.0 + index)
    return [(d.t_ms, d.payload) for d in broker.advance(10_000.0)], broker.lost


def test_loss_is_seeded():
    links = {"A": LinkSettings(5, loss=0.3), "B": LinkSettings(5, loss=0.3)}
    first, lost = run_traffic(1, links)
    assert run_traffic(1, links) == (first, lost)
    assert run_traffic(2, links)[0] != first
    # each hop loses 30 %: about half arrive
    assert 70 < len(first) < 130
    assert len(first) + len(lost) == 200
    assert {l.to for l in lost} == {"", "B"}


def test_jitter_reorders_and_delays_within_bounds():
    links = {"A": LinkSettings(5, jitter_ms=10), "B": LinkSettings(5)}
    due, _ = run_traffic(3, links)
    order = [int(payload) for _, payload in due]
    assert sorted(order) == list(range(200)) and order != sorted(order)
    for t_ms, payload in due:
        assert 10.0 <= t_ms - (100.0 + int(payload)) <= 20.0


def test_no_loss_and_no_jitter_keep_order():
    due, lost = run_traffic(4, {"A": LinkSettings(5), "B": LinkSettings(5)})
    assert [int(p) for _, p in due] == list(range(200)) and lost == []


def test_min_delay_is_the_shortest_round():
    assert VirtualBroker({"A": LinkSettings(5), "B": LinkSettings(2)}).min_delay_ms() == 4.0
