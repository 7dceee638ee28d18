"""Simulation traces: one event per line, `t_ms source name detail`, and the
metamethod calls a traced program reported.

A program generated with trace=True reports each metamethod call as a line
`@meta Name arg ...` (booleans true/false, strings in double quotes) on its Serial
port or stdout; every other line it prints is program output. Both runners turn
what they saw into `Event`s; this module parses the `@meta` lines into `MetaCall`s
and reads and writes the text form of a trace.

Sources: `input` (a scenario input changed), `meta` (a metamethod call), `out`
(a line the program printed), `pin` (an Arduino pin the firmware changed),
`servo` (a new servo pulse width), `motor` (an EV3 motor attribute written, or its
speed changed), `end` (why the run stopped).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

META_PREFIX = "@meta "


@dataclass(frozen=True)
class Event:
    """One thing that happened at simulated time t_ms (milliseconds since reset)."""

    t_ms: float
    source: str
    name: str
    detail: str = ""

    def line(self) -> str:
        """The event as one trace line."""
        return f"{self.t_ms:.3f} {self.source} {self.name} {self.detail}".rstrip()


@dataclass(frozen=True)
class MetaCall:
    """One metamethod call as the program reported it."""

    t_ms: float
    name: str
    args: tuple           # int, bool or str values, in parameter order
    text: str             # the arguments as printed, for messages

    def label(self) -> str:
        """The call as the trace printed it: 'TurnLeft 90'."""
        return f"{self.name} {self.text}".rstrip()


def value_text(value) -> str:
    """An input value as trace lines show it: true/false, 450, 12.5, red."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return f"{value:g}" if isinstance(value, float) else str(value)


def parse_line(line: str) -> Event:
    """A trace line back into an Event; ValueError when it is not one."""
    parts = line.split(" ", 3)
    if len(parts) < 3:
        raise ValueError(f"not a trace line: {line!r}")
    detail = parts[3] if len(parts) == 4 else ""
    return Event(float(parts[0]), parts[1], parts[2], detail)


def format_trace(events) -> str:
    """Trace lines for `events`, one per line, with a final newline."""
    return "".join(event.line() + "\n" for event in events)


def program_line_events(t_ms: float, text: str):
    """The event for one line a traced program printed: a `meta` call or `out`put."""
    if text.startswith(META_PREFIX):
        rest = text[len(META_PREFIX):]
        name, _, args = rest.partition(" ")
        return Event(t_ms, "meta", name, args)
    return Event(t_ms, "out", "text", text)


# An argument: a double-quoted string (no escapes: the trace prints strings as they
# are), true/false, or an integer.
_ARGUMENT = re.compile(r'\s*(?:"(?P<s>[^"]*)"|(?P<b>true|false)\b|(?P<i>-?\d+))')


def parse_arguments(text: str) -> tuple:
    """The values of a `@meta` line's argument text; unparsable text is kept as one
    string so that two differing lines still compare unequal."""
    values, pos = [], 0
    while pos < len(text):
        match = _ARGUMENT.match(text, pos)
        if not match:
            return (text,)
        if match.group("s") is not None:
            values.append(match.group("s"))
        elif match.group("b") is not None:
            values.append(match.group("b") == "true")
        else:
            values.append(int(match.group("i")))
        pos = match.end()
        if pos < len(text) and text[pos] != " ":
            return (text,)
    return tuple(values)


def metamethod_calls(events) -> list:
    """The `meta` events of a run as MetaCalls, in order."""
    return [MetaCall(e.t_ms, e.name, parse_arguments(e.detail), e.detail)
            for e in events if e.source == "meta"]
