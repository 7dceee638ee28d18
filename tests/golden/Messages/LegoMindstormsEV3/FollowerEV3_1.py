#!/usr/bin/env python3
# generated from Messages.commonlang by colc 0.1.0 for (LegoMindstormsEV3, EV3_1) -- do not edit
import os
import sys
from collections import deque
from time import monotonic, sleep
from random import uniform
from time import perf_counter
from ev3dev2.motor import MoveTank, SpeedPercent
import paho.mqtt.client as mqtt

# Robot configuration EV3_1
LEFT_MOTOR_PORT = "outA"
RIGHT_MOTOR_PORT = "outB"
TOUCH_PORT = "in1"
ULTRASONIC_PORT = "in2"
GYRO_PORT = "in3"
COLOR_PORT = "in4"
DRIVE_SPEED_PERCENT = 50
TURN_MS_PER_DEGREE = 7
SEEING_DISTANCE_CM = 20
MQTT_QUEUE_LIMIT = 32
MQTT_PAYLOAD_LIMIT = 1024
MQTT_MAX_BACKOFF_S = 30
MQTT_CONNECT_TIMEOUT_S = 5

# Build parameters; the environment variable COLC_<NAME> overrides each at run time
MQTT_HOST = os.environ.get("COLC_MQTT_HOST", "")
MQTT_PORT = int(os.environ.get("COLC_MQTT_PORT", "1883"))
MQTT_CLIENT_ID = os.environ.get("COLC_MQTT_CLIENT_ID", "")
MQTT_USERNAME = os.environ.get("COLC_MQTT_USERNAME", "")
MQTT_PASSWORD = os.environ.get("COLC_MQTT_PASSWORD", "")

# Robot kind LegoMindstormsEV3
# Devices, opened on first use; sensor values as of the last ReadSensors().
_tank = None
_devices = {}
touched = False
distance_cm = 255


def tank():
    global _tank
    if _tank is None:
        _tank = MoveTank(LEFT_MOTOR_PORT, RIGHT_MOTOR_PORT)
    return _tank


def wait_until(deadline):
    """Sleep until monotonic() reaches deadline (at once when it has)."""
    left = deadline - monotonic()
    if left > 0:
        sleep(left)


# The shortest times tank().on() and tank().off() have taken (None: not yet).
_on_s = _off_s = None


def drive(left_percent, right_percent, ms):
    # The call lasts ms from its start (docs/language.md#time). Starting and
    # stopping the motors take time too (a few sysfs writes each), so it sleeps
    # only what is left of ms after tank().on(), less what tank().off() takes
    # (the first time: what on() took). A drive too short to start and stop
    # the motors in leaves them stopped and only waits.
    global _on_s, _off_s
    end = monotonic() + ms / 1000.0
    if ms <= 0:
        return
    motors = tank()
    if _off_s is not None and ms / 1000.0 < _on_s + _off_s:
        wait_until(end)
        return
    starting = monotonic()
    motors.on(SpeedPercent(left_percent), SpeedPercent(right_percent))
    took = monotonic() - starting
    _on_s = took if _on_s is None else min(_on_s, took)
    wait_until(end - (_on_s if _off_s is None else _off_s))
    stopping = monotonic()
    motors.off()
    took = monotonic() - stopping
    _off_s = took if _off_s is None else min(_off_s, took)


def turn_time(degrees):
    return degrees * TURN_MS_PER_DEGREE


class MqttLink(object):
    """The robot's connection to its MQTT broker: one attempt at a time.

    service() drives a small state machine. WAITING until retry_at; then one
    connect() (TCP, and the CONNECT packet) and CONNECTING until the broker's
    CONNACK arrives, or MQTT_CONNECT_TIMEOUT_S passes; then CONNECTED, which
    subscribes again to every topic (the session is clean) and sends what was
    kept. A refusal, a timeout or a lost connection means WAITING again, for
    1 s doubling up to MQTT_MAX_BACKOFF_S, each wait up to 10 % longer at
    random so that robots that lost the same broker do not come back all at
    once; the waits start again from 1 s when a connection has lasted
    STEADY_S (a broker that drops the robot at once is not hammered). Every
    change of state is one line on stderr. Its times come from the system's
    monotonic clock through perf_counter(), not from the program's
    monotonic(): on the brick they are the same, but where the program's
    clock is simulated (colc's tests) the broker still answers in real time.

    Works with paho-mqtt 1.x (what pip gives the brick's Python 3.5) and 2.x.
    Messages on subscribed topics wait in a queue of MQTT_QUEUE_LIMIT; when it
    is full the oldest is dropped. Payloads over MQTT_PAYLOAD_LIMIT bytes and
    messages on topics the robot did not subscribe to are ignored. What the
    robot publishes while not connected waits too (up to MQTT_QUEUE_LIMIT, the
    oldest dropped first) and is sent once the connection is up. A topic the
    broker would refuse (and drop the robot for) is ignored with one note:
    an invalid filter in Subscribe, a wildcard in Publish, an empty or
    over-long topic, a control character.
    """

    WAITING, CONNECTING, CONNECTED = "waiting", "connecting", "connected"
    STEADY_S = 10.0
    # CONNACK return codes of MQTT 3.1.1 (paho 1.x passes the number)
    REFUSALS = {1: "unacceptable protocol version", 2: "client id rejected",
                3: "server unavailable", 4: "bad user name or password",
                5: "not authorised"}

    def __init__(self):
        self.client = None
        self.state = self.WAITING
        self.topics = []
        self.queue = deque(maxlen=MQTT_QUEUE_LIMIT)
        self.outbox = deque(maxlen=MQTT_QUEUE_LIMIT)
        self.retry_at = 0.0
        self.deadline = 0.0
        self.failures = 0
        self.connected_at = 0.0
        self.said = set()

    @property
    def connected(self):
        return self.state == self.CONNECTED

    def say(self, text):
        sys.stderr.write("colc: MQTT: %s\n" % text)
        sys.stderr.flush()

    def note(self, text):
        # a problem is said once, so that a loop does not flood stderr
        if text not in self.said:
            self.said.add(text)
            self.say(text)

    def broker(self):
        return "%s:%d" % (MQTT_HOST, MQTT_PORT)

    def make_client(self):
        try:
            client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2, client_id=MQTT_CLIENT_ID)
        except AttributeError:
            client = mqtt.Client(client_id=MQTT_CLIENT_ID)
        if MQTT_USERNAME:
            client.username_pw_set(MQTT_USERNAME, MQTT_PASSWORD or None)
        client.on_connect = self.on_connect
        client.on_disconnect = self.on_disconnect
        client.on_message = self.on_message
        return client

    def service(self):
        """One step of the connection, then the network traffic; never blocks
        for long (a TCP connect at most paho's 5 s, when the host is silent)."""
        if not MQTT_HOST:
            self.note("no broker configured: set COLC_MQTT_HOST or build with "
                      "-D MQTT_HOST=...")
            return
        if self.client is None:
            self.client = self.make_client()
        now = perf_counter()
        if self.state == self.WAITING and now >= self.retry_at:
            self.attempt()
        elif self.state == self.CONNECTING and now >= self.deadline:
            self.fail("no answer from the broker %s within %d s"
                      % (self.broker(), MQTT_CONNECT_TIMEOUT_S))
        elif self.state == self.CONNECTED and now - self.connected_at >= self.STEADY_S:
            self.failures = 0
        self.poll()

    def attempt(self):
        self.state = self.CONNECTING
        self.deadline = perf_counter() + MQTT_CONNECT_TIMEOUT_S
        try:
            self.client.connect(MQTT_HOST, MQTT_PORT, 30)
        except (OSError, ValueError) as exc:
            self.fail("cannot reach the broker %s (%s)" % (self.broker(), exc))

    def fail(self, why):
        """End an attempt or a connection, and wait before the next attempt."""
        self.state = self.WAITING
        wait = min(2.0 ** min(self.failures, 16), MQTT_MAX_BACKOFF_S) * uniform(1.0, 1.1)
        self.failures += 1
        self.retry_at = perf_counter() + wait
        self.say("%s; retrying in %.1f s" % (why, wait))
        try:
            self.client.disconnect()      # closes the attempt's socket, if any
        except Exception:
            pass

    def on_connect(self, client, userdata, flags, reason, *rest):
        if self.state != self.CONNECTING:
            return
        if int(getattr(reason, "value", reason)) != 0:
            why = self.REFUSALS.get(reason, reason) if isinstance(reason, int) else reason
            self.fail("the broker %s refused the connection: %s"
                      % (self.broker(), str(why).lower()))
            return
        self.state = self.CONNECTED
        self.connected_at = perf_counter()
        for topic in self.topics:
            client.subscribe(topic)
        kept = len(self.outbox)
        while self.outbox:
            client.publish(*self.outbox.popleft())
        self.say("connected to %s (subscribed to %d topics, sent %d kept messages)"
                 % (self.broker(), len(self.topics), kept))

    def on_disconnect(self, client, userdata, *rest):
        # in WAITING this is the end of an attempt that already failed
        if self.state == self.CONNECTED:
            self.fail("lost the broker %s" % self.broker())
        elif self.state == self.CONNECTING:
            self.fail("the broker %s closed the connection without answering"
                      % self.broker())

    def on_message(self, client, userdata, message):
        if not any(mqtt.topic_matches_sub(t, message.topic) for t in self.topics):
            return
        if len(message.payload) > MQTT_PAYLOAD_LIMIT:
            self.note("ignored a message of %d bytes on %s (limit %d)"
                      % (len(message.payload), message.topic, MQTT_PAYLOAD_LIMIT))
            return
        self.queue.append(message.payload.decode("utf-8", "replace"))

    def poll(self):
        if self.client is not None:
            self.client.loop(0)

    @staticmethod
    def topic_problem(topic, wildcards):
        """Why the broker would refuse topic (a subscription filter when
        wildcards is true) and drop the robot for it; None when it is fine.
        The rules of commonlang/mqtt_topics.py, which colc check applies to
        constant topics, plus mosquitto's 200 levels."""
        if not topic:
            return "it is empty"
        for ch in topic:
            code = ord(ch)
            if 0xD800 <= code <= 0xDFFF:
                return "it holds a lone surrogate (\\u%04x), which is not UTF-8" % code
            if code < 0x20 or 0x7F <= code <= 0x9F:
                return "it holds a control character (\\u%04x)" % code
            if 0xFDD0 <= code <= 0xFDEF or (code & 0xFFFF) in (0xFFFE, 0xFFFF):
                return "it holds a Unicode non-character (\\u%04x)" % code
        if len(topic.encode("utf-8")) > 65535:
            return "it is longer than MQTT's 65535 bytes"
        levels = topic.split("/")
        if len(levels) > 200:
            return "it has more than 200 levels"
        for index, level in enumerate(levels):
            if not wildcards and ("#" in level or "+" in level):
                return "it holds a wildcard (wildcards are for subscriptions only)"
            if "#" in level and (level != "#" or index != len(levels) - 1):
                return "'#' must be a whole level, and the last one (as in 'a/#')"
            if "+" in level and level != "+":
                return "'+' must be a whole level (as in 'a/+/b')"
        return None

    def subscribe(self, topic):
        if topic in self.topics:
            return
        problem = self.topic_problem(topic, True)
        if problem:
            self.note("ignored Subscribe(%r): %s" % (topic, problem))
            return
        self.topics.append(topic)
        if self.connected:
            self.client.subscribe(topic)

    def publish(self, topic, message):
        problem = self.topic_problem(topic, False)
        if problem:
            self.note("ignored Publish(%r, ...): %s" % (topic, problem))
            return
        if not self.connected:
            self.outbox.append((topic, message))
            return
        self.client.publish(topic, message)
        self.poll()

    def take(self, message):
        self.poll()
        try:
            self.queue.remove(message)
        except ValueError:
            return False
        return True


_mqtt_link = None


def mqtt_link():
    global _mqtt_link
    if _mqtt_link is None:
        _mqtt_link = MqttLink()
    return _mqtt_link


def StartConnection():
    """Connect to the MQTT broker when not connected (subscribing again to every topic)
    and handle network traffic; call it on every loop."""
    mqtt_link().service()


def Subscribe(topic):
    """Receive the messages published on topic (MQTT wildcards allowed); subscribing
    twice is harmless."""
    mqtt_link().subscribe(topic)


def Publish(topic, message):
    """Publish message on topic (kept until the connection is up when it is not)."""
    mqtt_link().publish(topic, message)


def ReceivedMessage(message):
    """True when message has arrived on a subscribed topic; takes exactly one such
    message from the queue."""
    return mqtt_link().take(message)


def MoveForward(time):
    """Drive forward for time milliseconds."""
    drive(DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT, time)


def TurnRight(degrees):
    """Pivot right (clockwise) on the spot by about degrees degrees."""
    drive(DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, turn_time(degrees))


def Delay(time):
    """Wait time milliseconds, leaving the motors as they are."""
    if time > 0:
        sleep(time / 1000.0)


def setup():
    StartConnection()
    Subscribe("fleet/follower")


def loop():
    StartConnection()
    if ReceivedMessage("go"):
        MoveForward(500)
        Publish("fleet/coordinator", "done")
    if ReceivedMessage("TurnRight"):
        TurnRight(90)
        Publish("fleet/coordinator", "done")
    Delay(20)


def main():
    setup()
    try:
        while True:
            loop()
    except KeyboardInterrupt:
        pass
    finally:
        # never leave the motors running when the program ends
        if _tank is not None:
            _tank.off()


if __name__ == "__main__":
    main()
