"""The team hand-over protocol in a fleet's trace: each message of the protocol
(planning/handover.py) a robot publishes or receives becomes a `team` event too,
saying what it means there, so a run's hand-overs can be read without counting
copies by hand:

    2166.785 Relay_EV3_1/EV3_1 team handover g1handover1#1 received from
             Relay_ShieldBot1/ShieldBot1
    3436.041 Relay_EV3_1/EV3_1 team handover g1handover1#1 duplicate from
             Relay_ShieldBot1/ShieldBot1 (copy 2)
    4591.600 Relay_ShieldBot1/ShieldBot1 team handover g1handover1#1 acknowledged by
             Relay_EV3_1/EV3_1

(one line each in the trace).

A sender's copies after its first are `retransmitted`, a receiver's answers
after its first `re-acknowledged`; a failure message is a `team failure` event.
"""

from __future__ import annotations

from collections import Counter

from commonlang.planning.handover import read_payload
from commonlang.platform.trace import Event


class HandOverTrace:
    """Collects the protocol's events of one fleet run, robot by robot."""

    def __init__(self):
        self.events = {}                    # robot -> [Event]
        self._copies = Counter()            # (robot, direction, payload text) -> copies

    def _count(self, robot, direction, text) -> int:
        self._copies[robot, direction, text] += 1
        return self._copies[robot, direction, text]

    def _add(self, robot, t_ms, payload, detail):
        name = "failure" if payload.is_failure else "handover"
        self.events.setdefault(robot, []).append(Event(t_ms, "team", name,
                                                       f"{payload.name} {detail}"))

    def sent(self, robot: str, t_ms: float, topic: str, text: str) -> None:
        payload = read_payload(text)
        if payload is None:
            return
        copy = self._count(robot, "out", text)
        if payload.ack:
            what = "acknowledged" if copy == 1 else f"re-acknowledged (answer {copy})"
        elif payload.is_failure:
            what = f"sent on {topic}" if copy == 1 else f"retransmitted (copy {copy})"
            what = ("a step failed: " + what) if copy == 1 else what
        else:
            what = f"sent on {topic}" if copy == 1 else f"retransmitted (copy {copy})"
        self._add(robot, t_ms, payload, what)

    def received(self, robot: str, t_ms: float, sender: str, text: str) -> None:
        payload = read_payload(text)
        if payload is None:
            return
        copy = self._count(robot, "in", text)
        if payload.ack:
            what = f"acknowledged by {sender}" if copy == 1 else \
                f"duplicate acknowledgement from {sender}"
        elif payload.is_failure:
            what = f"heard from {sender}: the team stops" if copy == 1 else \
                f"duplicate from {sender} (copy {copy})"
        else:
            what = f"received from {sender}" if copy == 1 else \
                f"duplicate from {sender} (copy {copy})"
        self._add(robot, t_ms, payload, what)
