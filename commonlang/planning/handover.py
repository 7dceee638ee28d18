"""The team hand-over protocol: what each robot of a team does, in which order, and
the messages it exchanges. One definition, read by the three things that must
agree on it: the CommonLang each robot runs (teamprogram.py), the Promela model
SPIN checks (promela.py) and the simulator's trace (sim/handover_trace.py).

The protocol, for one run of a goal (its *round*, counted by each robot):

- after its step, the sender publishes the hand-over `gGhandoverK#R` on the
  receiver's topic and goes on with its own work; it is *outstanding* until the
  acknowledgement `gGhandoverK#Rok` arrives, and sent again every RETRANSMIT_TICKS
  service ticks meanwhile (the same message: a second copy changes nothing);
- the receiver acknowledges every copy it receives, the first and each duplicate,
  so a lost acknowledgement is made good by the next copy; the round before the
  current one is acknowledged too (a sender may still be waiting for it);
- both are done by one *service* of the robot's part, called at every wait of the
  team code (before a step that waits, between steps, at the end of the goal
  while its own hand-overs are outstanding) and at the start of every loop()
  pass: a robot waiting for one hand-over keeps answering and resending all the
  others, which is why crossing hand-overs cannot deadlock;
- a step that fails (a boolean action returning false) is a *team failure*: the
  robot publishes `gGfail:ROBOT:MATE#R` to each team mate, reliably as a
  hand-over is (each mate acknowledges its own), and takes no further step of
  that goal; a mate that hears it stops before its next step and reports it.
  A step the robot can repair on its own (teamrepair.py: a step on its private
  facts, with a detour of private actions) is a team failure only when the
  robot's on-board replanning gives it up; repaired, nothing is sent.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.planning.team import HandOver, TeamPlan

RETRANSMIT_TICKS = 10          # service ticks of WAIT_MS between two copies: 200 ms
WAIT_MS = 20
ACK = "ok"

_NAME = r"[A-Za-z_]\w*"
_PAYLOAD = re.compile(rf"g(\d+)(handover\d+|fail:{_NAME}:{_NAME})#(-?\d+)(ok)?")


def handover_name(goal: int, handover: HandOver) -> str:
    """A hand-over's message without its round: `g1handover1`."""
    return f"g{goal}{handover.message}"


def failure_name(goal: int, robot: str, mate: str) -> str:
    """The failure message `robot` sends `mate` in goal `goal`, without its round."""
    return f"g{goal}fail:{robot}:{mate}"


@dataclass(frozen=True)
class Payload:
    """A protocol message read back from its text (for the trace)."""

    goal: int
    what: str                   # 'handover1' or 'fail:ShieldBot1:EV3_1'
    round: int
    ack: bool

    @property
    def name(self) -> str:
        return f"g{self.goal}{self.what}#{self.round}"

    @property
    def is_failure(self) -> bool:
        return self.what.startswith("fail:")


def read_payload(text: str) -> Payload | None:
    """The protocol message `text` is, or None for any other message."""
    found = _PAYLOAD.fullmatch(text)
    if found is None:
        return None
    return Payload(int(found[1]), found[2], int(found[3]), bool(found[4]))


@dataclass(frozen=True)
class Stage:
    """One step of a robot's part, with the hand-overs it waits for before it and
    the ones it sends after it."""

    step: int                   # index in the team plan
    waits: tuple                # HandOver, received before the step
    sends: tuple                # HandOver, published after the step


def part(plan: TeamPlan, robot: str) -> list[Stage]:
    """The robot's part of a team plan, stage by stage, in its order."""
    return [Stage(index,
                  tuple(h for h in plan.handovers if h.before == index),
                  tuple(h for h in plan.handovers if h.after == index))
            for index in plan.of(robot)]


def received(plan: TeamPlan, robot: str) -> list[HandOver]:
    """The hand-overs `robot` receives in a plan."""
    return [h for h in plan.handovers if h.receiver == robot]


def sent(plan: TeamPlan, robot: str) -> list[HandOver]:
    """The hand-overs `robot` sends in a plan."""
    return [h for h in plan.handovers if h.sender == robot]


def can_fail(plan: TeamPlan, stage: Stage) -> bool:
    """Whether the stage's step reports failure (a boolean action that can fail)."""
    action = plan.steps[stage.step].action
    return bool(action.can_fail) and action.returns == "boolean"
