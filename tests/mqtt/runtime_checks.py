"""What the runtime's tests check, once for every Python robot (docs/runtime.md):
tests/mqtt/test_runtime_python.py runs them on the EV3, tests/raspberrypi/
test_pi_runtime.py on the Pi. Each takes the robot ("ev3" or "pi"), a running
mosquitto, a folder and the colc environment to build with."""

from __future__ import annotations

import queue
import time

import paho.mqtt.client as mqtt
from latency_proxy import BlackHole, LatencyProxy
from network_robots import CONNECTED
from runtime_robots import build, first_pass, motor_times, mqtt_env, start


class Listener:
    """A paho client of the test's own, subscribed to topics; what arrives is
    queued with its time.monotonic()."""

    def __init__(self, port, topics, **tls):
        self.arrived = queue.Queue()
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        if tls:
            self.client.tls_set(**tls)
        self.client.on_message = lambda c, u, m: self.arrived.put(
            (time.monotonic(), m.topic, m.payload.decode()))
        self.client.connect("127.0.0.1", port)
        for topic in topics:
            self.client.subscribe(topic)
        self.client.loop_start()

    def get(self, seconds):
        return self.arrived.get(timeout=seconds)

    def close(self):
        self.client.loop_stop()
        self.client.disconnect()


def long_pass_connects(robot, rtt_ms, broker, folder, env=None):
    """A pass that drives for 6 s connects during that first pass, with one TCP
    connection, and its greeting arrives in the same pass."""
    program = build("LongDrive", robot, folder, env)
    proxy = LatencyProxy(broker.port, delay_ms=rtt_ms / 2).start()
    listener = Listener(broker.port, ["rt/hello"])
    handle = start(robot, program, folder / "run", mqtt_env(proxy.port), seconds=8.5)
    try:
        connected = handle.wait_for(CONNECTED, seconds=8)
        greeting = listener.get(8)[0]
        # the first pass ends (6 s of driving) before the robot is stopped
        time.sleep(max(0.0, handle.started_at + 7.5 - time.monotonic()))
    finally:
        handle.stop()
        listener.close()
        proxy.stop()
    assert connected is not None, handle.tail()
    begin, end = first_pass(handle)
    assert begin < connected < end, (begin, connected, end, handle.tail())
    assert begin < greeting < end
    # TCP (one round trip), CONNECT/CONNACK (one more), and the steps between
    assert connected - begin < 2 * rtt_ms / 1000.0 + 0.5, connected - begin
    assert proxy.connections == 1
    return connected - begin


def silent_host_keeps_the_motors_going(robot, folder, env=None, seconds=8.0):
    """With a broker host that never answers the TCP connect, the longest gap
    between two motor commands stays within 50 ms (two attempts time out)."""
    program = build("ShortSteps", robot, folder, env)
    hole = BlackHole().start()
    assert not hole.answers()
    handle = start(robot, program, folder / "run", mqtt_env(hole.port), seconds=seconds)
    try:
        handle.wait_for(r"no answer from the broker", seconds=seconds)
        time.sleep(max(0.0, seconds - (time.monotonic() - handle.started_at) - 0.5))
    finally:
        handle.stop()
        hole.stop()
    assert handle.count(r"no answer from the broker 127\.0\.0\.1:\d+ within 5 s") >= 1, \
        handle.tail()
    times = motor_times(handle)
    assert len(times) > 100
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert max(gaps) <= 0.050, max(gaps)
    return max(gaps)


def burst_then_fresh(robot, broker, folder, env=None, burst=10000):
    """After a burst of queued messages a fresh one is handled within 2 s."""
    program = build("Fresh", robot, folder, env)
    listener = Listener(broker.port, ["rt/out"])
    handle = start(robot, program, folder / "run", mqtt_env(broker.port), seconds=30)
    try:
        assert handle.wait_for(CONNECTED, seconds=8) is not None, handle.tail()
        broker.wait_for_subscription("rt/in")     # from now on "fresh" reaches it
        for number in range(burst):
            listener.client.publish("rt/in", "m%d" % number)
        listener.client.publish("rt/in", "fresh")
        sent = time.monotonic()
        answered = listener.get(10)[0]
    finally:
        handle.stop()
        listener.close()
    assert answered - sent <= 2.0, answered - sent
    return answered - sent


def tls_brokers(folder):
    """A TLS mosquitto and a plain one on loopback, with the authority that signed
    the TLS one's certificate (made here with openssl), a stranger authority, and
    a certificate for another host name: (tls, plain, authorities, wrong_name)."""
    from mqtt_broker import Broker, make_authority, make_certificate

    pki = folder / "pki"
    trusted = make_authority(pki, "trusted")
    stranger = make_authority(pki, "stranger")
    server = make_certificate(pki, trusted, "server", "IP:127.0.0.1,DNS:localhost")
    elsewhere = make_certificate(pki, trusted, "elsewhere", "DNS:elsewhere.example")
    (folder / "tls").mkdir()
    (folder / "plain").mkdir()
    (folder / "wrong-name").mkdir()
    tls = Broker(folder / "tls", tls=server).start()
    plain = Broker(folder / "plain").start()
    wrong_name = Broker(folder / "wrong-name", tls=elsewhere).start()
    return tls, plain, {"trusted": trusted, "stranger": stranger}, wrong_name


def run_until(robot, program, folder, env, pattern, seconds=8):
    handle = start(robot, program, folder, env, seconds=seconds + 2)
    try:
        seen = handle.wait_for(pattern, seconds=seconds)
    finally:
        handle.stop()
    assert seen is not None, handle.tail()
    return handle


def tls_connects_and_names_what_is_wrong(robot, folder, env=None):
    """With mqtts:// and the authority's certificate the robot connects, receives
    and publishes; a stranger authority, a certificate for another host, TLS to
    a plain port and plain MQTT to a TLS port are each named."""
    program = build("Fresh", robot, folder, env)
    tls, plain, authorities, wrong_name = tls_brokers(folder)
    try:
        url = "mqtts://127.0.0.1:%d" % tls.port
        listener = Listener(tls.port, ["rt/out"], ca_certs=str(authorities["trusted"]))
        handle = start(robot, program, folder / "good", {
            "COLC_MQTT_HOST": url, "COLC_MQTT_CA_FILE": str(authorities["trusted"])}, 20)
        try:
            assert handle.wait_for(CONNECTED, seconds=8) is not None, handle.tail()
            tls.wait_for_subscription("rt/in")    # from now on "fresh" reaches it
            listener.client.publish("rt/in", "fresh")
            assert listener.get(5)[2] == "fresh"
        finally:
            handle.stop()
            listener.close()
        run_until(robot, program, folder / "stranger", {
            "COLC_MQTT_HOST": url, "COLC_MQTT_CA_FILE": str(authorities["stranger"])},
            r"the certificate of the broker 127\.0\.0\.1:\d+ is not trusted")
        run_until(robot, program, folder / "name", {
            "COLC_MQTT_HOST": "mqtts://127.0.0.1:%d" % wrong_name.port,
            "COLC_MQTT_CA_FILE": str(authorities["trusted"])},
            r"the certificate of the broker 127\.0\.0\.1:\d+ is not for that host name")
        run_until(robot, program, folder / "to-plain", {
            "COLC_MQTT_HOST": "mqtts://127.0.0.1:%d" % plain.port,
            "COLC_MQTT_CA_FILE": str(authorities["trusted"])},
            r"did not answer the TLS handshake: is it a plain MQTT port")
        run_until(robot, program, folder / "to-tls", {
            "COLC_MQTT_HOST": "mqtt://127.0.0.1:%d" % tls.port},
            r"closed the connection without answering: is it a TLS port \(mqtts://")
    finally:
        for broker in (tls, plain, wrong_name):
            broker.stop()


# A stand-in for a slow DNS server (the tests cannot make this machine's resolver
# slow): in the robot's process, getaddrinfo of slow-broker.test answers 127.0.0.1
# after 3 s, and of unknown-broker.test says the name is unknown. A lookup of an
# address (AI_NUMERICHOST) is the real one.
SLOW_RESOLVER = """\
import socket, time
_real, _sleep = socket.getaddrinfo, time.sleep
def getaddrinfo(host, port, family=0, type=0, proto=0, flags=0):
    if not flags & socket.AI_NUMERICHOST:
        if host == "slow-broker.test":
            _sleep(3.0)
            host = "127.0.0.1"
        elif host == "unknown-broker.test":
            raise socket.gaierror(socket.EAI_NONAME, "Name or service not known")
    return _real(host, port, family, type, proto, flags)
socket.getaddrinfo = getaddrinfo
"""


def slow_name_lookup_keeps_the_motors_going(robot, broker, folder, env=None):
    """A broker host name whose lookup takes 3 s: the robot drives on (no gap
    between motor commands over 50 ms) and connects once the name is known; an
    unknown name is said so."""
    import os

    program = build("ShortSteps", robot, folder, env)
    resolver = folder / "resolver"
    resolver.mkdir()
    (resolver / "sitecustomize.py").write_text(SLOW_RESOLVER)
    path = os.pathsep.join(p for p in (str(resolver), os.environ.get("PYTHONPATH")) if p)
    slow = dict(mqtt_env(broker.port), COLC_MQTT_HOST="slow-broker.test", PYTHONPATH=path)
    handle = start(robot, program, folder / "run", slow, seconds=9)
    try:
        connected = handle.wait_for(r"connected to slow-broker\.test:\d+", seconds=8)
        time.sleep(0.5)
    finally:
        handle.stop()
    assert connected is not None, handle.tail()
    assert connected - handle.started_at >= 3.0        # the lookup did take its time
    times = motor_times(handle)
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert len(times) > 50 and max(gaps) <= 0.050, (max(gaps), handle.tail())
    unknown = dict(slow, COLC_MQTT_HOST="unknown-broker.test")
    seen = run_until(robot, program, folder / "unknown", unknown,
                     r"the broker's name unknown-broker\.test cannot be looked up")
    assert seen.count(r"Name or service not known") >= 1, seen.tail()
    return max(gaps)
