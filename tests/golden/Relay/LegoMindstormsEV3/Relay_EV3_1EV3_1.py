#!/usr/bin/env python3
# generated from Relay.commonlang by colc 0.1.0 for (LegoMindstormsEV3, EV3_1) -- do not edit
import os
import errno
import select
import socket
import ssl
import sys
from collections import deque
from time import monotonic, sleep
from random import uniform
from time import perf_counter
from ev3dev2.motor import MoveTank, SpeedPercent
from ev3dev2.sensor.lego import TouchSensor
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
MQTT_TLS = os.environ.get("COLC_MQTT_TLS", "false").lower() in ("1", "true", "yes")
MQTT_CA_FILE = os.environ.get("COLC_MQTT_CA_FILE", "")
MQTT_CERT_FILE = os.environ.get("COLC_MQTT_CERT_FILE", "")
MQTT_KEY_FILE = os.environ.get("COLC_MQTT_KEY_FILE", "")
MQTT_TLS_INSECURE = os.environ.get("COLC_MQTT_TLS_INSECURE", "false").lower() in ("1", "true", "yes")

# Robot kind LegoMindstormsEV3
# Devices, opened on first use; sensor values as of the last ReadSensors().
_tank = None
_devices = {}
touched = False
distance_cm = 255


def _wrap(n):
    # CommonLang ints are 32-bit two's complement on every robot: wrap around
    return ((n + 0x80000000) & 0xFFFFFFFF) - 0x80000000


def tank():
    global _tank
    if _tank is None:
        _tank = MoveTank(LEFT_MOTOR_PORT, RIGHT_MOTOR_PORT)
    return _tank


def sensor(kind, port):
    if port not in _devices:
        _devices[port] = kind(port)
    return _devices[port]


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


# colc's MQTT service (docs/runtime.md, docs/mqtt.md): the link to the broker,
# stepped from every wait point through _services, never blocking for more than
# its budget. Sockets are non-blocking from the TCP connect on (the TLS handshake
# too); paho-mqtt (1.x on the brick's Python 3.5, 2.x elsewhere) only frames the
# packets, on the socket this service opened. A robot kind that uses it imports
# errno, select, socket, ssl, deque, perf_counter, uniform, sys and paho.mqtt.client
# as mqtt, and declares the MQTT_* parameters and settings of docs/mqtt.md.


class MqttNameLookup(object):
    """A broker's host name looked up on a thread of its own: getaddrinfo can wait
    seconds for a DNS server that does not answer, and nothing may hold up the
    robot's loop. There is one lookup at a time: an attempt that timed out leaves
    its lookup running, and the next attempt of the same host takes its answer
    instead of starting another thread."""

    running = None          # the lookup in flight, if any

    def __init__(self, host, port):
        import threading

        self.host, self.port, self.answer, self.problem = host, port, None, None
        self.thread = threading.Thread(target=self.look_up)
        self.thread.daemon = True       # a robot that stops does not wait for DNS
        self.thread.start()

    def look_up(self):
        try:
            self.answer = socket.getaddrinfo(self.host, self.port, 0, socket.SOCK_STREAM)[0]
        except (OSError, UnicodeError) as exc:
            self.problem = exc

    @classmethod
    def of(cls, host, port):
        running = cls.running
        if running is None or (running.host, running.port) != (host, port) or \
                not running.thread.is_alive() and running.problem is not None:
            cls.running = running = cls(host, port)
        return running

    def address(self):
        """(family, type, proto, canonname, sockaddr) once known, else None; raises
        what the lookup raised."""
        if self.thread.is_alive():
            return None
        if MqttNameLookup.running is self:
            MqttNameLookup.running = None
        if self.problem is not None:
            raise OSError("the broker's name %s cannot be looked up: %s"
                          % (self.host, self.problem))
        return self.answer


class MqttConnection(object):
    """One connection attempt's socket, opened without blocking: the name lookup
    (on its own thread, unless the host is an address), TCP, then the TLS handshake
    when the broker URL is mqtts://. step() says whether it is ready; it raises
    OSError (or ssl.SSLError) naming what failed."""

    def __init__(self, host, port, tls):
        self.host, self.tls, self.sock, self.lookup = host, tls, None, None
        try:
            # an address is no lookup: getaddrinfo answers at once
            self.connect(socket.getaddrinfo(host, port, 0, socket.SOCK_STREAM, 0,
                                            socket.AI_NUMERICHOST)[0])
        except socket.gaierror:
            self.lookup = MqttNameLookup.of(host, port)
            self.stage = "lookup"

    def connect(self, found):
        family, kind, proto, _, address = found
        self.sock = socket.socket(family, kind, proto)
        self.sock.setblocking(False)
        code = self.sock.connect_ex(address)
        if code not in (0, errno.EINPROGRESS, errno.EWOULDBLOCK, errno.EALREADY):
            self.close()
            raise OSError(code, os.strerror(code))
        self.stage = "tcp"

    def step(self):
        if self.stage == "lookup":
            found = self.lookup.address()
            if found is None:
                return False
            self.connect(found)
        if self.stage == "tcp":
            if not select.select([], [self.sock], [], 0)[1]:
                return False
            code = self.sock.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR)
            if code:
                raise OSError(code, os.strerror(code))
            if self.tls is None:
                self.stage = "ready"
                return True
            self.sock = self.tls.wrap_socket(self.sock, server_hostname=self.host,
                                             do_handshake_on_connect=False)
            self.stage = "tls"
        if self.stage == "tls":
            try:
                self.sock.do_handshake()
            except (ssl.SSLWantReadError, ssl.SSLWantWriteError):
                return False
            self.stage = "ready"
        return True

    def close(self):
        if self.sock is None:
            return
        try:
            self.sock.close()
        except OSError:
            pass


class MqttStream(object):
    """The connection's socket as paho sees it: reads come from a buffer filled up
    to 64 KB at a time, so a burst costs a system call per 64 KB, not three a
    packet (paho reads a packet's header a byte at a time)."""

    def __init__(self, sock):
        self.sock = sock
        self.data = b""
        self.at = 0

    def recv(self, size, flags=0):
        if self.at >= len(self.data):
            if flags:
                return self.sock.recv(size, flags)
            data = self.sock.recv(65536)     # BlockingIOError when nothing came
            if not data:
                return data
            self.data, self.at = data, 0
        piece = self.data[self.at:self.at + size]
        if not flags:
            self.at += len(piece)
        return piece

    def readable(self):
        """Whether a read would find something (TLS may hold decrypted bytes)."""
        if self.at < len(self.data):
            return True
        if getattr(self.sock, "pending", None) and self.sock.pending():
            return True
        return bool(select.select([self.sock], [], [], 0)[0])

    def __getattr__(self, name):
        return getattr(self.sock, name)


def mqtt_broker_url(text, port):
    """(host, port, tls) of MQTT_HOST: a host name or address (MQTT_PORT; TLS
    when MQTT_TLS is set), or a URL mqtt://host[:port] or mqtts://host[:port]."""
    tls = MQTT_TLS
    for scheme, secure, default in (("mqtt://", False, 1883), ("mqtts://", True, 8883)):
        if text.startswith(scheme):
            text, tls = text[len(scheme):].rstrip("/"), secure
            if port == 1883:
                port = default
            break
    host, colon, number = text.rpartition(":")
    if colon and number.isdigit() and "]" not in number:
        text, port = host, int(number)
    return text.strip("[]"), port, tls


def mqtt_tls_problem(exc, broker):
    """What a failed TLS handshake means, in words (None when not a TLS error)."""
    message = str(exc)
    detail = getattr(exc, "verify_message", None) or message
    # OpenSSL's X509_V_ERR_HOSTNAME_MISMATCH and _IP_ADDRESS_MISMATCH; before
    # Python 3.7 a mismatch is a CertificateError ("doesn't match") of its own
    if getattr(exc, "verify_code", None) in (62, 64) or "doesn't match" in message:
        return "the certificate of the broker %s is not for that host name (%s)" % (
            broker, detail)
    if "CERTIFICATE_VERIFY_FAILED" in message:
        return ("the certificate of the broker %s is not trusted (%s; MQTT_CA_FILE "
                "names the authority that signed it)" % (broker, detail))
    if "WRONG_VERSION_NUMBER" in message or "UNEXPECTED_EOF" in message or \
            "EOF occurred" in message or isinstance(exc, (ssl.SSLEOFError, ConnectionResetError)):
        return ("the broker %s did not answer the TLS handshake: is it a plain MQTT "
                "port (mqtt://, usually 1883)?" % broker)
    if isinstance(exc, ssl.SSLError):
        return "TLS with the broker %s failed (%s)" % (broker, message)
    return None


class MqttLink(object):
    """The robot's connection to its MQTT broker: one attempt at a time.

    step(budget) drives a small state machine. WAITING until retry_at; then one
    attempt: OPENING while the socket connects (and its TLS handshake runs),
    CONNECTING once paho has sent CONNECT, until the broker's CONNACK arrives;
    then CONNECTED, which subscribes again to every topic (the session is clean)
    and sends what was kept. An attempt gives up after MQTT_CONNECT_TIMEOUT_S of
    real silence: each step reads what has arrived before it looks at the
    deadline, and time the link was not served (a native body that blocked)
    does not count. A refusal, a timeout or a lost connection means WAITING
    again, for 1 s doubling up to MQTT_MAX_BACKOFF_S, each wait up to 10 %
    longer at random so that robots that lost the same broker do not come back
    all at once; the waits start again from 1 s once a connection has lasted
    STEADY_S. Every change of state is one line on stderr. Its times come from
    perf_counter(): on the robot the system's monotonic clock, in colc sim the
    virtual one (the network is simulated there too).

    Received messages on subscribed topics wait in a queue of MQTT_QUEUE_LIMIT;
    when it is full the oldest is dropped and counted (`dropped_in`), and one
    note says so. Each step reads every packet that has arrived, until its
    budget is spent, so a burst is drained by time, not a packet a step. What
    the robot publishes while not connected waits too (up to MQTT_QUEUE_LIMIT,
    the oldest dropped and counted in `dropped_out`). A topic the broker would
    refuse (and drop the robot for) is ignored with one note.
    """

    WAITING, OPENING, CONNECTING, CONNECTED = "waiting", "opening", "connecting", "connected"
    STEADY_S = 10.0
    KEEPALIVE_S = 30
    # a pause between two steps longer than this was the robot busy, not the broker
    UNSERVED_S = 0.25
    # CONNACK return codes of MQTT 3.1.1 (paho 1.x passes the number)
    REFUSALS = {1: "unacceptable protocol version", 2: "client id rejected",
                3: "server unavailable", 4: "bad user name or password",
                5: "not authorised"}

    def __init__(self):
        self.host, self.port, tls = mqtt_broker_url(MQTT_HOST, MQTT_PORT)
        self.tls = None
        self.client = None
        self.connection = None
        self.state = self.WAITING
        self.topics = []
        self.queue = deque()
        self.outbox = deque()
        self.dropped_in = self.dropped_out = 0
        self.retry_at = 0.0
        self.deadline = 0.0
        self.last_step = None
        self.failures = 0
        self.connected_at = 0.0
        self.said = set()
        self.simulated = getattr(mqtt, "SIMULATED_NETWORK", False)
        if tls and not self.simulated:
            self.tls = self.tls_context()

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
        return "%s:%d" % (self.host, self.port)

    def tls_context(self):
        """The TLS settings: MQTT_CA_FILE (else the system's authorities), a
        client certificate and key, MQTT_TLS_INSECURE to skip every check (a
        self-signed test broker only)."""
        context = ssl.create_default_context(cafile=MQTT_CA_FILE or None)
        if MQTT_CERT_FILE:
            context.load_cert_chain(MQTT_CERT_FILE, MQTT_KEY_FILE or None)
        if MQTT_TLS_INSECURE:
            context.check_hostname = False
            context.verify_mode = ssl.CERT_NONE
            self.note("TLS without checking the broker's certificate (MQTT_TLS_INSECURE)")
        return context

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
        """StartConnection(): one step, with the usual budget."""
        self.step(SERVICE_BUDGET_S)

    def step(self, budget):
        """One bounded step: the connection's next move, then what arrived and
        what waits to be sent, until budget seconds have passed."""
        if not MQTT_HOST:
            self.note("no broker configured: set COLC_MQTT_HOST or build with "
                      "-D MQTT_HOST=...")
            return
        now = perf_counter()
        if self.last_step is not None and now - self.last_step > self.UNSERVED_S:
            self.deadline += now - self.last_step      # not listening: not silence
        self.last_step = now
        if self.client is None:
            self.client = self.make_client()
        if self.state == self.WAITING and now >= self.retry_at:
            self.attempt()
        if self.state == self.OPENING:
            self.open()
        if self.state in (self.CONNECTING, self.CONNECTED):
            self.pump(now + budget)
        if self.state in (self.OPENING, self.CONNECTING) and perf_counter() >= self.deadline:
            if self.connection is not None and self.connection.stage == "lookup":
                self.fail("the broker's name %s was not looked up within %d s (DNS)"
                          % (self.host, MQTT_CONNECT_TIMEOUT_S))
            else:
                self.fail("no answer from the broker %s within %d s"
                          % (self.broker(), MQTT_CONNECT_TIMEOUT_S))
        elif self.state == self.CONNECTED and now - self.connected_at >= self.STEADY_S:
            self.failures = 0

    def attempt(self):
        self.deadline = perf_counter() + MQTT_CONNECT_TIMEOUT_S
        if self.simulated:
            self.connection = None      # colc sim: the network is the stand-in's
            self.state = self.OPENING
            return
        try:
            self.connection = MqttConnection(self.host, self.port, self.tls)
        except (OSError, ValueError) as exc:
            self.fail("cannot reach the broker %s (%s)" % (self.broker(), exc))
            return
        self.state = self.OPENING

    def open(self):
        """The socket's next step; once it is ready paho sends CONNECT on it."""
        if self.connection is not None:
            try:
                if not self.connection.step():
                    return
            except (OSError, ValueError) as exc:       # ssl's errors among them
                self.connection.close()
                problem = mqtt_tls_problem(exc, self.broker()) if self.tls else None
                self.fail(problem or "cannot reach the broker %s (%s)" % (self.broker(), exc))
                return
            sock = MqttStream(self.connection.sock)
            # paho opens its socket in this one method (1.x and 2.x): hand it ours
            self.client._create_socket_connection = lambda: sock
        self.state = self.CONNECTING
        try:
            self.client.connect(self.host, self.port, self.KEEPALIVE_S)
        except (OSError, ValueError) as exc:
            self.fail("cannot reach the broker %s (%s)" % (self.broker(), exc))

    def readable(self):
        sock = self.client.socket()
        return sock is not None and sock.readable()

    def pump(self, until):
        """Every packet that has arrived, until `until`; then the writes and
        paho's keep-alive."""
        client = self.client
        if self.simulated:
            client.loop(0)
            return
        if self.state == self.CONNECTING and self.tls is None and self.readable():
            self.check_plain_answer()
        while self.state in (self.CONNECTING, self.CONNECTED) and self.readable():
            if client.loop_read() != 0 or perf_counter() >= until:
                break
        if self.state in (self.CONNECTING, self.CONNECTED):
            if client.want_write():
                client.loop_write()
            client.loop_misc()

    def poll(self):
        """What has arrived, without the connection's next move."""
        if self.client is not None and self.state in (self.CONNECTING, self.CONNECTED):
            self.pump(perf_counter() + SERVICE_BUDGET_S)

    def check_plain_answer(self):
        """A TLS port answers a plain CONNECT with a TLS record (an alert, 0x15)."""
        try:
            first = self.client.socket().recv(1, socket.MSG_PEEK)
        except OSError:
            return
        if first in (b"\x15", b"\x16"):
            self.fail("the broker %s answered with TLS: use mqtts:// (usually port 8883)"
                      % self.broker())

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
        if self.connection is not None:
            self.connection.close()
            self.connection = None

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
            # a TLS listener closes on a plain CONNECT without a word (mosquitto)
            hint = "" if self.tls else ": is it a TLS port (mqtts://, usually 8883)?"
            self.fail("the broker %s closed the connection without answering%s"
                      % (self.broker(), hint))

    def on_message(self, client, userdata, message):
        if not any(mqtt.topic_matches_sub(t, message.topic) for t in self.topics):
            return
        if len(message.payload) > MQTT_PAYLOAD_LIMIT:
            self.note("ignored a message of %d bytes on %s (limit %d)"
                      % (len(message.payload), message.topic, MQTT_PAYLOAD_LIMIT))
            return
        if len(self.queue) >= MQTT_QUEUE_LIMIT:
            self.queue.popleft()
            self.dropped_in += 1
            self.note("the queue of received messages is full (%d): dropping the "
                      "oldest (counted in dropped_in)" % MQTT_QUEUE_LIMIT)
        self.queue.append(message.payload.decode("utf-8", "replace"))

    @staticmethod
    def topic_problem(topic, wildcards):
        """Why the broker would refuse topic (a subscription filter when
        wildcards is true) and drop the robot for it; None when it is fine.
        The rules of commonlang/messaging/topics.py, which colc check applies
        to constant topics, plus mosquitto's 200 levels."""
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
            if len(self.outbox) >= MQTT_QUEUE_LIMIT:
                self.outbox.popleft()
                self.dropped_out += 1
            self.outbox.append((topic, message))
            return
        self.client.publish(topic, message)

    def take(self, message):
        self.step(0.0)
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
        _services.append(_mqtt_link.step)
    return _mqtt_link



# colc's service layer (docs/runtime.md): work that goes on while the behaviour
# runs -- the MQTT link, for one -- registers a step in _services, and every wait
# point of the program (a drive's wait, Delay, Idle, between loop() passes) runs
# those steps, each within SERVICE_BUDGET_S, at least every SERVICE_SLICE_S.
# A program without a service sleeps its waits whole, as it always did.
_services = []
SERVICE_SLICE_S = 0.005
SERVICE_BUDGET_S = 0.003


def service(budget=SERVICE_BUDGET_S):
    """One bounded step of every service: each stops its work once budget
    seconds have passed (after at least one packet)."""
    for step in _services:
        step(budget)


def wait_until(deadline):
    """Wait until monotonic() reaches deadline (at once when it has), serving
    the services meanwhile; a step never runs past the deadline's budget, so a
    wait still ends on time (docs/language.md#time)."""
    left = deadline - monotonic()
    if not _services:
        if left > 0:
            sleep(left)
        return
    while True:
        service(min(SERVICE_BUDGET_S, max(left, 0.0)))
        left = deadline - monotonic()
        if left <= 0:
            return
        sleep(min(left, SERVICE_SLICE_S))
        left = deadline - monotonic()
        if left <= 0:
            return



def GoTo(origin, destination):
    """Drive from room origin to room destination (a leg of a second); false when a bump
    on the way blocked it."""
    # a second forward, looking at the touch sensor every 20 ms: a bump means
    # the way is blocked, so back off and report the failure
    end = monotonic() + 1.0
    tank().on(SpeedPercent(DRIVE_SPEED_PERCENT), SpeedPercent(DRIVE_SPEED_PERCENT))
    while monotonic() < end:
        if sensor(TouchSensor, TOUCH_PORT).is_pressed:
            drive(-DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, 300)
            return False
        wait_until(min(monotonic() + 0.02, end))
    tank().off(brake=True)
    return True


def PickUp(item, room):
    """Pick item up from the floor of room."""
    tank().off(brake=True)
    wait_until(monotonic() + 0.2)


def PutDown(item, room):
    """Put the carried item down in room."""
    tank().off(brake=True)
    wait_until(monotonic() + 0.2)


def Idle(time):
    """Stand still, motors braked, for time milliseconds."""
    end = monotonic() + time / 1000.0
    if time > 0:
        tank().off(brake=True)
        wait_until(end)


def Log(text):
    """Print a line of text on the brick's console (stdout)."""
    print(text)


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


def Delay(time):
    """Wait time milliseconds, leaving the motors as they are."""
    if time > 0:
        wait_until(monotonic() + time / 1000.0)


# Script Relay_EV3_1
errands = 0
colc_team_tick = 0
colc_team_round_1 = 0
colc_team_failed_1 = False
colc_team_failed_by_1 = 0
colc_team_got_1_1 = False
colc_team_told_1_ShieldBot1 = 0


def setup():
    colc_team_connect()


def loop():
    global errands
    colc_team_serve()
    if errands == 0:
        colc_team_achieve_1()
        errands += 1
        if errands > 0x7FFFFFFF:
            errands = -0x80000000
    Idle(1000)


def colc_team_connect():
    StartConnection()
    Subscribe("colc/relay/ev3_1")


def colc_team_serve():
    global colc_team_failed_1, colc_team_failed_by_1, colc_team_got_1_1, colc_team_tick
    global colc_team_told_1_ShieldBot1
    StartConnection()
    colc_team_tick = _wrap(colc_team_tick + 1)
    colc_team_again = colc_team_tick >= 10
    if colc_team_again:
        colc_team_tick = 0
    while ReceivedMessage("g1handover1#" + str(colc_team_round_1)):
        colc_team_got_1_1 = True
        Publish("colc/relay/shieldbot1", "g1handover1#" + str(colc_team_round_1) + "ok")
    while ReceivedMessage("g1handover1#" + str(_wrap(colc_team_round_1 - 1))):
        Publish("colc/relay/shieldbot1", "g1handover1#" + str(_wrap(colc_team_round_1 - 1)) + "ok")
    while ReceivedMessage("g1fail:ShieldBot1:EV3_1#" + str(colc_team_round_1)):
        colc_team_failed_1 = True
        colc_team_failed_by_1 = 1
        Publish("colc/relay/shieldbot1", "g1fail:ShieldBot1:EV3_1#" + str(colc_team_round_1) + "ok")
    while ReceivedMessage("g1fail:ShieldBot1:EV3_1#" + str(_wrap(colc_team_round_1 - 1))):
        Publish("colc/relay/shieldbot1", "g1fail:ShieldBot1:EV3_1#" + str(_wrap(colc_team_round_1 - 1)) + "ok")
    while ReceivedMessage("g1fail:EV3_1:ShieldBot1#" + str(colc_team_round_1) + "ok"):
        colc_team_told_1_ShieldBot1 = 2
    if colc_team_again and colc_team_told_1_ShieldBot1 == 1:
        Publish("colc/relay/shieldbot1", "g1fail:EV3_1:ShieldBot1#" + str(colc_team_round_1))


def colc_team_achieve_1():
    global colc_team_failed_1, colc_team_got_1_1, colc_team_round_1, colc_team_told_1_ShieldBot1
    colc_team_round_1 = _wrap(colc_team_round_1 + 1)
    colc_team_failed_1 = False
    colc_team_got_1_1 = False
    colc_team_told_1_ShieldBot1 = 0
    colc_team_serve()
    if colc_team_failed_1:
        colc_team_stop_1()
        return
    if not GoTo(2, 1):
        Log("colc team: GoTo(office, kitchen) failed; goal 1 given up, telling ShieldBot1")
        colc_team_fail_1()
        return
    colc_team_serve()
    while not colc_team_got_1_1 and not colc_team_failed_1:
        Delay(20)
        colc_team_serve()
    if colc_team_failed_1:
        colc_team_stop_1()
        return
    PickUp(3, 1)
    colc_team_serve()
    if colc_team_failed_1:
        colc_team_stop_1()
        return
    if not GoTo(1, 2):
        Log("colc team: GoTo(kitchen, office) failed; goal 1 given up, telling ShieldBot1")
        colc_team_fail_1()
        return
    colc_team_serve()
    if colc_team_failed_1:
        colc_team_stop_1()
        return
    PutDown(3, 2)
    colc_team_finish_1()


def colc_team_finish_1():
    while colc_team_told_1_ShieldBot1 == 1:
        Delay(20)
        colc_team_serve()


def colc_team_fail_1():
    global colc_team_failed_1, colc_team_told_1_ShieldBot1
    colc_team_failed_1 = True
    colc_team_told_1_ShieldBot1 = 1
    Publish("colc/relay/shieldbot1", "g1fail:EV3_1:ShieldBot1#" + str(colc_team_round_1))
    colc_team_finish_1()


def colc_team_stop_1():
    if colc_team_failed_by_1 == 1:
        Log("colc team: ShieldBot1 failed a step; goal 1 stopped")
    colc_team_finish_1()


def main():
    setup()
    try:
        while True:
            loop()
            service()     # the service layer between passes (docs/runtime.md)
    except KeyboardInterrupt:
        pass
    finally:
        # never leave the motors running when the program ends
        if _tank is not None:
            _tank.off()


if __name__ == "__main__":
    main()
