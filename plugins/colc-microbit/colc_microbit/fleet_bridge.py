"""`colc bridge` inside a simulated fleet, for a micro:bit program on CPython
(sim_runner.py): the program's protocol lines ("@mqtt poll/sub/pub", docs/mqtt.md)
become the fleet's MQTT traffic through the lockstep link (python_runner.FleetLink,
the network the paho stand-in uses for the EV3), and each poll is answered as the
real bridge answers it (`up EPOCH`, `idle`, `down`, `msg NUMBER TOPIC PAYLOAD`),
on the board's serial input (microbit_standin.Uart). Lines that are not protocol
lines are the program's console, as on the real serial line."""

from commonlang.platform.serial_line import escape, frame, unescape, unframe


class FleetBridge:
    """The bridge between the program's serial line and the fleet's broker."""

    def __init__(self, link, board) -> None:
        self.link, self.board = link, board
        self.connected = self.asked = False
        self.epoch = 0
        self.messages: list[tuple[int, str, str]] = []     # (number, topic, payload) not yet taken
        self.number = 0
        self.radio = None           # the micro:bit's radio in the fleet (FleetRadio)

    def handle(self, line: str) -> bool:
        """True when `line` (printed by the program) was a protocol line."""
        if "@mqtt " not in line:
            return False
        body, problem = unframe(line.encode("utf-8"))
        if problem is None:
            verb, _, rest = body.partition(" ")
            if verb == "poll":
                self._poll(*(int(n) for n in rest.split(" ")))
            elif verb == "sub":
                self.link.send("subscribe", unescape(rest))
            elif verb == "pub":
                topic, _, payload = rest.partition(" ")
                self.link.send("publish", unescape(topic), unescape(payload))
        return True

    def connect(self) -> None:
        """Ask the fleet's broker for the connection once (the program's first poll,
        or the radio's first use)."""
        if not self.asked:
            self.asked = True
            self.link.send("connect")

    def pump(self) -> None:
        """What the network delivered by now: the bridge's messages, and radio
        messages for the radio (FleetRadio)."""
        for delivery in self.link.due():
            if delivery[0] == "connack":
                self.connected, self.epoch = True, self.epoch + 1
                if self.radio is not None:
                    self.radio.linked()
            elif delivery[0] == "message":
                if self.radio is not None and self.radio.takes(delivery[1], delivery[2]):
                    continue
                self.number = self.number % 255 + 1
                self.messages.append((self.number, delivery[1], delivery[2]))
            elif delivery[0] == "disconnect":
                self.connected = False

    def _poll(self, epoch, taken, topics):
        self.connect()
        self.pump()
        self.messages = [m for m in self.messages if m[0] != taken]
        if not self.connected:
            answer = "down"
        elif epoch != self.epoch:
            answer = f"up {self.epoch}"
        elif self.messages:
            number, topic, payload = self.messages[0]
            answer = f"msg {number} {escape(topic, topic=True)} {escape(payload)}"
        else:
            answer = "idle"
        self.board.uart_in += frame(answer)


# radio traffic among the fleet's micro:bits: MQTT on topics no user topic filter
# matches ('#' and '+' never match a topic that starts with '$')
RADIO_TOPIC = "$radio"


class FleetRadio:
    """The micro:bit's radio in `colc sim --fleet`: what one micro:bit sends in its
    group, every other micro:bit of the fleet in that group receives, after the
    fleet network's latency and loss of the sender's and the receiver's links (the
    real radio's range and interference are not modelled). It goes through the
    fleet's virtual broker on the sender's own topic, RADIO_TOPIC/GROUP/SENDER, so
    that a micro:bit does not hear itself (the trace shows the broker's copy to the
    sender all the same). A message sent before the robot's link to the fleet is up
    (some 20 simulated milliseconds after its first use of the radio) is kept, and
    sent at its next use of the radio once the link is up."""

    def __init__(self, bridge, client):
        self.bridge, self.client = bridge, client
        self.group, self.inbox, self.waiting = 0, [], []
        self.listening = False
        bridge.radio = self

    def config(self, group: int | None = None, **settings: object) -> None:
        if group is not None:
            self.group = int(group)

    def on(self) -> None:
        self.bridge.connect()
        self.bridge.pump()
        if self.bridge.connected:
            self.linked()

    def linked(self) -> None:
        if not self.listening:
            self.listening = True
            self.bridge.link.send("subscribe", f"{RADIO_TOPIC}/{self.group}/#")
        for message in self.waiting:
            self._publish(message)
        self.waiting = []

    def send(self, message: str) -> None:
        self.on()
        if self.bridge.connected:
            self._publish(message)
        else:
            self.waiting.append(message)

    def receive(self) -> str | None:
        self.bridge.pump()
        return self.inbox.pop(0) if self.inbox else None

    def takes(self, topic: str, payload: str) -> bool:
        """Whether a delivery is radio traffic (kept for receive() when another
        micro:bit of the group sent it)."""
        if not topic.startswith(RADIO_TOPIC + "/"):
            return False
        _, group, sender = topic.split("/", 2)
        if int(group) == self.group and sender != self.client:
            self.inbox.append(payload)
        return True

    def _publish(self, message):
        self.bridge.link.send("publish", f"{RADIO_TOPIC}/{self.group}/{self.client}",
                              str(message))
