"""Messaging on a network that is not localhost: each runtime (the EV3 program on
paho-mqtt, the broker side of `colc bridge`, the WiFi Shield-Bot's PubSubClient
sketch; network_robots.py) talks to a real mosquitto through latency_proxy.py.

What docs/mqtt.md promises, as figures: at 0, 5, 30 and 200 ms round trip one TCP
connection, connected within 2 s of the first attempt, and it stays; after a cut
connection or a broker restart one new connection, after the announced wait,
and every topic subscribed again; a refused login retried after 1, 2, 4, 8 ... s
(each up to 10 % longer): 4 attempts in 12 s (bench/bench_mqtt_network.py runs
the full minute: at most 6); a burst of 1000 messages kept or dropped as
documented; topics made at run time that no broker takes ignored with one note,
never a crash, never a reconnection.

COLC_TEST_EV3_PYTHONPATH=DIR runs the EV3 program with DIR in front of its
PYTHONPATH: DIR holding paho-mqtt 1.x (`pip install --target DIR
paho-mqtt==1.6.1`) checks the brick's paho.
"""

from __future__ import annotations

import os
import re
import time

import pytest
from latency_proxy import LatencyProxy
from mqtt_broker import Broker
from network_robots import CONNECTED, Fleet, runtimes, start_bridge_command

RETRYING = r"retrying in (\d+\.\d) s"


@pytest.fixture(scope="module")
def every_runtime(tmp_path_factory):
    return runtimes(tmp_path_factory.mktemp("runtimes"),
                    os.environ.get("COLC_TEST_EV3_PYTHONPATH"))


@pytest.fixture(params=["ev3", "bridge", "esp"])
def runtime(request, every_runtime):
    return every_runtime[request.param]


@pytest.fixture
def proxy(broker, runtime):
    """The Wi-Fi between the runtime and the broker; on the runtime's own port (the
    Shield-Bot's is built into its sketch)."""
    instance = LatencyProxy(broker.port, port=runtime.proxy_port).start()
    yield instance
    instance.stop()


@pytest.fixture
def fleet(broker):
    instance = Fleet(broker.port)
    yield instance
    instance.close()


@pytest.fixture
def started():
    handles = []

    def start(runtime, port, folder, **options):
        handles.append(runtime.start(port, folder, **options))
        return handles[-1]

    yield start
    for handle in handles:
        handle.kill()


def connect(robot, fleet, count=1, what=""):
    """Wait for the count-th connection, then check end to end that it works."""
    assert robot.wait_for(CONNECTED, count, seconds=15), \
        f"not connected {what}\n{robot.tail()}"
    assert robot.probe(fleet), f"connected but not answering {what}\n{robot.tail()}"


def waits(robot, pattern):
    """The waits (s) announced on the lines matching pattern, and each line's time."""
    return [(t, float(re.search(RETRYING, text).group(1))) for t, text in list(robot.lines)
            if re.search(pattern, text) and re.search(RETRYING, text)]


def test_one_connection_within_2_s_at_every_latency_and_it_stays(
        runtime, proxy, fleet, started, tmp_path):
    for rtt in (0, 5, 30, 200):
        proxy.delay_ms = rtt / 2
        proxy.reset()
        robot = started(runtime, proxy.port, tmp_path / f"rtt{rtt}")
        connected_at = robot.wait_for(CONNECTED, seconds=15)
        assert connected_at, f"{rtt} ms: not connected\n{robot.tail()}"
        seconds = connected_at - proxy.accepted_at[0]
        # CONNECT there and CONNACK back: one round trip, and well within 2 s
        assert rtt / 1000 * 0.9 <= seconds < min(2.0, rtt / 1000 + 0.5), f"{rtt} ms: {seconds} s"
        assert robot.probe(fleet), f"{rtt} ms: not answering\n{robot.tail()}"
        time.sleep(1.0)
        assert (proxy.connections, proxy.open) == (1, 1), f"{rtt} ms\n{robot.tail()}"
        assert robot.count(r"retrying in|lost the broker") == 0, robot.tail()
        assert robot.stop() == 0


def test_each_cut_costs_one_connection_after_the_announced_wait(
        runtime, proxy, fleet, started, tmp_path):
    proxy.delay_ms = 15                             # 30 ms round trip
    proxy.cut_after, proxy.cut_limit = (0.3, 1.0), 3
    robot = started(runtime, proxy.port, tmp_path)
    connect(robot, fleet, count=4, what="after three cuts")
    time.sleep(0.5)
    assert (proxy.cuts, proxy.connections, proxy.open) == (3, 4, 1), robot.tail()
    lost = waits(robot, "lost the broker")
    assert len(lost) == 3, robot.tail()
    # each connection lasted under STEADY_S: the waits grow, 1, 2, 4 s (+ up to 10 %)
    for (said_at, wait), base, accepted in zip(lost, (1, 2, 4), proxy.accepted_at[1:]):
        assert base - 0.05 <= wait <= base * 1.1 + 0.05, robot.tail()
        # (said_at is when this process read the line: a loaded machine reads late)
        assert wait - 0.25 <= accepted - said_at <= wait + 0.5, (wait, accepted - said_at)
    assert robot.count(CONNECTED) == 4 and robot.alive()


def test_broker_restart_costs_one_connection_and_every_topic_comes_back(
        runtime, broker, proxy, fleet, started, tmp_path):
    proxy.delay_ms = 15
    robot = started(runtime, proxy.port, tmp_path)
    connect(robot, fleet)
    broker.restart()
    connect(robot, fleet, count=2, what="after the restart")   # answers: subscribed again
    assert proxy.connections == 2, robot.tail()
    assert robot.count("lost the broker") == 1
    assert robot.count(r"retrying in") == 1, robot.tail()


@pytest.fixture
def locked_broker(tmp_path):
    instance = Broker(tmp_path / "locked", users={"robot": "the-right-one"})
    (tmp_path / "locked").mkdir()
    instance.start()
    yield instance
    instance.stop()


def test_a_refused_login_is_retried_with_the_backoff(runtime, locked_broker, started, tmp_path):
    proxy = LatencyProxy(locked_broker.port, delay_ms=15, port=runtime.proxy_port).start()
    try:
        robot = started(runtime, proxy.port, tmp_path / "robot", username="robot",
                        password="wrong")
        deadline = time.monotonic() + 15
        while not proxy.accepted_at and time.monotonic() < deadline:
            time.sleep(0.01)
        assert proxy.accepted_at, robot.tail()
        time.sleep(max(0.0, proxy.accepted_at[0] + 12.0 - time.monotonic()))
        attempts = [t for t in proxy.accepted_at if t < proxy.accepted_at[0] + 12.0]
    finally:
        proxy.stop()
    # at 0, 1, 3 and 7 s (each wait up to 10 % longer); the fifth is due at 15 s
    assert len(attempts) == 4, robot.tail()
    refused = waits(robot, r"refused the connection: (not authori[sz]ed|bad user name)")
    assert len(refused) >= 4, robot.tail()
    for (_, wait), base in zip(refused, (1, 2, 4, 8)):
        assert base - 0.05 <= wait <= base * 1.1 + 0.05, robot.tail()
    assert robot.count("refused the connection") == len(refused)   # one line per attempt
    assert robot.alive()


def test_a_burst_of_1000_messages_is_kept_or_dropped_as_documented(
        runtime, proxy, fleet, started, tmp_path):
    proxy.delay_ms = 15
    options = {}
    if runtime.name == "bridge":   # what a board published while the broker was away
        options["kept"] = [("probe/hello", f"h{n}") for n in range(1, 1001)]
    robot = started(runtime, proxy.port, tmp_path, **options)
    limit = runtime.queue_limit
    connect(robot, fleet)
    # 1000 published before the connection: the newest `limit`, in order (h1000 last)
    fleet.wait_for("probe/hello", lambda payload: payload == "h1000")
    assert fleet.received("probe/hello") == [f"h{n}" for n in range(1001 - limit, 1001)]
    # 1000 sent to it faster than it takes them: its queue keeps the newest
    for n in range(1, 1001):
        fleet.client.publish("probe/burst", f"b{n}")
    if runtime.name == "bridge":
        inbox = robot.bridge.inbox
        deadline = time.monotonic() + 10
        while ("probe/burst", "b1000") not in list(inbox) and time.monotonic() < deadline:
            time.sleep(0.01)
        assert list(inbox) == [("probe/burst", f"b{n}") for n in range(1001 - limit, 1001)]
        assert robot.count(f"more than {limit} messages waiting for the board") == 1
    else:
        fleet.publish("probe/cmd", "Report")     # taken after the burst: it came last
        report = fleet.wait_for("probe/status", lambda p: p.startswith("kept"))
        assert report == f"kept {limit - 1} first {1002 - limit} last 1000"
        # 1000 published while connected: every one arrives, in order
        fleet.publish("probe/cmd", "Burst")
        deadline = time.monotonic() + 15
        while len(fleet.received("probe/out")) < 1000 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert fleet.received("probe/out") == [f"o{n}" for n in range(1, 1001)]
    assert proxy.connections == 1, robot.tail()


# what each runtime is given that no broker takes, and the notes it must write
BAD_FOR_THE_ROBOTS = {
    r"Subscribe\('?\"?bad/#/filter": "'#' must be a whole level, and the last one",
    r"Subscribe\('?\"?a\+/b": "'+' must be a whole level",
    r"Subscribe\((''|\"\")\)": "it is empty",
    r"Publish\('?\"?out/#": "wildcard",
    r"Publish\('?\"?out/\+/x": "wildcard",
    r"Publish\((''|\"\")": "it is empty",
}
BRIDGE_TOPICS = ["probe/cmd", "bad/#/filter", "a+/b", "", "probe/burst"]
BRIDGE_KEPT = [("out/#", "x"), ("probe/hello", "ok"), ("out/+/x", "x")]
BAD_FOR_THE_BRIDGE = {
    "subscription to 'bad/#/filter'": "'#' must be a whole level, and the last one",
    r"subscription to 'a\+/b'": "'+' must be a whole level",
    "subscription to ''": "it is empty",
    "publish on 'out/#'": "wildcard",
    r"publish on 'out/\+/x'": "wildcard",
}


def test_topics_no_broker_takes_are_ignored_with_one_note(
        runtime, proxy, fleet, started, tmp_path):
    proxy.delay_ms = 15
    if runtime.name == "bridge":
        robot = started(runtime, proxy.port, tmp_path, topics=BRIDGE_TOPICS, kept=BRIDGE_KEPT)
        expected = dict(BAD_FOR_THE_BRIDGE)
        connect(robot, fleet)
        assert fleet.wait_for("probe/hello", lambda p: p == "ok")
        assert robot.bridge.topics == ["probe/cmd", "probe/burst"]
    else:
        robot = started(runtime, proxy.port, tmp_path)
        expected = dict(BAD_FOR_THE_ROBOTS)
        if runtime.name == "esp":          # over its MQTT_TOPIC_LIMIT of 64 bytes
            expected[r"Subscribe\(\"probe/x{58}\.\.\.\"\)"] = "longer than"
        connect(robot, fleet)
        for _ in range(2):                 # the second time: no more notes
            fleet.publish("probe/cmd", "BadTopics")
        until = time.monotonic() + 10
        while fleet.received("probe/status").count("bad topics done") < 2 \
                and time.monotonic() < until:
            time.sleep(0.01)
        assert fleet.received("probe/status").count("bad topics done") == 2, robot.tail()
    notes = robot.texts("ignored")
    assert len(notes) == len(expected), "\n".join(notes)
    for call, problem in expected.items():
        assert [note for note in notes if re.search(call, note) and problem in note], \
            f"no note for {call}: {problem}\n" + "\n".join(notes)
    assert robot.probe(fleet)              # the good topics still work
    proxy.cut_all()                        # a reconnection subscribes only the good ones
    connect(robot, fleet, count=2, what="after a cut")
    assert proxy.connections == 2 and robot.texts("ignored") == notes, robot.tail()
    assert robot.alive()


def test_the_bridge_command_connects_once_and_ends_without_a_false_alarm(broker, tmp_path):
    proxy = LatencyProxy(broker.port, delay_ms=100).start()     # 200 ms round trip
    try:
        bridge = start_bridge_command(proxy.port, tmp_path, seconds=2.5)
        code = bridge.process.wait(20)
        for reader in bridge.readers:
            reader.join(5)
    finally:
        proxy.stop()
    output = bridge.tail(50)
    assert code == 0, output
    assert bridge.count(CONNECTED) == 1 and proxy.connections == 1, output
    assert bridge.count(r"lost|retrying in|reconnect|Traceback") == 0, output
    assert bridge.texts()[-1] == f"colc bridge: disconnected from 127.0.0.1:{proxy.port}"
