"""One robot's part of a team plan as CommonLang: the script variables and methods
teamscript.expand_team adds to that robot's script, written from the protocol of
handover.py (the Promela model of promela.py is written from the same).

    colc_team_connect()    in setup(): the broker, the robot's topic
    colc_team_serve()      one service tick: acknowledge every hand-over copy that
                           arrived, note acknowledgements, resend what is
                           outstanding, hear team failures; at every wait of the
                           team code and at the start of every loop() pass
    colc_team_achieve_G()  the robot's steps of goal G, each waiting (serving)
                           for the hand-overs it needs, publishing the ones it owes
    colc_team_finish_G()   serve until everything it sent is acknowledged

A step the robot can repair (teamrepair.py) runs as its on-board goal,
`colc_achieve(n)`, and is a team failure only when that goal is given up; after
each plain step the runtime is told (`colc_observe`) the private facts it changed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from commonlang.planning.handover import (
    ACK,
    RETRANSMIT_TICKS,
    WAIT_MS,
    can_fail,
    failure_name,
    handover_name,
    part,
    received,
    sent,
)
from commonlang.planning.onboard import ACHIEVE, OBSERVE
from commonlang.planning.team import topic

if TYPE_CHECKING:
    from commonlang.planning.team import TeamPlan
    from commonlang.planning.teamrepair import PartRepairs, Team

PREFIX = "colc_team_"


def _str(text: str) -> str:
    return '"' + text + '"'


class RobotProgram:
    """The generated members of one robot of a team (`text()`)."""

    def __init__(self, plans, robot, logs: bool, repairs=None):
        self.plans = plans
        self.robot = robot
        self.logs = logs                 # the script declares Log: say what happens
        self.repairs = repairs           # teamrepair.PartRepairs, or None: none
        self.mates = [m.robot for m in plans.members if m.robot != robot]

    # --- names -------------------------------------------------------------
    def round(self, goal: int, back: int = 0) -> str:
        name = f"{PREFIX}round_{goal}"
        return f"({name} - 1)" if back else name

    def message(self, name: str, goal: int, back: int = 0, ack: bool = False) -> str:
        """A protocol message of this round (or the one before) as an expression."""
        text = f"{_str(name + '#')} + {self.round(goal, back)}"
        return text + (f" + {_str(ACK)}" if ack else "")

    def to(self, robot: str) -> str:
        return _str(topic(self.plans.script, robot))

    # --- the text ----------------------------------------------------------
    def text(self) -> str:
        lines = self.variables() + self.connect() + self.serve()
        for goal, (_, _, plan) in enumerate(self.plans.goals, 1):
            lines += self.achieve(goal, plan) + self.finish(goal, plan) + \
                self.fail(goal) + self.stop(goal)
        return "\n".join(lines) + "\n"

    def variables(self) -> list[str]:
        out = [f"    int {PREFIX}tick = 0;"]
        for goal, (_, _, plan) in enumerate(self.plans.goals, 1):
            out += [f"    int {PREFIX}round_{goal} = 0;",
                    f"    boolean {PREFIX}failed_{goal} = false;",
                    # which mate failed (1, 2, ... in the order of self.mates): a
                    # number, not its name, so that no robot needs a string variable
                    f"    int {PREFIX}failed_by_{goal} = 0;"]
            out += [f"    boolean {PREFIX}got_{goal}_{h.number} = false;"
                    for h in received(plan, self.robot)]
            # 0: not sent yet, 1: sent and outstanding, 2: acknowledged
            out += [f"    int {PREFIX}sent_{goal}_{h.number} = 0;"
                    for h in sent(plan, self.robot)]
            out += [f"    int {PREFIX}told_{goal}_{mate} = 0;" for mate in self.mates]
        return out

    def connect(self) -> list[str]:
        return [f"    void {PREFIX}connect() {{", "        StartConnection();",
                f"        Subscribe({self.to(self.robot)});", "    }"]

    def serve(self) -> list[str]:
        out = [f"    void {PREFIX}serve() {{", "        StartConnection();",
               f"        {PREFIX}tick = {PREFIX}tick + 1;",
               f"        boolean {PREFIX}again = {PREFIX}tick >= {RETRANSMIT_TICKS};",
               f"        if ({PREFIX}again) {{", f"            {PREFIX}tick = 0;", "        }"]
        for goal, (_, _, plan) in enumerate(self.plans.goals, 1):
            for h in received(plan, self.robot):
                name = handover_name(goal, h)
                out += self._acknowledge(name, goal, h.sender,
                                         f"{PREFIX}got_{goal}_{h.number} = true;")
            for h in sent(plan, self.robot):
                out += self._outstanding(handover_name(goal, h), goal, h.receiver,
                                         f"{PREFIX}sent_{goal}_{h.number}")
            for number, mate in enumerate(self.mates, 1):
                out += self._acknowledge(
                    failure_name(goal, mate, self.robot), goal, mate,
                    f"{PREFIX}failed_{goal} = true;",
                    f"{PREFIX}failed_by_{goal} = {number};")
                out += self._outstanding(failure_name(goal, self.robot, mate), goal, mate,
                                         f"{PREFIX}told_{goal}_{mate}")
        return out + ["    }"]

    def _acknowledge(self, name, goal, sender, *then):
        """Every copy of this round's message is acknowledged (a duplicate means
        the sender missed an acknowledgement), and so is a late copy of the round
        before."""
        return [f"        while (ReceivedMessage({self.message(name, goal)})) {{",
                *(f"            {line}" for line in then),
                f"            Publish({self.to(sender)}, "
                f"{self.message(name, goal, ack=True)});", "        }",
                f"        while (ReceivedMessage({self.message(name, goal, back=1)})) {{",
                f"            Publish({self.to(sender)}, "
                f"{self.message(name, goal, back=1, ack=True)});", "        }"]

    def _outstanding(self, name, goal, receiver, state):
        return [f"        while (ReceivedMessage({self.message(name, goal, ack=True)})) {{",
                f"            {state} = 2;", "        }",
                f"        if ({PREFIX}again && {state} == 1) {{",
                f"            Publish({self.to(receiver)}, {self.message(name, goal)});",
                "        }"]

    def achieve(self, goal: int, plan: TeamPlan) -> list[str]:
        failed = f"{PREFIX}failed_{goal}"
        out = [f"    void {PREFIX}achieve_{goal}() {{",
               f"        {self.round(goal)} = {self.round(goal)} + 1;",
               f"        {failed} = false;"]
        out += [f"        {PREFIX}got_{goal}_{h.number} = false;"
                for h in received(plan, self.robot)]
        out += [f"        {PREFIX}sent_{goal}_{h.number} = 0;" for h in sent(plan, self.robot)]
        out += [f"        {PREFIX}told_{goal}_{mate} = 0;" for mate in self.mates]
        for stage in part(plan, self.robot):
            action = plan.steps[stage.step].action
            out.append(f"        {PREFIX}serve();")
            for h in stage.waits:
                out += [f"        while (!{PREFIX}got_{goal}_{h.number} && !{failed}) {{",
                        f"            Delay({WAIT_MS});", f"            {PREFIX}serve();",
                        "        }"]
            # a mate's failure stops this robot before its next step
            out += [f"        if ({failed}) {{", f"            {PREFIX}stop_{goal}();",
                    "            return;", "        }"]
            call = f"{action.metamethod}({', '.join(map(str, action.numbers))})"
            repair = self.repairs.of(goal, stage.step) if self.repairs else None
            if repair is not None:
                # the step as an on-board goal: a failure is replanned around
                out += [f"        if (!{ACHIEVE}({repair.number})) {{",
                        *self.failed_step(goal, action.text),
                        f"            {PREFIX}fail_{goal}();", "            return;", "        }"]
            elif can_fail(plan, stage):
                out += [f"        if (!{call}) {{", *self.failed_step(goal, action.text),
                        f"            {PREFIX}fail_{goal}();", "            return;", "        }"]
            else:
                out.append(f"        {call};")
            if repair is None and self.repairs is not None and self.repairs.tables:
                out += [f"        {OBSERVE}({fact}, {'true' if holds else 'false'});"
                        for fact, holds in self.repairs.observed(action)]
            for h in stage.sends:
                out += [f"        {PREFIX}sent_{goal}_{h.number} = 1;",
                        f"        Publish({self.to(h.receiver)}, "
                        f"{self.message(handover_name(goal, h), goal)});"]
        return out + [f"        {PREFIX}finish_{goal}();", "    }"]

    def finish(self, goal: int, plan: TeamPlan) -> list[str]:
        outstanding = [f"{PREFIX}sent_{goal}_{h.number} == 1" for h in sent(plan, self.robot)]
        outstanding += [f"{PREFIX}told_{goal}_{mate} == 1" for mate in self.mates]
        out = [f"    void {PREFIX}finish_{goal}() {{"]
        if outstanding:
            out += [f"        while ({' || '.join(outstanding)}) {{",
                    f"            Delay({WAIT_MS});", f"            {PREFIX}serve();",
                    "        }"]
        return out + ["    }"]

    def failed_step(self, goal: int, step: str) -> list[str]:
        """What a robot says when its step fails (the literal where it fails: a
        string parameter would be a String on the Shield-Bot)."""
        if not self.logs:
            return []
        told = ", ".join(self.mates) or "no one"
        said = f"colc team: {step} failed; goal {goal} given up, telling {told}"
        return [f"            Log({_str(said)});"]

    def fail(self, goal: int) -> list[str]:
        out = [f"    void {PREFIX}fail_{goal}() {{", f"        {PREFIX}failed_{goal} = true;"]
        for mate in self.mates:
            out += [f"        {PREFIX}told_{goal}_{mate} = 1;",
                    f"        Publish({self.to(mate)}, "
                    f"{self.message(failure_name(goal, self.robot, mate), goal)});"]
        return out + [f"        {PREFIX}finish_{goal}();", "    }"]

    def stop(self, goal: int) -> list[str]:
        out = [f"    void {PREFIX}stop_{goal}() {{"]
        if self.logs:
            for number, mate in enumerate(self.mates, 1):
                out += [f"        if ({PREFIX}failed_by_{goal} == {number}) {{",
                        f'            Log("colc team: {mate} failed a step; goal {goal} stopped");',
                        "        }"]
        return out + [f"        {PREFIX}finish_{goal}();", "    }"]


def robot_members(plans: Team, robot: str, logs: bool = False,
                  repairs: PartRepairs | None = None) -> str:
    """The generated members of one robot's script, as CommonLang text (`repairs`:
    its teamrepair.PartRepairs)."""
    return RobotProgram(plans, robot, logs, repairs).text()
