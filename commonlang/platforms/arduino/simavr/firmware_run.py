"""One firmware run in simavr: the board a robot's program runs on (pins, wheels,
the scenario's inputs), building its firmware, and reading the harness's output back
as trace events and wheel speeds. simulator.py runs it alone, fleet_member.py in a
fleet."""


from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.platform.drive_model import PULSE_HOLD_MS, servo_speeds
from commonlang.platform.errors import firmware_error
from commonlang.platform.serial_line import PREFIX, unframe
from commonlang.platform.trace import (
    ChannelError,
    Event,
    channel_events,
    decode_channel,
    end_after,
    output_event,
    string_literal,
    value_text,
)
from commonlang.platforms.arduino import board_profile, compile_sketch
from commonlang.platforms.arduino.firmware.boards import BoardProfile
from commonlang.platforms.arduino.simavr.pin_map import PinMap, read_pin_map

if TYPE_CHECKING:
    from commonlang.platform.deployer import Output
    from commonlang.platforms.arduino.firmware.avr_compile import FirmwareResult

# simavr runs a little over 2x real time here at worst; anything far slower is stuck


# simavr runs a little over 2x real time here at worst; anything far slower is stuck
_MIN_SPEED = 0.2


@dataclass
class Board:
    """What a run of one sketch needs: the board, its pins, the input schedule
    [(cycle, port, bit, level)] and the `input` events."""

    profile: BoardProfile
    pins: PinMap
    cycles_per_ms: float
    schedule: list[tuple[int, str, int, int]]       # (cycle, port, bit, level)
    events: list[Event]
    end_cycle: int


def prepare(output, robot, inputs, duration_ms: float) -> Board:
    profile = board_profile(output.program.kind.board or "uno")
    pins = read_pin_map(profile.variant_dir)
    cycles_per_ms = profile.clock_hz / 1000.0
    schedule: list[tuple[int, str, int, int]] = []
    events: list[Event] = []
    for sim_input in robot.inputs:
        port, bit = pins.port_bit(sim_input.pin, robot.kind_file, sim_input.line)
        previous = None
        for t_ms, value in inputs[sim_input.name]:
            if t_ms >= duration_ms or value == previous:
                continue
            previous = value
            # active low: true drives the pin LOW; an idle whisker is pulled up
            level = int(value != sim_input.active_low)
            schedule.append((round(t_ms * cycles_per_ms), port, bit, level))
            if not (t_ms == 0 and value == sim_input.default):
                events.append(Event(t_ms, "input", sim_input.name,
                                    f"{value_text(value)} ({sim_input.binding()})"))
    return Board(profile, pins, cycles_per_ms, schedule, events,
                 round(duration_ms * cycles_per_ms))


def build_firmware(output: Output, board: Board, folder: str | Path) -> FirmwareResult:
    """The sketch compiled with the real core (cached), in `folder`."""
    sketch_name = Path(output.path).parent.name
    sketch = Path(folder) / sketch_name
    sketch.mkdir()
    (sketch / f"{sketch_name}.ino").write_text(output.text, encoding="utf-8")
    return compile_sketch(sketch, board=board.profile.name)


def run_events(output, robot, board: Board, run):
    """(events, speeds) of a firmware run (avr.AvrRun)."""
    pins, cycles_per_ms = board.pins, board.cycles_per_ms
    sketch_name = Path(output.path).parent.name
    events = list(board.events)
    events += _serial_lines(run.uart, cycles_per_ms)
    try:
        calls, fault = channel_events(decode_channel(run.trace, cycles_per_ms),
                                      output.program.source_file)
    except ChannelError as exc:
        raise firmware_error(f"the trace of {sketch_name} cannot be read: {exc}", code="E0713")
    events += calls
    for cycle, port, bit, level in run.pins:
        events.append(Event(cycle / cycles_per_ms, "pin", pins.name(port, bit),
                            "HIGH" if level else "LOW"))
    speeds = {}
    for side, wheel in sorted(robot.wheels.items()):
        port, bit = pins.port_bit(wheel.pin, robot.kind_file)
        pulses = servo_pulses(run.pins, port, bit, cycles_per_ms)
        events += _pulse_events(pulses, side)
        speeds[side] = servo_speeds(pulses, wheel, robot.servo_full_rpm,
                                    robot.wheel_diameter_mm)
    if fault is not None:
        events.append(fault)
    events.sort(key=lambda e: e.t_ms)
    if fault is not None:
        events.append(end_after(events, "fault", fault.t_ms, fault.detail))
    else:
        events.append(Event(run.end_cycle / cycles_per_ms, "end", run.end_reason,
                            "" if run.end_reason == "time" else "the firmware stopped"))
    return events, speeds


def _serial_lines(uart, cycles_per_ms):
    """Serial bytes as lines; a line's time is when its first byte left the UART."""
    events, buffer, start = [], bytearray(), None
    for cycle, byte in uart:
        if start is None:
            start = cycle
        if byte == 10:
            events.append(_line_event(start / cycles_per_ms, bytes(buffer)))
            buffer, start = bytearray(), None
        else:
            buffer.append(byte)
    if buffer:
        events.append(_line_event(start / cycles_per_ms, bytes(buffer)))
    return events


def _line_event(t_ms, raw):
    """A line of protocol for `colc bridge` (docs/mqtt.md) is `mqtt VERB "fields"`,
    not program output: the sketch polls the bridge on every loop."""
    if PREFIX.encode() in raw:
        body, problem = unframe(raw.rstrip(b"\r"))
        if body is None:
            return Event(t_ms, "mqtt", problem, string_literal(raw.decode("utf-8", "replace")))
        verb, _, fields = body.partition(" ")
        return Event(t_ms, "mqtt", verb, string_literal(fields))
    return output_event(t_ms, raw.decode("utf-8", errors="replace").rstrip("\r"))


def servo_pulses(pin_changes: Iterable[tuple[int, str, int, int]], port: str, bit: int,
                 cycles_per_ms: float) -> list[tuple[float, float, float]]:
    """[(start_ms, end_ms, width_us)] of the HIGH pulses on one pin."""
    pulses, rise = [], None
    for cycle, p, b, level in pin_changes:
        if (p, b) != (port, bit):
            continue
        if level:
            rise = cycle
        elif rise is not None:
            start, end = rise / cycles_per_ms, cycle / cycles_per_ms
            pulses.append((start, end, (end - start) * 1000.0))
            rise = None
    return pulses


def _pulse_events(pulses, side):
    """A `servo` event whenever the pulse width changes (by more than the few
    microseconds digitalWrite itself takes) and when pulses stop."""
    events, last, last_end = [], None, None
    for start, end, width in pulses:
        if last_end is not None and start - last_end > PULSE_HOLD_MS:
            events.append(Event(last_end + PULSE_HOLD_MS, "servo", side, "stopped"))
            last = None
        if last is None or abs(width - last) > 8.0:
            events.append(Event(start, "servo", side, f"{width:.0f}us"))
            last = width
        last_end = end
    return events
