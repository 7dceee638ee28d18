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

    def _poll(self, epoch, taken, topics) -> None:
        if not self.asked:
            self.asked = True
            self.link.send("connect")
        for delivery in self.link.due():
            if delivery[0] == "connack":
                self.connected, self.epoch = True, self.epoch + 1
            elif delivery[0] == "message":
                self.number = self.number % 255 + 1
                self.messages.append((self.number, delivery[1], delivery[2]))
            elif delivery[0] == "disconnect":
                self.connected = False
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
