"""`colc bridge`: relays between a board's serial line and an MQTT broker.

A board without network hardware (the Uno Shield-Bot) speaks the line protocol of
docs/mqtt.md over its USB serial port; this bridge turns its `@mqtt sub/pub` lines
into MQTT subscriptions and publications, and answers each of its `@mqtt poll`
lines with the broker's state or one waiting message (`up`, `idle`, `down`, `msg`):
the board reads one line at a time, so its small serial buffer never overflows.
Every line carries a check (commonlang/messaging/line.py), so noise on the line is
dropped, never obeyed; every poll says what the board has (the last `up`, the last
message taken, how many topics), so a line lost to noise is sent again.
It reconnects on either side: the broker one attempt at a time with backoff (and
then subscribes again to everything the board asked for; see "broker side"
below), the serial port whenever it comes back. What
the board publishes while the broker is away is kept (up to OUTBOX_LIMIT messages,
the oldest dropped first) and sent on reconnection. Lines from the board that are
not protocol lines (its Log output) are passed to `show`.
"""

from __future__ import annotations

import random
import re
import select
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import unquote, urlsplit

from commonlang.messaging import broker_socket
from commonlang.messaging.line import PREFIX, escape, frame, unescape, unframe
from commonlang.messaging.topics import filter_problem, topic_problem

OUTBOX_LIMIT = 32
# the broker side's connection (docs/mqtt.md): seconds
CONNECT_TIMEOUT_S = 5.0      # an attempt that has no CONNACK by then has failed
MAX_BACKOFF_S = 30.0         # the longest wait between two attempts
STEADY_S = 10.0              # a connection this old resets the waits to 1 s
KEEPALIVE_S = 30
WAITING, OPENING, CONNECTING, CONNECTED = "waiting", "opening", "connecting", "connected"
STEP_BUDGET_S = 0.005        # what reading the broker's packets may take in one step
# the serial side (docs/mqtt.md, "Line protocol")
LINE_LIMIT = 108             # MQTT_LINE_LIMIT of ShieldBot1: the longest line the board takes
_CHECK_AT_END = re.compile(rb" \*[0-9A-F]{6}$")    # of a protocol line, maybe damaged
_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f]")
SEND_TRIES = 5               # a message the board has not taken after this many is dropped


def _poll_fields(text):
    """EPOCH TAKEN TOPICS of a poll, as ints; ValueError when they are not."""
    fields = text.split(" ")
    if len(fields) != 3 or not all(f.isdigit() for f in fields):
        raise ValueError(f"bad poll {text!r}")
    return tuple(int(f) for f in fields)


class BridgeError(Exception):
    """A problem with the bridge's own arguments (bad broker URL...)."""


@dataclass(frozen=True)
class BrokerAddress:
    host: str
    port: int = 1883
    username: str = ""
    password: str = ""
    # mqtts:// (docs/mqtt.md, "A broker in the cloud")
    tls: bool = False
    ca_file: str = ""            # the authorities to trust (empty: the system's)
    cert_file: str = ""          # a client certificate, and its key
    key_file: str = ""
    insecure: bool = False       # no check of the broker's certificate at all

    @property
    def url(self) -> str:
        return f"{'mqtts' if self.tls else 'mqtt'}://{self.host}:{self.port}"


def parse_broker(url: str, ca_file: str = "", cert_file: str = "", key_file: str = "",
                 insecure: bool = False) -> BrokerAddress:
    """mqtt[s]://[user[:password]@]host[:port] -> BrokerAddress; the TLS files
    and flag are for an mqtts:// URL only."""
    parts = urlsplit(url if "://" in url else f"mqtt://{url}")
    if parts.scheme not in ("mqtt", "tcp", "mqtts", "ssl"):
        raise BridgeError(f"broker URL must start with mqtt:// or mqtts://, "
                          f"not '{parts.scheme}://'")
    tls = parts.scheme in ("mqtts", "ssl")
    if not parts.hostname:
        raise BridgeError(f"no host in broker URL '{url}'")
    try:
        port = parts.port or (8883 if tls else 1883)
    except ValueError:
        raise BridgeError(f"bad port in broker URL '{url}'") from None
    if not tls and (ca_file or cert_file or key_file or insecure):
        raise BridgeError(f"a CA file, client certificate or --insecure is for TLS: "
                          f"use mqtts:// in '{url}'")
    if key_file and not cert_file:
        raise BridgeError("a client key needs its certificate (--cert-file)")
    for name in (ca_file, cert_file, key_file):
        if name and not Path(name).is_file():
            raise BridgeError(f"no such file: {name}")
    return BrokerAddress(parts.hostname, port, unquote(parts.username or ""),
                         unquote(parts.password or ""), tls, str(ca_file or ""),
                         str(cert_file or ""), str(key_file or ""), bool(insecure))


class Bridge:
    """One board, one broker. Call `step()` repeatedly (or `run()`)."""

    def __init__(self, port, broker: BrokerAddress, baud=115200, show=print,
                 topic_limit=31, payload_limit=32, open_serial=None, clock=time.monotonic,
                 mqtt_module=None) -> None:
        # mqtt_module: paho.mqtt.client, or what stands in for it (a fleet
        # simulation's network, sim/paho_standin.py)
        if mqtt_module is None:
            import paho.mqtt.client as mqtt
        else:
            mqtt = mqtt_module

        self.port_name = port
        self.baud = baud
        self.broker = broker
        self.show = show
        self.topic_limit = topic_limit
        self.payload_limit = payload_limit
        self.clock = clock
        self._open_serial = open_serial or self._default_open
        self.serial: Any = None        # a pyserial Serial while the port is open
        self.serial_retry_at = 0.0
        self.pending = b""
        self.topics: list[str] = []
        # board -> broker, while it is away: (topic, payload)
        self.outbox: deque[tuple[str, str]] = deque(maxlen=OUTBOX_LIMIT)
        # broker -> board, until it polls: (topic, payload)
        self.inbox: deque[tuple[str, str]] = deque(maxlen=OUTBOX_LIMIT)
        self.fresh = True      # the board must send its subscriptions again ('up')
        # the serial side's state (docs/mqtt.md): the board echoes `epoch` (from the
        # last 'up') and the sequence number of the last message it took in its polls
        self.epoch = random.randint(1, 65535)
        self.epoch_topics: set[str] = set()  # what the board subscribed to since that 'up'
        self.in_flight = None          # [seq, line, tries]: a message the board has not taken
        self.next_seq = random.randint(1, 255)
        self.broker_up = False
        self.broker_retry_at = 0.0
        self.broker_deadline = 0.0     # of the attempt under way (CONNECTING)
        self.failures = 0              # attempts or connections failed in a row
        self.connected_at = 0.0
        self.closing = False
        self.said: set[str] = set()
        self.mqtt = mqtt
        try:
            self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        except AttributeError:
            self.client = mqtt.Client()
        if broker.username:
            self.client.username_pw_set(broker.username, broker.password or None)
        self.client.on_connect = self._on_connect
        self.client.on_disconnect = self._on_disconnect
        self.client.on_message = self._on_message
        # a fleet simulation's network opens no socket (paho_standin.py)
        self.simulated = getattr(mqtt, "SIMULATED_NETWORK", False)
        self.tls = None if self.simulated else broker_socket.tls_context(broker)
        self.opening: broker_socket.BrokerSocket | None = None     # the attempt under way

    # ----- reporting ------------------------------------------------------------

    def note(self, text: str, once_key: str | None = None) -> None:
        key = once_key or text
        if key not in self.said:
            self.said.add(key)
            self.show(f"colc bridge: {text}")

    # ----- serial side -------------------------------------------------------------

    def _default_open(self, name, baud):
        import serial

        return serial.serial_for_url(name, baudrate=baud, timeout=0, write_timeout=1)

    def _ensure_serial(self) -> None:
        if self.serial is not None or self.clock() < self.serial_retry_at:
            return
        try:
            self.serial = self._open_serial(self.port_name, self.baud)
        except Exception as exc:  # pyserial raises SerialException / OSError
            self.serial_retry_at = self.clock() + 1.0
            self.note(f"cannot open serial port {self.port_name} ({exc}); retrying",
                      once_key="serial-open")
            return
        self.said.discard("serial-open")
        self.said.discard("serial-gone")
        self.show(f"colc bridge: serial port {self.port_name} open")
        self.pending = b""
        # a board plugged in (or reset) may be new to this bridge: the next poll
        # is answered 'up', and the board sends its subscriptions again
        self.fresh = True

    def _serial_gone(self, exc) -> None:
        self.note(f"serial port {self.port_name} is gone ({exc}); waiting for it",
                  once_key="serial-gone")
        try:
            self.serial.close()
        except Exception:
            pass
        self.serial = None
        self.serial_retry_at = self.clock() + 1.0

    def _to_board(self, body) -> None:
        if self.serial is None:
            return
        try:
            self.serial.write(frame(body))
        except Exception as exc:
            self._serial_gone(exc)

    def _serial_fds(self):
        try:
            return [self.serial.fileno()] if self.serial is not None else []
        except (AttributeError, OSError, ValueError):   # a serial line with no descriptor
            return []

    def _read_board(self) -> None:
        if self.serial is None:
            return
        try:
            data = self.serial.read(4096)
        except Exception as exc:
            self._serial_gone(exc)
            return
        if not data:
            return
        self.pending += data
        while b"\n" in self.pending:
            raw, self.pending = self.pending.split(b"\n", 1)
            self._board_line(raw.rstrip(b"\r"))
        if len(self.pending) > 4096:      # no newline for that long: only noise
            self.pending = self.pending[-LINE_LIMIT:]

    def _board_line(self, raw: bytes) -> None:
        """One line from the board: a protocol line starts at its marker, and what
        stands before the marker is noise; a line with neither the marker nor a
        line check at its end is the board's own."""
        if PREFIX.encode() not in raw and not _CHECK_AT_END.search(raw):
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError:
                text = None
            if text is None or _CONTROL.search(text):
                # what a program prints is text: these bytes are noise on the line
                self.note("ignored bytes on the serial line that are neither text nor "
                          "protocol lines (noise?)", once_key="noise")
            elif text:
                self.show(f"robot: {text}")
            return
        body, problem = unframe(raw)
        if problem == "damaged":
            self.note("ignored a damaged line from the board (noise on the serial line?); "
                      "further ones are ignored without a word", once_key="damaged")
            return
        if problem == "unframed":
            self.note("the board speaks an older line protocol (no checksums): build and "
                      "flash its program again with this colc", once_key="unframed")
            return
        verb, _, rest = body.partition(" ")
        try:
            if verb == "poll":
                self._answer_poll(*_poll_fields(rest))
            elif verb == "sub":
                self._subscribe(unescape(rest))
            elif verb == "pub":
                topic, _, payload = rest.partition(" ")
                self._publish(unescape(topic), unescape(payload))
            else:
                self.note(f"ignored an unknown line from the board: {body!r}")
        except ValueError as exc:
            self.note(f"ignored a malformed line from the board ({exc})")

    def _answer_poll(self, epoch, taken, topic_count) -> None:
        """Answer a poll: the board last saw 'up' `epoch`, last took message number
        `taken` and has `topic_count` subscriptions. One line: 'down', 'up EPOCH'
        (again while the board has not seen this one, or while some of its
        subscriptions did not arrive), one message (again until the board took
        it) or 'idle'."""
        if self.in_flight is not None and taken == self.in_flight[0]:
            self.in_flight = None                   # the board has it
        if not self.broker_up:
            self._to_board("down")
            return
        if self.fresh:
            self.fresh = False
            self.epoch = self.epoch % 65535 + 1
        if epoch != self.epoch or topic_count > len(self.epoch_topics):
            self.epoch_topics = set()             # the board now sends every one again
            self._to_board(f"up {self.epoch}")
            return
        message = self._next_message()
        self._to_board(message[1] if message else "idle")

    def _next_message(self):
        """The message to send now ([seq, line, tries]), or None."""
        if self.in_flight is not None:
            if self.in_flight[2] < SEND_TRIES:
                self.in_flight[2] += 1
                return self.in_flight
            self.note(f"dropped a message the board did not take after {SEND_TRIES} tries "
                      "(noise on the serial line?)", once_key="not-taken")
            self.in_flight = None
        while self.inbox:
            topic, payload = self.inbox.popleft()
            line = f"msg {self.next_seq} {escape(topic, topic=True)} {escape(payload)}"
            if len(frame(line)) - 1 > LINE_LIMIT:
                self.note(f"dropped a message on {topic}: longer than the board's line "
                          f"({LINE_LIMIT} bytes) once escaped")
                continue
            self.in_flight = [self.next_seq, line, 1]
            self.next_seq = self.next_seq % 255 + 1
            return self.in_flight
        return None

    def _subscribe(self, topic) -> None:
        self.epoch_topics.add(topic)       # counted even when ignored: it arrived
        problem = filter_problem(topic)
        if problem:
            # a topic the broker refuses would make it drop the bridge, again and again
            self.note(f"ignored the board's subscription to {topic!r}: {problem}")
            return
        if topic not in self.topics:
            self.topics.append(topic)
            if self.broker_up:
                self.client.subscribe(topic)

    def _publish(self, topic, payload) -> None:
        problem = topic_problem(topic)
        if problem:
            self.note(f"ignored the board's message on {topic!r}: {problem}")
            return
        if not self.broker_up:
            if len(self.outbox) == self.outbox.maxlen:
                self.note(f"no broker: kept the last {OUTBOX_LIMIT} messages, dropped older ones")
            self.outbox.append((topic, payload))
            return
        self.client.publish(topic, payload)

    # ----- broker side ------------------------------------------------------------
    # One attempt at a time. WAITING until broker_retry_at; then one connect()
    # (TCP and the CONNECT packet) and CONNECTING until the broker's CONNACK, or
    # CONNECT_TIMEOUT_S; then CONNECTED, which subscribes again to every topic and
    # sends the outbox. A refusal, a timeout or a lost connection means WAITING
    # for 1 s doubling up to MAX_BACKOFF_S, each wait up to 10 % longer at random
    # (robots and bridges that lost the same broker do not all come back at
    # once); the waits start from 1 s again once a connection has lasted STEADY_S,
    # so a broker that drops the bridge at once is not hammered. Every change of
    # state is one line.

    @property
    def broker_up(self) -> bool:
        return self.broker_state == CONNECTED

    @broker_up.setter
    def broker_up(self, up: bool) -> None:
        self.broker_state = CONNECTED if up else WAITING

    def _address(self) -> str:
        return f"{self.broker.host}:{self.broker.port}"

    def _broker_failed(self, why) -> None:
        """End an attempt or a connection, and wait before the next attempt."""
        self.broker_state = WAITING
        wait = min(2.0 ** min(self.failures, 16), MAX_BACKOFF_S) * random.uniform(1.0, 1.1)
        self.failures += 1
        self.broker_retry_at = self.clock() + wait
        self.show(f"colc bridge: {why}; retrying in {wait:.1f} s")
        try:
            self.client.disconnect()      # closes the attempt's socket, if any
        except Exception:
            pass
        if self.opening is not None:
            self.opening.close()
            self.opening = None

    def _on_connect(self, client, userdata, flags, reason, *rest) -> None:
        if self.broker_state != CONNECTING:
            return
        if int(getattr(reason, "value", reason)) != 0:
            self._broker_failed(f"the broker {self._address()} refused the connection: "
                                f"{str(reason).lower()}")
            return
        self.broker_state = CONNECTED
        self.connected_at = self.clock()
        # a topic the broker refuses would make it drop the bridge, again after
        # every reconnection: such a topic never reaches the broker
        for topic in list(self.topics):
            problem = filter_problem(topic)
            if problem:
                self.topics.remove(topic)
                self.note(f"ignored the subscription to {topic!r}: {problem}")
            else:
                client.subscribe(topic)
        kept = len(self.outbox)
        while self.outbox:
            topic, payload = self.outbox.popleft()
            problem = topic_problem(topic)
            if problem:
                self.note(f"ignored a message to publish on {topic!r}: {problem}")
            else:
                client.publish(topic, payload)
        self.show(f"colc bridge: connected to {self._address()} (subscribed to "
                  f"{len(self.topics)} topics, sent {kept} kept messages)")
        self.fresh = True

    def _on_disconnect(self, client, userdata, *rest) -> None:
        # in WAITING this is the end of an attempt that already failed
        if self.closing:
            return
        if self.broker_state == CONNECTED:
            self._broker_failed(f"lost the broker {self._address()}")
        elif self.broker_state == CONNECTING:
            # a TLS listener closes on a plain CONNECT without a word (mosquitto)
            hint = "" if self.broker.tls else ": is it a TLS port (mqtts://, usually 8883)?"
            self._broker_failed(f"the broker {self._address()} closed the connection "
                                f"without answering{hint}")

    def _on_message(self, client, userdata, message) -> None:
        topic = message.topic
        if not any(self.mqtt.topic_matches_sub(t, topic) for t in self.topics):
            return
        try:
            payload = message.payload.decode("utf-8")
        except UnicodeDecodeError:
            self.note(f"dropped a message on {topic}: not UTF-8 text")
            return
        if len(topic.encode()) > self.topic_limit or len(message.payload) > self.payload_limit:
            self.note(f"dropped a message on {topic}: longer than the board takes "
                      f"(topic {self.topic_limit}, payload {self.payload_limit} bytes)")
            return
        if len(self.inbox) == self.inbox.maxlen:
            # the board takes one message per poll: messages came faster than that
            self.note(f"more than {OUTBOX_LIMIT} messages waiting for the board: dropping "
                      "the oldest ones", once_key="inbox-full")
        self.inbox.append((topic, payload))

    def _ensure_broker(self) -> None:
        """Start an attempt when one is due, move its socket on, and give up one
        that got no answer in time (after reading what has arrived: step())."""
        now = self.clock()
        if self.broker_state == WAITING and now >= self.broker_retry_at:
            self.broker_deadline = now + CONNECT_TIMEOUT_S
            self.broker_state = OPENING
            if not self.simulated:
                try:
                    self.opening = broker_socket.BrokerSocket(
                        self.broker.host, self.broker.port, self.tls)
                except (OSError, ValueError) as exc:
                    self._broker_failed(f"broker {self._address()} unreachable ({exc})")
                    return
        if self.broker_state == OPENING:
            self._open()
        elif self.broker_state == CONNECTED and now - self.connected_at >= STEADY_S:
            self.failures = 0

    def _open(self) -> None:
        if self.opening is not None:
            try:
                if not self.opening.step():
                    return
            except (OSError, ValueError) as exc:     # ssl's errors among them
                problem = broker_socket.tls_problem(exc, self._address()) \
                    if self.broker.tls else None
                self._broker_failed(problem or f"broker {self._address()} unreachable ({exc})")
                return
            broker_socket.hand_to(self.client, self.opening.sock)
            self.opening = None
        self.broker_state = CONNECTING
        try:
            self.client.connect(self.broker.host, self.broker.port, KEEPALIVE_S)
        except (OSError, ValueError) as exc:
            self._broker_failed(f"broker {self._address()} unreachable ({exc})")

    def _read_broker(self, wait) -> None:
        """Every packet that has arrived, for up to STEP_BUDGET_S (a burst is
        drained by time, not a packet a step); then writes and keep-alive."""
        client = self.client
        if self.simulated:
            client.loop(wait)
            return
        if self.broker_state not in (CONNECTING, CONNECTED):
            fds = self._serial_fds()
            if fds:
                select.select(fds, [], [], wait)
            else:
                time.sleep(wait)
            return
        until = time.monotonic() + STEP_BUDGET_S
        sock = client.socket()
        if not broker_socket.readable(sock):
            # nothing yet: wait a little for the broker -- or the board, whose
            # polls must not wait for the broker's silence to end
            select.select([sock] + self._serial_fds(), [], [], wait)
        while self.broker_state in (CONNECTING, CONNECTED) and \
                broker_socket.readable(client.socket()):
            if client.loop_read() != 0 or time.monotonic() >= until:
                break
        if self.broker_state in (CONNECTING, CONNECTED):
            if client.want_write():
                client.loop_write()
            client.loop_misc()

    # ----- running ------------------------------------------------------------------

    def step(self, wait: float = 0.01) -> None:
        """Do one round of work on both sides."""
        self._ensure_serial()
        self._ensure_broker()
        self._read_board()
        try:
            self._read_broker(wait)
        except (OSError, ValueError):
            time.sleep(wait)
        # a deadline is looked at only after what has arrived was read
        if self.broker_state in (OPENING, CONNECTING) and self.clock() >= self.broker_deadline:
            self._broker_failed(f"no answer from the broker {self._address()} within "
                                f"{CONNECT_TIMEOUT_S:g} s")

    def run(self, duration: float | None = None) -> None:
        """Relay until `duration` seconds have passed (forever when None)."""
        end = None if duration is None else self.clock() + duration
        while end is None or self.clock() < end:
            self.step()

    def close(self) -> None:
        """Leave the broker (saying so when it was connected) and the serial port."""
        self.closing = True
        if self.broker_up:
            self.show(f"colc bridge: disconnected from {self._address()}")
        try:
            self.client.disconnect()
        except Exception:
            pass
        if self.serial is not None:
            self.serial.close()
