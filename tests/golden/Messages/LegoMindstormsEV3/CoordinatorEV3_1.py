#!/usr/bin/env python3
# generated from Messages.commonlang by colc 0.1.0 for (LegoMindstormsEV3, EV3_1) -- do not edit
import os
import sys
from collections import deque
from time import monotonic, sleep
from ev3dev2.sensor.lego import TouchSensor, UltrasonicSensor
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


def sensor(kind, port):
    if port not in _devices:
        _devices[port] = kind(port)
    return _devices[port]


class MqttLink(object):
    """The robot's connection to its MQTT broker.

    Works with paho-mqtt 1.x (what pip gives the brick's Python 3.5) and 2.x.
    Messages on subscribed topics wait in a queue of MQTT_QUEUE_LIMIT; when it
    is full the oldest is dropped. Payloads over MQTT_PAYLOAD_LIMIT bytes and
    messages on topics the robot did not subscribe to are ignored. What the
    robot publishes while not connected waits too (up to MQTT_QUEUE_LIMIT, the
    oldest dropped first) and is sent once the connection is up.
    """

    def __init__(self):
        self.client = None
        self.connected = False
        self.topics = []
        self.queue = deque(maxlen=MQTT_QUEUE_LIMIT)
        self.outbox = deque(maxlen=MQTT_QUEUE_LIMIT)
        self.retry_at = 0.0
        self.backoff = 1.0
        self.said = set()

    def note(self, text):
        # one line on stderr per distinct problem, so a loop does not flood it
        if text not in self.said:
            self.said.add(text)
            sys.stderr.write("colc: MQTT: %s\n" % text)
            sys.stderr.flush()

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

    def on_connect(self, client, userdata, flags, reason, *rest):
        if int(getattr(reason, "value", reason)) != 0:
            self.note("the broker refused the connection (%s)" % reason)
            return
        self.connected = True
        self.backoff = 1.0
        self.said = set()
        for topic in self.topics:
            client.subscribe(topic)
        while self.outbox:
            client.publish(*self.outbox.popleft())

    def on_disconnect(self, client, userdata, *rest):
        self.connected = False
        self.retry_at = monotonic() + self.backoff

    def on_message(self, client, userdata, message):
        if not any(mqtt.topic_matches_sub(t, message.topic) for t in self.topics):
            return
        if len(message.payload) > MQTT_PAYLOAD_LIMIT:
            self.note("ignored a message of %d bytes on %s (limit %d)"
                      % (len(message.payload), message.topic, MQTT_PAYLOAD_LIMIT))
            return
        self.queue.append(message.payload.decode("utf-8", "replace"))

    def service(self):
        """Connect when not connected (with backoff), then handle network traffic."""
        if not MQTT_HOST:
            self.note("no broker configured: set COLC_MQTT_HOST or build with "
                      "-D MQTT_HOST=...")
            return
        if self.client is None:
            self.client = self.make_client()
        if not self.connected and monotonic() >= self.retry_at:
            try:
                self.client.connect(MQTT_HOST, MQTT_PORT, 30)
            except (OSError, ValueError) as exc:
                self.retry_at = monotonic() + self.backoff
                self.note("broker %s:%d unreachable (%s); retrying every %d s at most"
                          % (MQTT_HOST, MQTT_PORT, exc, MQTT_MAX_BACKOFF_S))
                self.backoff = min(self.backoff * 2, MQTT_MAX_BACKOFF_S)
                return
        self.poll()

    def poll(self):
        if self.client is not None:
            self.client.loop(0)

    def subscribe(self, topic):
        if topic not in self.topics:
            self.topics.append(topic)
            if self.connected:
                self.client.subscribe(topic)

    def publish(self, topic, message):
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


def ReadSensors():
    """Read the touch and ultrasonic sensors; Touching*() and Seeing*() report what was
    read here."""
    global touched, distance_cm
    touched = sensor(TouchSensor, TOUCH_PORT).is_pressed
    distance_cm = sensor(UltrasonicSensor, ULTRASONIC_PORT).distance_centimeters


def Touching():
    """True when the touch sensor was pressed at the last ReadSensors()."""
    return touched


def Delay(time):
    """Wait time milliseconds, leaving the motors as they are."""
    sleep(time / 1000.0)


def Log(text):
    """Print a line of text on the brick's console (stdout)."""
    print(text)


# Script Coordinator
rounds = 0


def setup():
    StartConnection()
    Subscribe("fleet/coordinator")


def loop():
    global rounds
    StartConnection()
    ReadSensors()
    if Touching():
        Publish("fleet/follower", "go")
        Delay(500)
    if ReceivedMessage("done"):
        rounds += 1
        if rounds > 0x7FFFFFFF:
            rounds = -0x80000000
        Log("follower done, round " + str(rounds))
        Publish("fleet/follower", "TurnRight")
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
