"""The micro:bit's MicroPython modules on CPython, on a virtual clock: what the
fast simulator (sim_runner.py) puts in sys.modules as `microbit`, `utime`,
`machine` and `radio`, so the generated program runs with the same metamethod
bodies as on the board.

They behave as the firmware's do where a program can tell: `utime` ticks wrap at
2**30 and `ticks_diff` undoes the wrap; `machine.time_pulse_us` returns -2 when
no pulse starts and -1 when it lasts longer than the timeout; pins read the
scenario's levels; the motor driver's I2C writes, the one chip the board stand-in
observes too, are records. Costs (COSTS_MS) follow the firmware as measured in
QEMU, so both simulators keep the same time.
"""

import types

TICKS_PERIOD = 1 << 30
# simulated ms a call takes, with the MicroPython around it, as measured on the
# firmware in QEMU at a 16 MHz pace (a pin read through the robot code's pin(): 0.6)
COSTS_MS = {"i2c": 0.3, "pin": 0.6, "line": 0.3, "ticks": 0.02}
US_PER_CM = 58.27           # an HC-SR04 echo: the sound's round trip
ECHO_DELAY_US = 450


def _at(points, now_ms):
    value = points[0][1]
    for t_ms, point in points:
        if t_ms > now_ms:
            break
        value = point
    return value


class Board:
    """The scenario the stand-in modules read, the clock they keep, the records."""

    def __init__(self, clock, output, levels, echoes) -> None:
        self.clock, self.output = clock, output
        self.levels, self.echoes = levels, echoes
        self.uart_in = b""

    def level(self, number: int) -> int:
        if number in self.levels:
            return _at(self.levels[number], self.clock.now)
        return 1 if number in (5, 11) else 0     # the buttons are pulled up

    def distance(self, number: int) -> float:
        return _at(self.echoes[number], self.clock.now)


class Pin:
    def __init__(self, board, number) -> None:
        self.board, self.number = board, number
        self.value = 0

    def read_digital(self) -> int:
        self.board.clock.advance(COSTS_MS["pin"])
        return self.board.level(self.number)

    def write_digital(self, value: int) -> None:
        self.board.clock.advance(COSTS_MS["pin"])
        self.value = 1 if value else 0

    def read_analog(self) -> int:
        return 1023 * self.read_digital()

    def write_analog(self, value: int) -> None:
        self.write_digital(value)

    def set_analog_period(self, period: int) -> None:
        pass

    def set_analog_period_microseconds(self, period: int) -> None:
        pass

    def is_touched(self) -> bool:
        return self.read_digital() == 0


class Button:
    def __init__(self, pin) -> None:
        self.pin = pin

    def is_pressed(self) -> bool:
        return self.pin.read_digital() == 0

    def was_pressed(self) -> bool:
        return self.is_pressed()

    def get_presses(self) -> int:
        return int(self.is_pressed())


class I2C:
    def __init__(self, board) -> None:
        self.board = board

    def init(self, freq: int = 100000, sda: object = None, scl: object = None) -> None:
        pass

    def write(self, address: int, data: bytes, repeat: bool = False) -> None:
        board = self.board
        board.output.record("i2c", board.clock.now, address, list(data))
        board.clock.advance(COSTS_MS["i2c"])

    def read(self, address: int, count: int, repeat: bool = False) -> bytes:
        self.board.clock.advance(COSTS_MS["i2c"])
        return bytes(count)

    def scan(self) -> list[int]:
        return [0x10]


class Display:
    def scroll(self, text: object, delay: int = 150, wait: bool = True, loop: bool = False,
               monospace: bool = False) -> None:
        pass

    def show(self, image: object, delay: int = 400, wait: bool = True, loop: bool = False,
             clear: bool = False) -> None:
        pass

    def clear(self) -> None:
        pass

    def set_pixel(self, x: int, y: int, value: int) -> None:
        pass

    def on(self) -> None:
        pass

    def off(self) -> None:
        pass


class Uart:
    """The serial line: what the program writes with print() is on its stdout;
    what arrives (from a bridge) is read here."""

    def __init__(self, board) -> None:
        self.board = board

    def init(self, baudrate: int = 9600, bits: int = 8, parity: object = None, stop: int = 1,
             tx: object = None, rx: object = None) -> None:
        pass

    def any(self) -> int:
        return len(self.board.uart_in)

    def read(self, count: int | None = None) -> bytes | None:
        data = self.board.uart_in[:count] if count else self.board.uart_in
        self.board.uart_in = self.board.uart_in[len(data):]
        return data or None

    def readline(self) -> bytes | None:
        at = self.board.uart_in.find(b"\n")
        return self.read(at + 1 if at >= 0 else None)

    def write(self, data: bytes | str) -> None:
        print(data.decode() if isinstance(data, bytes) else data, end="")


def modules(board):
    """{name: module} of the firmware's modules on `board`."""
    clock = board.clock

    def sleep_ms(ms) -> None:
        clock.advance(max(0, ms))

    def ticks_ms():
        clock.advance(COSTS_MS["ticks"])       # a loop that only reads it moves on
        return int(clock.now) % TICKS_PERIOD

    def ticks_us():
        clock.advance(COSTS_MS["ticks"])
        return int(clock.now * 1000) % TICKS_PERIOD

    def ticks_add(ticks, delta):
        return (ticks + delta) % TICKS_PERIOD

    def ticks_diff(end, start):
        return (end - start + TICKS_PERIOD // 2) % TICKS_PERIOD - TICKS_PERIOD // 2

    utime = types.ModuleType("utime")
    utime.sleep_ms, utime.ticks_ms, utime.ticks_us = sleep_ms, ticks_ms, ticks_us
    utime.ticks_add, utime.ticks_diff = ticks_add, ticks_diff
    utime.sleep_us = lambda us: clock.advance(max(0, us) / 1000.0)
    utime.sleep = lambda s: clock.advance(max(0, s) * 1000.0)

    microbit = types.ModuleType("microbit")
    for number in range(21):
        setattr(microbit, f"pin{number}", Pin(board, number))
    microbit.button_a, microbit.button_b = Button(microbit.pin5), Button(microbit.pin11)
    microbit.i2c, microbit.display, microbit.uart = I2C(board), Display(), Uart(board)
    microbit.sleep = sleep_ms
    microbit.running_time = ticks_ms
    microbit.temperature = lambda: 20
    microbit.reset = lambda: None

    def time_pulse_us(pin, level, timeout_us):
        # the HC-SR04's echo: it rises ECHO_DELAY_US after the trigger and lasts the
        # round trip to the scenario's distance (as board/colc_standin.py has it)
        if pin.number not in board.echoes:
            utime.sleep_us(timeout_us)
            return -2
        echo_us = int(board.distance(pin.number) * US_PER_CM)
        utime.sleep_us(ECHO_DELAY_US)
        if echo_us > timeout_us:
            utime.sleep_us(timeout_us)
            return -1
        utime.sleep_us(echo_us)
        return echo_us

    machine = types.ModuleType("machine")
    machine.time_pulse_us = time_pulse_us
    machine.freq = lambda: 16000000
    machine.reset = lambda: None

    radio = types.ModuleType("radio")
    inbox = []
    radio.on = radio.off = radio.reset = lambda: None
    radio.config = lambda **settings: None
    radio.send = lambda message: None          # no other micro:bit hears it
    radio.receive = lambda: inbox.pop(0) if inbox else None
    return {"microbit": microbit, "utime": utime, "machine": machine, "radio": radio}
