"""Simulation traces: one event per line, `t_ms source name detail`, and the
metamethod calls a traced program reported.

A program generated with trace=True reports what it does on a channel of its own,
apart from what it prints, so that no printed text can pass for a call:
- the Python program calls the runner's `_colc_trace(name, *args)`,
  `_colc_default(name, value)`, `_colc_skipped(name)` and `_colc_fault(line)`
  (commonlang/platforms/ev3dev/runner.py hands over the values themselves);
- the Arduino sketch writes records to GPIOR0, which the simavr harness reads
  (`decode_channel` below): `M<Name>` then a space and an argument, per argument,
  and a newline for a call; `D<Name>\\n` when a call to a metamethod the robot lacks
  evaluated to its default, `S<Name>\\n` when such a call statement was left out;
  `F <line>\\n` at a fault. Arguments are binary, so that tracing costs the firmware
  little time: `i` and 4 bytes (a 32-bit int, little-endian), `t` or `f`, or `s`,
  a 2-byte length and that many bytes of text (so any text fits).

Sources: `input` (a scenario input changed), `meta` (a metamethod call), `absent` (a
call to a metamethod the robot lacks: docs/language.md#missing-metamethods), `out`
(a line the program printed), `mqtt` (a protocol line between a Shield-Bot and
`colc bridge`), `pin` (an Arduino pin the firmware changed), `servo` (a new servo pulse
width), `motor` (an EV3 motor attribute written, or its speed changed), `end` (why
the run stopped: time, exit, done, fault ...; always the last event), `fault` (a
division by zero, when it ran: the robot then stops, reports it and halts); in a
fleet (sim/fleet.py) also `send`, `receive` and `lost` (MQTT messages) and `net`
(the robot's connection to the virtual broker).

In the text form, strings (a call's string arguments, a printed line) are written
as CommonLang string literals, escapes and all, so every line reads back as the
event it was (`parse_line(event.line()) == event`).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

# a metamethod argument's value as a trace carries it
Value = int | bool | str
# the Arduino trace channel as the harness read it: (cycle, byte) per byte
ChannelBytes = Sequence[tuple[int, int]]
# one decoded channel record: (t_ms, kind, name, values)
ChannelRecord = tuple[float, str, str, tuple[Value, ...]]

# what an `absent` event's detail says
DEFAULTED = "evaluated to its default"
SKIPPED = "left out"

_ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\t": "\\t", "\r": "\\r", "\b": "\\b",
            "\f": "\\f"}
_UNESCAPES = {"n": "\n", "t": "\t", "r": "\r", "b": "\b", "f": "\f", '"': '"', "'": "'",
              "\\": "\\"}


@dataclass(frozen=True)
class Event:
    """One thing that happened at simulated time t_ms (milliseconds since reset)."""

    t_ms: float
    source: str
    name: str
    detail: str = ""

    def line(self, unit: bool = False) -> str:
        """The event as one trace line; with `unit`, as `colc sim` prints it, the
        time followed by "ms" (a trace file's header says its times are ms)."""
        return f"{self.t_ms:.3f}{' ms' if unit else ''} {self.source} {self.name} " \
               f"{self.detail}".rstrip()


@dataclass(frozen=True)
class MetaCall:
    """One metamethod call as the program reported it."""

    t_ms: float
    name: str
    args: tuple[Value, ...]   # in parameter order
    text: str             # the arguments as the trace writes them, for messages

    def label(self) -> str:
        """The call as the trace writes it: 'TurnLeft 90', 'Log "hi\\n"'."""
        return f"{self.name} {self.text}".rstrip()


def string_literal(text: str) -> str:
    """`text` as a CommonLang string literal: one line, every character recoverable."""
    out = []
    for ch in text:
        if ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        elif not ch.isprintable() and ch != " ":
            # control and format characters, line and paragraph separators: nothing
            # invisible, nothing str.splitlines() would end a line at; beyond the
            # BMP as a UTF-16 pair, as Java's \\u escapes do
            units = ch.encode("utf-16-be", "surrogatepass")
            out.extend(f"\\u{int.from_bytes(units[i:i + 2], 'big'):04x}"
                       for i in range(0, len(units), 2))
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def value_text(value: Value | float) -> str:
    """A value as trace lines show it: true/false, 450, 12.5, red; strings quoted."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return string_literal(value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def arguments_text(args: Iterable[Value]) -> str:
    """A call's argument values as a `meta` event's detail."""
    return " ".join(value_text(v) for v in args)


def parse_line(line: str) -> Event:
    """A trace line (or a line `colc sim` printed, its time followed by "ms") back
    into an Event; ValueError when it is not one."""
    if line.split(" ", 2)[1:2] == ["ms"]:
        line = line.replace(" ms", "", 1)
    parts = line.split(" ", 3)
    if len(parts) < 3:
        raise ValueError(f"not a trace line: {line!r}")
    detail = parts[3] if len(parts) == 4 else ""
    return Event(float(parts[0]), parts[1], parts[2], detail)


def format_trace(events: Iterable[Event]) -> str:
    """Trace lines for `events`, one per line, with a final newline."""
    return "".join(event.line() + "\n" for event in events)


def output_event(t_ms: float, text: str, stream: str = "stdout") -> Event:
    """The event for one line the program printed: `out text` on its console (a
    Serial line, stdout), `out stderr` on a Python program's stderr."""
    return Event(t_ms, "out", "text" if stream == "stdout" else stream,
                 string_literal(text))


def printed_text(event: Event) -> str:
    """The line an `out` event stands for."""
    values = parse_arguments(event.detail)
    return values[0] if len(values) == 1 and isinstance(values[0], str) else event.detail


# An argument: a string literal with escapes, true/false, or an integer.
_ARGUMENT = re.compile(r'\s*(?:"(?P<s>(?:[^"\\]|\\.)*)"|(?P<b>true|false)\b|(?P<i>-?\d+))')
_ESCAPE = re.compile(r"\\(u[0-9a-fA-F]{4}|.)")


def _unescape(body: str) -> str:
    def one(match: re.Match[str]) -> str:
        code = match.group(1)
        if code[0] == "u" and len(code) == 5:
            return chr(int(code[1:], 16))
        return _UNESCAPES.get(code, code)

    text = _ESCAPE.sub(one, body)
    # \\u pairs of UTF-16 surrogates stand for one character beyond the BMP
    return text.encode("utf-16-le", "surrogatepass").decode("utf-16-le", "surrogatepass")


def parse_arguments(text: str) -> tuple[Value, ...]:
    """The values of a `meta` event's detail; unparsable text is kept as one string
    so that two differing details still compare unequal."""
    values: list[Value] = []
    pos = 0
    while pos < len(text):
        match = _ARGUMENT.match(text, pos)
        if not match:
            return (text,)
        if match.group("s") is not None:
            values.append(_unescape(match.group("s")))
        elif match.group("b") is not None:
            values.append(match.group("b") == "true")
        else:
            values.append(int(match.group("i")))
        pos = match.end()
        if pos < len(text) and text[pos] != " ":
            return (text,)
    return tuple(values)


def metamethod_calls(events: Iterable[Event]) -> list[MetaCall]:
    """The `meta` events of a run as MetaCalls, in order."""
    return [MetaCall(e.t_ms, e.name, parse_arguments(e.detail), e.detail)
            for e in events if e.source == "meta"]


def fault_message(source_file: str, line: int) -> str:
    """What a robot prints at a fault (docs/language.md#division-by-zero)."""
    return f"{source_file}:{line}: division by zero"


# ----- the Arduino trace channel ----------------------------------------------------


class ChannelError(ValueError):
    """Bytes on the trace channel that are not records (a firmware bug)."""


def decode_channel(data: ChannelBytes, cycles_per_ms: float) -> list[ChannelRecord]:
    """[(t_ms, kind, name, values)] from the trace channel's [(cycle, byte)]: kind
    is 'meta', 'default', 'skipped' or 'fault' (values: the line)."""
    records: list[ChannelRecord] = []
    pos = 0
    while pos < len(data):
        start_cycle, kind_byte = data[pos]
        kind = {ord("M"): "meta", ord("D"): "default", ord("S"): "skipped",
                ord("F"): "fault"}.get(kind_byte)
        if kind is None:
            raise ChannelError(f"unknown trace record {chr(kind_byte)!r}")
        pos += 1
        name, pos = _token(data, pos)
        values: list[Value] = []
        while pos < len(data) and data[pos][1] == ord(" "):
            value, pos = _value(data, pos + 1)
            values.append(value)
        if pos < len(data):
            if data[pos][1] != ord("\n"):
                raise ChannelError(f"trace record {name} does not end with a newline")
            pos += 1
        records.append((start_cycle / cycles_per_ms, kind, name, tuple(values)))
    return records


def _token(data: ChannelBytes, pos: int) -> tuple[str, int]:
    out = bytearray()
    while pos < len(data) and data[pos][1] not in (ord(" "), ord("\n")):
        out.append(data[pos][1])
        pos += 1
    return out.decode("utf-8", errors="replace"), pos


def _bytes(data: ChannelBytes, pos: int, count: int) -> tuple[bytes, int]:
    if pos + count > len(data):
        raise ChannelError("a trace record ends in the middle of an argument")
    return bytes(b for _, b in data[pos:pos + count]), pos + count


def _value(data: ChannelBytes, pos: int) -> tuple[Value, int]:
    kind, pos = _bytes(data, pos, 1)
    if kind == b"i":
        raw, pos = _bytes(data, pos, 4)
        return int.from_bytes(raw, "little", signed=True), pos
    if kind in (b"t", b"f"):
        return kind == b"t", pos
    if kind == b"s":
        raw, pos = _bytes(data, pos, 2)
        text, pos = _bytes(data, pos, int.from_bytes(raw, "little"))
        return text.decode("utf-8", errors="replace"), pos
    raise ChannelError(f"bad trace argument type {kind!r}")


def channel_events(records: Iterable[ChannelRecord],
                   source_file: str) -> tuple[list[Event], Event | None]:
    """(events, the `fault` event or None) for decoded channel records."""
    events: list[Event] = []
    fault: Event | None = None
    for t_ms, kind, name, values in records:
        if kind == "meta":
            events.append(Event(t_ms, "meta", name, arguments_text(values)))
        elif kind in ("default", "skipped"):
            events.append(Event(t_ms, "absent", name,
                                DEFAULTED if kind == "default" else SKIPPED))
        elif kind == "fault" and fault is None:
            fault = fault_event(t_ms, source_file, int(values[0]))
    return events, fault


def fault_event(t_ms: float, source_file: str, line: int) -> Event:
    """The `fault` event: when the division by zero ran (the run's `end` follows once
    the robot has stopped and reported it)."""
    return Event(t_ms, "fault", "division", fault_message(source_file, line))


def end_after(events: Iterable[Event], reason: str, t_ms: float, detail: str = "") -> Event:
    """The `end` event of a run: at t_ms, or after its last event if later (a
    fault's report still goes out after the fault)."""
    last = max((e.t_ms for e in events), default=t_ms)
    return Event(max(t_ms, last), "end", reason, detail)
