"""`colc bridge`: relays between a board's serial line and an MQTT broker.

A board without network hardware (the Uno Shield-Bot) speaks the line protocol of
docs/mqtt.md over its USB serial port; this bridge turns its `@mqtt sub/pub` lines
into MQTT subscriptions and publications, and answers each of its `@mqtt poll`
lines with the broker's state or one waiting message (`up`, `idle`, `down`, `msg`):
the board reads one line at a time, so its small serial buffer never overflows.
It reconnects on either side: the broker with backoff (and then subscribes again
to everything the board asked for), the serial port whenever it comes back. What
the board publishes while the broker is away is kept (up to OUTBOX_LIMIT messages,
the oldest dropped first) and sent on reconnection. Lines from the board that are
not protocol lines (its Log output) are passed to `show`.
"""

from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass
from urllib.parse import unquote, urlsplit

PREFIX = "@mqtt "
OUTBOX_LIMIT = 32
_ESCAPES = {"\\": "\\\\", "\n": "\\n", "\r": "\\r"}
_UNESCAPES = {"\\": "\\", "n": "\n", "r": "\r", "s": " "}


class BridgeError(Exception):
    """A problem with the bridge's own arguments (bad broker URL...)."""


@dataclass(frozen=True)
class BrokerAddress:
    host: str
    port: int = 1883
    username: str = ""
    password: str = ""


def parse_broker(url: str) -> BrokerAddress:
    """mqtt://[user[:password]@]host[:port] -> BrokerAddress."""
    parts = urlsplit(url if "://" in url else f"mqtt://{url}")
    if parts.scheme not in ("mqtt", "tcp"):
        raise BridgeError(f"broker URL must start with mqtt://, not '{parts.scheme}://'")
    if not parts.hostname:
        raise BridgeError(f"no host in broker URL '{url}'")
    try:
        port = parts.port or 1883
    except ValueError:
        raise BridgeError(f"bad port in broker URL '{url}'") from None
    return BrokerAddress(parts.hostname, port, unquote(parts.username or ""),
                         unquote(parts.password or ""))


def escape(text: str, topic: bool = False) -> str:
    """Escape a field of a protocol line (a space ends a topic field)."""
    out = "".join(_ESCAPES.get(ch, ch) for ch in text)
    return out.replace(" ", "\\s") if topic else out


def unescape(text: str) -> str:
    """Undo `escape`; ValueError on a malformed field."""
    out, i = [], 0
    while i < len(text):
        ch = text[i]
        if ch == "\\":
            if i + 1 >= len(text) or text[i + 1] not in _UNESCAPES:
                raise ValueError(f"bad escape in {text!r}")
            out.append(_UNESCAPES[text[i + 1]])
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)


class Bridge:
    """One board, one broker. Call `step()` repeatedly (or `run()`)."""

    def __init__(self, port, broker: BrokerAddress, baud=115200, show=print,
                 topic_limit=31, payload_limit=32, open_serial=None, clock=time.monotonic):
        import paho.mqtt.client as mqtt

        self.port_name = port
        self.baud = baud
        self.broker = broker
        self.show = show
        self.topic_limit = topic_limit
        self.payload_limit = payload_limit
        self.clock = clock
        self._open_serial = open_serial or self._default_open
        self.serial = None
        self.serial_retry_at = 0.0
        self.pending = b""
        self.topics = []
        self.outbox = deque(maxlen=OUTBOX_LIMIT)      # board -> broker, while it is away
        self.inbox = deque(maxlen=OUTBOX_LIMIT)       # broker -> board, until it polls
        self.fresh = True      # the board must send its subscriptions again ('up')
        self.broker_up = False
        self.broker_retry_at = 0.0
        self.backoff = 1.0
        self.said = set()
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

    # ----- reporting ------------------------------------------------------------

    def note(self, text, once_key=None):
        key = once_key or text
        if key not in self.said:
            self.said.add(key)
            self.show(f"colc bridge: {text}")

    # ----- serial side -------------------------------------------------------------

    def _default_open(self, name, baud):
        import serial

        return serial.serial_for_url(name, baudrate=baud, timeout=0, write_timeout=1)

    def _ensure_serial(self):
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

    def _serial_gone(self, exc):
        self.note(f"serial port {self.port_name} is gone ({exc}); waiting for it",
                  once_key="serial-gone")
        try:
            self.serial.close()
        except Exception:
            pass
        self.serial = None
        self.serial_retry_at = self.clock() + 1.0

    def _to_board(self, line):
        if self.serial is None:
            return
        try:
            self.serial.write((PREFIX + line + "\n").encode("utf-8"))
        except Exception as exc:
            self._serial_gone(exc)

    def _read_board(self):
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
            self._board_line(raw.rstrip(b"\r").decode("utf-8", "replace"))

    def _board_line(self, line):
        if not line.startswith(PREFIX):
            if line:
                self.show(f"robot: {line}")
            return
        verb, _, rest = line[len(PREFIX):].partition(" ")
        try:
            if verb == "poll":
                self._answer_poll()
            elif verb == "sub":
                self._subscribe(unescape(rest))
            elif verb == "pub":
                topic, _, payload = rest.partition(" ")
                self._publish(unescape(topic), unescape(payload))
            else:
                self.note(f"ignored an unknown line from the board: {line!r}")
        except ValueError as exc:
            self.note(f"ignored a malformed line from the board ({exc})")

    def _answer_poll(self):
        if not self.broker_up:
            self._to_board("down")
        elif self.fresh:
            self.fresh = False
            self._to_board("up")
        elif self.inbox:
            topic, payload = self.inbox.popleft()
            self._to_board(f"msg {escape(topic, topic=True)} {escape(payload)}")
        else:
            self._to_board("idle")

    def _subscribe(self, topic):
        if topic not in self.topics:
            self.topics.append(topic)
            if self.broker_up:
                self.client.subscribe(topic)

    def _publish(self, topic, payload):
        if not self.broker_up:
            if len(self.outbox) == self.outbox.maxlen:
                self.note(f"no broker: kept the last {OUTBOX_LIMIT} messages, dropped older ones")
            self.outbox.append((topic, payload))
            return
        self.client.publish(topic, payload)

    # ----- broker side ------------------------------------------------------------

    def _on_connect(self, client, userdata, flags, reason, *rest):
        if int(getattr(reason, "value", reason)) != 0:
            self.note(f"the broker refused the connection ({reason})")
            return
        self.broker_up = True
        self.backoff = 1.0
        self.said.discard("broker-down")
        self.show(f"colc bridge: connected to {self.broker.host}:{self.broker.port}")
        for topic in self.topics:
            client.subscribe(topic)
        while self.outbox:
            client.publish(*self.outbox.popleft())
        self.fresh = True

    def _on_disconnect(self, client, userdata, *rest):
        if self.broker_up:
            self.show("colc bridge: lost the broker; reconnecting")
        self.broker_up = False
        self.broker_retry_at = self.clock() + self.backoff

    def _on_message(self, client, userdata, message):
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
            self.note(f"the board is not polling: kept the last {OUTBOX_LIMIT} messages")
        self.inbox.append((topic, payload))

    def _ensure_broker(self):
        if self.broker_up or self.clock() < self.broker_retry_at:
            return
        try:
            self.client.connect(self.broker.host, self.broker.port, 30)
        except (OSError, ValueError) as exc:
            self.broker_retry_at = self.clock() + self.backoff
            self.note(f"broker {self.broker.host}:{self.broker.port} unreachable ({exc}); "
                      "retrying", once_key="broker-down")
            self.backoff = min(self.backoff * 2, 30.0)

    # ----- running ------------------------------------------------------------------

    def step(self, wait=0.01):
        """Do one round of work on both sides."""
        self._ensure_serial()
        self._ensure_broker()
        self._read_board()
        try:
            status = self.client.loop(wait)
        except (OSError, ValueError):
            status = -1
        if status != 0:
            time.sleep(wait)  # no connection: loop() returned at once

    def run(self, duration=None):
        """Relay until `duration` seconds have passed (forever when None)."""
        end = None if duration is None else self.clock() + duration
        while end is None or self.clock() < end:
            self.step()

    def close(self):
        try:
            self.client.disconnect()
        except Exception:
            pass
        if self.serial is not None:
            self.serial.close()
