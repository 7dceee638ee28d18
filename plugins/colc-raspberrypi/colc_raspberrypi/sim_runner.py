"""Runs one generated Raspberry Pi program against the real gpiozero, in its own
process (`python -m colc_raspberrypi.sim_runner < spec.json`), on gpiozero's mock
pins and a virtual clock.

The spec (JSON on stdin, written by simulator.py) names the program, the simulated
duration, the scenario's pin inputs (a bumper: a pin and its level over time), the
echo distance sensors (trigger pin, echo pin, distance over time) and the PWM
wheels (enable, forward and backward pins). gpiozero's pin factory is a
MockFactory whose pins (MockPWMPin, so an enable pin takes a duty cycle) report
every change: a wheel's effective duty (enable x (forward - backward)) drives the
drive model, a trigger that falls makes its echo pin rise 0.45 ms later (the
sensor's burst) and fall the sound's round trip after that, and an input pin reads
its level from the scenario.

The clock is virtual, as for the EV3 (commonlang/platforms/ev3dev/runner.py, whose output
records, console capture and trace hooks this reuses): `time.sleep`, `monotonic`,
`perf_counter`, `time` and the mock pins' own clock run on it, so a sleep moves
simulated time at once; each pin read or write costs PIN_ACCESS_MS (a few
microseconds, as lgpio on a Pi takes), so a loop that only polls a pin moves on.
Echo edges are events on the clock, delivered to the program's edge callbacks at
their time, as gpiozero's own thread would; a callback's own waits move the clock
without delivering further events (no re-entry).

Results go to stdout as JSON arrays, one a line (see commonlang/platform/python_runner.py), plus:
    ["pin", t_ms, pin, value]          an output pin changed (a duty cycle 0..1)
    ["duty", t_ms, side, share]        a wheel's effective duty changed (-1..1)

In a fleet (`colc sim --fleet`) the spec holds "fleet" and the runner speaks the EV3
runner's lockstep protocol (commonlang.platform.python_runner.FleetLink: `sync` at every
step boundary, `go` with what reaches the robot, `mqtt` records from the paho stand-in), so the
Pi program's own MqttLink talks to the fleet's virtual broker. In an arena, a `go`
also carries what the sensors see: [t_ms, "pin", pin, pressed] for a bumper and
[t_ms, "echo", trigger pin, distance_cm] for an HC-SR04.
"""

import heapq
import json
import os
import sys
import time
from collections.abc import Callable, Iterable
from typing import Any

from commonlang.platform.python_runner import Output, TimeUp, join_fleet, run_program

PIN_ACCESS_MS = 0.005
ECHO_DELAY_MS = 0.45           # trigger fall to echo rise: the sensor sends its burst
SPEED_OF_SOUND_M_S = 343.26


class Clock:
    """Simulated milliseconds since the program started, with timed events."""

    def __init__(self, end_ms, lockstep=None) -> None:
        self.lockstep = lockstep      # a FleetLink in a fleet, else None
        self.now = 0.0
        self.end = end_ms
        self.over = False
        self.events: list[tuple[float, int, Callable[[], object]]] = []
        self.dispatching = False
        self.count = 0

    def at(self, t_ms: float, action: Callable[[], None]) -> None:
        self.count += 1
        heapq.heappush(self.events, (t_ms, self.count, action))

    def advance(self, ms: float) -> None:
        if self.over:
            return                    # the program's cleanup after the end costs nothing
        target = self.now + max(0.0, ms)
        if self.dispatching:
            self.now = target         # a callback's own wait; events come after it
            return
        if self.lockstep is not None:
            # stop at every step boundary on the way, its events delivered first
            self.lockstep.reach(min(target, self.end), self._run_to)
        self._run_to(min(target, self.end))
        target = max(target, self.now)
        if target >= self.end:
            self.now = self.end
            self.over = True
            raise TimeUp()
        self.now = target

    def _run_to(self, limit) -> None:
        """Deliver the timed events due by `limit`, then stand at it (or later, when
        a callback's own waits went past it)."""
        while self.events and self.events[0][0] <= limit:
            t_ms, _, action = heapq.heappop(self.events)
            self.now = max(self.now, t_ms)
            self.dispatching = True
            try:
                action()
            finally:
                self.dispatching = False
        self.now = max(self.now, limit)

    def seconds(self) -> float:
        return self.now / 1000.0


class Board:
    """What the scenario and the drive model see of the pins."""

    def __init__(self, spec, clock, output) -> None:
        self.clock, self.output = clock, output
        self.inputs = {i["pin"]: i for i in spec["inputs"]}
        self.echoes = {e["trigger"]: e for e in spec["echoes"]}
        self.wheels = spec["wheels"]
        self.duties = {w["side"]: 0.0 for w in self.wheels}
        self.pins: dict[int, Any] = {}      # pin number -> gpiozero's mock pin

    def level(self, number: int) -> bool:
        """The scenario's level on an input pin now."""
        entry = self.inputs[number]
        value = False
        for t_ms, pressed in entry["points"]:
            if t_ms > self.clock.now:
                break
            value = pressed
        return (not value) if entry["active_low"] else bool(value)

    def change(self, changes: Iterable[tuple[float, str, int, object]]) -> None:
        """The fleet's arena: input pins and echo distances from a time on."""
        for t_ms, what, number, value in changes:
            table = self.inputs if what == "pin" else self.echoes
            if number in table:
                points = table[number]["points"]
                at = len(points)
                while at > 0 and points[at - 1][0] > t_ms:
                    at -= 1
                points.insert(at, [t_ms, value])

    def changed(self, number: int, old: object, new: object) -> None:
        self.output.record("pin", self.clock.now, number, new)
        if any(number in (w["enable"], w["forward"], w["backward"]) for w in self.wheels):
            self._wheels()
        echo = self.echoes.get(number)
        if echo is not None and old and not new:
            self._echo(echo)

    def _state(self, number):
        pin = self.pins.get(number)
        return float(pin._state) if pin is not None and pin.function == "output" else 0.0

    def _wheels(self) -> None:
        for wheel in self.wheels:
            enable = 1.0 if wheel["enable"] is None else self._state(wheel["enable"])
            forward = None if wheel["forward"] is None else self._state(wheel["forward"])
            backward = None if wheel["backward"] is None else self._state(wheel["backward"])
            if forward is None:
                forward = 1.0 - (backward or 0.0)
            if backward is None:
                backward = 1.0 - forward if wheel["forward"] is not None else 0.0
            duty = round(enable * (forward - backward), 6)
            if duty != self.duties[wheel["side"]]:
                self.duties[wheel["side"]] = duty
                self.output.record("duty", self.clock.now, wheel["side"], duty)

    def _echo(self, echo) -> None:
        distance_cm = echo["points"][0][1]
        for t_ms, value in echo["points"]:
            if t_ms > self.clock.now:
                break
            distance_cm = value
        pin = self.pins.get(echo["echo"])
        if pin is None or pin.function != "input":
            return                    # nothing listens on the echo pin
        rise = self.clock.now + ECHO_DELAY_MS
        fall = rise + 2.0 * distance_cm / 100.0 / SPEED_OF_SOUND_M_S * 1000.0
        self.clock.at(rise, pin.drive_high)
        self.clock.at(fall, pin.drive_low)


def install(clock: Clock, board: Board) -> None:
    """Put `time` and gpiozero's mock pins on the clock; gpiozero's default pin
    factory becomes a MockFactory of pins that tell `board` what happens."""
    start = time.time()
    time.sleep = lambda seconds: clock.advance(float(seconds) * 1000.0)
    time.time = lambda: start + clock.seconds()
    time.monotonic = clock.seconds
    time.perf_counter = clock.seconds
    from gpiozero import Device
    from gpiozero.pins import mock

    mock.monotonic = clock.seconds
    mock.sleep = time.sleep

    class SimPin(mock.MockPWMPin):
        def __init__(self, factory, info) -> None:
            super().__init__(factory, info)
            self.gpio = int(info.name[len("GPIO"):]) if info.name.startswith("GPIO") else -1
            board.pins[self.gpio] = self

        def _get_state(self):
            clock.advance(PIN_ACCESS_MS)
            if self._function == "input" and self.gpio in board.inputs:
                return board.level(self.gpio)
            return self._state

        def _change_state(self, value):
            old = self._state
            changed = super()._change_state(value)
            if changed and self._function == "output":
                board.changed(self.gpio, old, self._state)
            if self._function == "output":
                clock.advance(PIN_ACCESS_MS)
            return changed

    Device.pin_factory = mock.MockFactory(pin_class=SimPin)


def main() -> None:
    # one line: in a fleet, stdin then carries the coordinator's commands
    spec = json.loads(sys.stdin.readline())
    # keep the real stdout for the records; the program's fd 1 goes to stderr
    results = os.fdopen(os.dup(1), "w", buffering=1 << 16)
    os.dup2(2, 1)
    output = Output(results)
    link = join_fleet(spec, output)
    clock = Clock(float(spec["duration_ms"]), link)
    if link is not None:
        link.clock = clock
    board = Board(spec, clock, output)
    if link is not None:
        link.on_inputs = board.change
    program = os.path.abspath(spec["program"])
    install(clock, board)
    reason, message, file, line = run_program(program, clock, output)
    output.record("end", clock.now, reason, message, file, line)
    results.flush()
    # gpiozero closes its devices at exit: on mock pins that is only bookkeeping
    os._exit(0)


if __name__ == "__main__":
    main()
