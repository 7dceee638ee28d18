"""What a sweep checks on every run: declared properties, each decided at one line
of the run's trace (the file `colc sim --trace` writes, line numbers and all).

    [[property]]
    name = "cup in the office"      # optional; a name is made from the rest
    called = "PutDown 3 2"          # one of the kinds below
    robot = "EV3_1"                 # optional: only this robot's lines
    within = "4s"                   # optional: by this simulated time

Kinds (each names what a trace line must show):

    called = "M" | "M ARGS"         a metamethod called (with these arguments, as the
                                    trace writes them: `PutDown 3 2`, `Log "hi"`)
    goal = "placed(cup, office)"    a team script's goal reached: the call of the last
                                    step of its plan, by its robot (goals.py)
    never_called = "M" | "M ARGS"   ... never called
    sent = "PAYLOAD"                a message with this payload published
    received = "PAYLOAD"            ... delivered to the robot
    acknowledged = "PAYLOAD"        the robot that sent PAYLOAD received its answer:
                                    a team hand-over's "PAYLOADok" (planning/handover.py)
    no_contact = "wall"             never in contact with: wall (the floor's edges
                                    and the arena's walls), obstacle, robot, anything

A property that asks for something (called, sent, received, acknowledged) passes
at the first line that shows it (at or before `within`) and fails at the line
that ended its chance: the first past `within`, or the robot's last. One that
forbids something (never_called, no_contact) fails at the first line showing it
and passes at the robot's last line (or the first past `within`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from commonlang.platform.trace import string_literal

ASKING = ("called", "goal", "sent", "received", "acknowledged")
FORBIDDING = ("never_called", "no_contact")
KINDS = ASKING + FORBIDDING
CONTACTS = {"wall": ("edge ", "wall "), "obstacle": ("obstacle ",), "robot": ("robot ",),
            "anything": ("edge ", "wall ", "obstacle ", "robot ")}
# the answer to a hand-over message in a team's programs (planning/teamscript.py)
ACK_SUFFIX = "ok"


@dataclass(frozen=True)
class Property:
    name: str
    kind: str                 # one of KINDS
    what: str                 # the metamethod (and arguments), payload or contact
    robot: str | None = None  # a configuration, script, kind or Script/Configuration
    within_ms: float | None = None
    line: int = 0             # where the sweep file declares it
    robot_at: tuple[int, int, int] = (0, 0, 1)  # (line, col, length) of its `robot` value
    call: str = ""            # a goal's: the call that reaches it (goals.py)

    def describe(self) -> str:
        text = f"{self.kind.replace('_', ' ')} {self.what}"
        if self.robot:
            text += f" by {self.robot}"
        if self.within_ms is not None:
            text += f" within {self.within_ms:g} ms"
        return text


@dataclass(frozen=True)
class TraceLine:
    """One event line of a trace file: its number, the robot's names, the event."""

    number: int
    robot: frozenset[str]     # the names a property's `robot` may give it
    t_ms: float
    source: str
    name: str
    detail: str
    text: str


@dataclass(frozen=True)
class Outcome:
    """How one property came out on one run, and the line that decided it."""

    passed: bool
    t_ms: float
    line: int
    text: str


def robot_names(name: str) -> frozenset:
    """The names a fleet robot 'Script/Config' or a run's label 'Config (Kind)' /
    'Script/Config (Kind)' answers to."""
    kind = ""
    if name.endswith(")") and " (" in name:
        name, kind = name[:-1].split(" (", 1)
    names = {name}
    if "/" in name:
        names |= set(name.split("/", 1))
    if kind:
        names.add(kind)
    return frozenset(names)


def read_trace(text: str, kinds: Mapping[str, str] | None = None) -> list[TraceLine]:
    """[TraceLine] of a trace file: a fleet's (`# fleet: ...` then `t ROBOT source
    name detail`) or single runs' (`# LABEL: ...` before each run's `t source name
    detail` lines). A fleet's lines do not name a robot's kind: `kinds` {robot
    name: kind} adds it."""
    kinds = kinds or {}
    lines = text.split("\n")
    fleet = lines[0].startswith("# fleet:")
    out: list[TraceLine] = []
    robot: frozenset[str] = frozenset()
    for number, line in enumerate(lines, start=1):
        if not line:
            continue
        if line.startswith("# "):
            if not fleet:
                robot = robot_names(line[2:].split(": ", 1)[0])
            continue
        parts = line.split(" ", 4 if fleet else 3)
        if fleet:
            robot = robot_names(parts[1]) | ({kinds[parts[1]]} if parts[1] in kinds
                                             else set())
            parts = parts[:1] + parts[2:]
        parts += [""] * (4 - len(parts))
        out.append(TraceLine(number, robot, float(parts[0]), parts[1], parts[2],
                             parts[3], line))
    return out


def check(prop: Property, trace: Sequence[TraceLine]) -> Outcome:
    """The outcome of `prop` on a run's [TraceLine]."""
    mine = [line for line in trace if prop.robot is None or prop.robot in line.robot]
    if not mine:
        return Outcome(False, 0.0, 0, "")
    matches = _matcher(prop, mine)
    deadline = prop.within_ms
    for line in mine:
        if deadline is not None and line.t_ms > deadline:
            # too late for an asking property; for a forbidding one, time's up
            return Outcome(prop.kind in FORBIDDING, deadline, line.number, line.text)
        if matches(line):
            return Outcome(prop.kind in ASKING, line.t_ms, line.number, line.text)
    last = mine[-1]
    return Outcome(prop.kind in FORBIDDING, last.t_ms, last.number, last.text)


def _matcher(prop: Property, lines: Sequence[TraceLine]) -> Callable[[TraceLine], bool]:
    if prop.kind == "goal" and not prop.call:
        return lambda line: False           # a goal this script does not plan
    if prop.kind in ("called", "never_called", "goal"):
        name, _, args = (prop.call or prop.what).partition(" ")
        return lambda line: line.source == "meta" and line.name == name and \
            (not args or line.detail == args)
    if prop.kind == "sent":
        payload = string_literal(prop.what)
        return lambda line: line.source == "send" and line.detail == payload
    if prop.kind == "received":
        payload = string_literal(prop.what) + " from "
        return lambda line: line.source == "receive" and line.detail.startswith(payload)
    if prop.kind == "acknowledged":
        sent = string_literal(prop.what)
        answer = string_literal(prop.what + ACK_SUFFIX) + " from "
        senders = set()

        def acknowledged(line: TraceLine) -> bool:
            # the answer counts at a robot that sent the message before
            if line.source == "send" and line.detail == sent:
                senders.add(line.robot)
            return line.source == "receive" and line.robot in senders and \
                line.detail.startswith(answer)
        return acknowledged
    starts = CONTACTS[prop.what]
    return lambda line: line.source == "world" and line.name == "contact" and \
        line.detail.startswith(starts)
