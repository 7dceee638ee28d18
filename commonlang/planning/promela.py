"""A Promela model of one goal of a team, for SPIN (spin.py): every robot a
proctype running its part (handover.part, the same stages its CommonLang is
written from), every message its code sends and waits for, and a network that
may lose any message.

- **World.** Each fact a step needs or changes is a `bool`; a step asserts its
  preconditions and applies its effects atomically, so an order of steps the
  hand-overs allow in which a step cannot run is an assertion violation.
- **Network.** A message goes into the receiver's mailbox (a channel of
  MAILBOX messages; a robot takes any message of it, as ReceivedMessage takes
  any matching one from its queue) or is lost: at any send while the run has
  lost fewer than MAX_LOSS, and always when the mailbox is full. Loss is
  bounded: with unbounded loss "the network loses everything" is a run no
  protocol finishes. The mailbox is an abstraction of the robots' queues (4
  messages on the Uno, 32 on the EV3, each dropping its oldest when full, served
  every 20 ms against a copy every 200 ms): the model has no time, and with a
  mailbox of 1 SPIN finds a livelock in which each robot's one slot always
  holds the other's resent copy when an acknowledgement comes, which those
  rates rule out; 2 is the smallest mailbox without one.
- **Protocols.** `current`: the protocol of handover.py, as teamprogram.py
  writes it: the service drains the mailbox (acknowledging every hand-over
  copy), then resends what is outstanding; a wait serves until its hand-over
  is there, blocking only when nothing can arrive and nothing is outstanding
  (where the real robot would spin for ever: a deadlock). `answer-once`: the
  protocol before issue 23, kept to show the checker refutes it: the sender
  republishes until its ok before doing anything else, the receiver
  acknowledges once.
- **Failures.** Up to MAX_FAILURES steps that can fail (a boolean action such
  as GoTo) fail. A step its robot can repair (teamrepair.py) is then either
  repaired, which the model shows as the step's own effects (a repair uses only
  the robot's private facts and reaches what the rest of its part needs, which
  for the rest of the run is as good), or given up; any other failed step is
  given up: the robot tells each mate (a failure message, resent until
  acknowledged) and takes no further step; a mate stops before its next step.
  `untold` is the current protocol with a robot that gives up without telling
  its mates, kept to show the checker finds that bug.
- **Property.** `ltl finished { <> ((goal || a step failed) && every robot
  done) }`, checked for
  acceptance cycles under weak fairness (`pan -a -f`, spin.py): a violated
  precondition, a run that blocks before it is done (a deadlock; blocking in
  the idle service after it is done is a valid end, label `end_idle`) and a
  run that resends for ever without finishing all refute the split. Weak
  fairness: a robot that can go on is not ignored for ever; a chance of losing
  a message is not a promise to deliver one, hence MAX_LOSS.

`printf("MSC: ...")` lines make SPIN's replay of a counterexample a message
sequence (spin.py reads them back).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.planning.domain import fact_text
from commonlang.planning.handover import can_fail, handover_name, part, received, sent

if TYPE_CHECKING:
    from commonlang.planning.team import TeamPlan

MAILBOX = 2
PROTOCOLS = ("current", "answer-once", "untold")


@dataclass(frozen=True)
class Model:
    text: str
    facts: dict                 # fact -> its Promela name
    robots: list


class _Writer:
    def __init__(self, plan, goal, protocol, max_loss, max_failures, repairable=frozenset()):
        if protocol not in PROTOCOLS:
            raise ValueError(f"no protocol {protocol!r}; one of {PROTOCOLS}")
        self.plan, self.goal, self.protocol, self.max_loss = plan, goal, protocol, max_loss
        self.repairable = frozenset(repairable)     # step indices
        self.robots = [m.robot for m in plan.members]
        # the old protocol ignored a failed step: its model has none
        self.max_failures = 0 if protocol == "answer-once" else max_failures
        self.failing = [r for r in self.robots
                        if any(can_fail(plan, s) for s in part(plan, r))] \
            if self.max_failures else []
        touched = set(plan.goal)
        for step in plan.steps:
            touched |= step.action.pre | step.action.add | step.action.delete
        self.facts = {f: f"f{i}" for i, f in enumerate(sorted(touched))}

    def msg(self, handover, ack=False):
        return f"h{handover.number}" + ("ok" if ack else "")

    def fail_msg(self, robot, mate, ack=False):
        """The failure `robot` tells `mate`, or mate's acknowledgement of it."""
        return f"f{self.robots.index(robot)}to{self.robots.index(mate)}" + ("ok" if ack else "")

    def mates(self, robot):
        return [r for r in self.robots if r != robot]

    def failures_in(self, robot):
        """(failing robot, mate) of the failures `robot` may be told."""
        return [(r, robot) for r in self.failing if r != robot]

    # --- the parts every model has -------------------------------------------
    def header(self):
        names = [self.msg(h, ack) for h in self.plan.handovers for ack in (False, True)]
        names += [self.fail_msg(r, m, ack) for r in self.failing for m in self.mates(r)
                  for ack in (False, True)]
        out = [f"/* colc: goal {self.goal} of the team {', '.join(self.robots)}, "
               f"protocol {self.protocol} */",
               f"#define MAX_LOSS {self.max_loss}",
               f"#define MAX_FAILURES {self.max_failures}"]
        if names:
            out.append(f"mtype = {{ {', '.join(names)} }};")
        else:
            out.append("mtype = { none };")
        out += [f"chan to_{r} = [{MAILBOX}] of {{ mtype }};" for r in self.robots]
        out.append("byte lost = 0;")
        out.append("byte failures = 0;")
        out += [f"bool failed_{r} = false;   /* a step of {r} failed */" for r in self.failing]
        out += [f"bool done_{r} = false;" for r in self.robots]
        out += [f"bool {name} = {'true' if fact in self.plan.start else 'false'};"
                f"   /* {fact_text(fact)} */" for fact, name in self.facts.items()]
        return out

    def send(self, sender, receiver, message, text, indent):
        """A publication the network may lose (any, within MAX_LOSS; always when the
        receiver's queue is full)."""
        pad = " " * indent
        return [f"{pad}atomic {{",
                f"{pad}    if",
                f"{pad}    :: nfull(to_{receiver}) -> to_{receiver}!{message}; "
                f'printf("MSC: {sender} -> {receiver}: {text}\\n")',
                f"{pad}    :: lost < MAX_LOSS -> lost++; "
                f'printf("MSC: {sender} -> {receiver}: {text} (lost)\\n")',
                f"{pad}    :: full(to_{receiver}) -> "
                f'printf("MSC: {sender} -> {receiver}: {text} (queue full, dropped)\\n")',
                f"{pad}    fi",
                f"{pad}}}"]

    def step(self, robot, index, indent=4):
        action = self.plan.steps[index].action
        pad = " " * indent
        pre = " && ".join(self.facts[f] for f in sorted(action.pre)) or "true"
        effects = [f"{self.facts[f]} = false" for f in sorted(action.delete - action.add)]
        effects += [f"{self.facts[f]} = true" for f in sorted(action.add)]
        return [f"{pad}atomic {{",
                f'{pad}    printf("MSC: {robot} {action.text}\\n");',
                f"{pad}    assert({pre});   /* {action.text} can run */",
                *(f"{pad}    {e};" for e in effects),
                f"{pad}}}"]

    def ltl(self):
        """Every robot done, with the goal reached unless a step failed."""
        goal = " && ".join(self.facts[f] for f in sorted(self.plan.goal)) or "true"
        if self.failing:
            goal = f"(({goal}) || {' || '.join(f'failed_{r}' for r in self.failing)})"
        done = [f"done_{r}" for r in self.robots]
        return [f"ltl finished {{ <> ({' && '.join([goal] + done)}) }}"]

    def text(self):
        out = self.header()
        for robot in self.robots:
            body = (self.answer_once(robot) if self.protocol == "answer-once"
                    else self.current(robot))
            out += ["", f"active proctype {robot}() {{", *body, "}"]
        out += [""] + self.ltl()
        return "\n".join(out) + "\n"

    # --- the protocol the generated code runs (teamprogram.py) ----------------
    def current(self, robot):
        got = {h.number: f"got{h.number}" for h in received(self.plan, robot)}
        mine = sent(self.plan, robot)
        out = [f"    bool {v} = false;" for v in got.values()]
        out += [f"    byte sent{h.number} = 0;   /* 1 outstanding, 2 acknowledged */"
                for h in mine]
        out.append("    bool failed = false;   /* its own step or a mate's failed */")
        if robot in self.failing:
            out += [f"    byte told{self.robots.index(m)} = 0;" for m in self.mates(robot)]
        for stage in part(self.plan, robot):
            out += self.serve(robot, blocking=False)
            for h in stage.waits:
                out += ["    do", f"    :: got{h.number} || failed -> break",
                        f"    :: !got{h.number} && !failed && {self.busy(robot)} ->"]
                out += self.serve(robot, blocking=True, indent=8)
                out.append("    od;")
            # a mate's failure stops the robot before its next step
            out += ["    if", "    :: failed -> goto finish", "    :: else -> skip", "    fi;"]
            if robot in self.failing and can_fail(self.plan, stage):
                out += self.failure(robot, stage)
            out += self.step(robot, stage.step)
            for h in stage.sends:
                out.append(f"    sent{h.number} = 1;")
                out += self.send(robot, h.receiver, self.msg(h),
                                 handover_name(self.goal, h), 4)
        outstanding = self.outstanding(robot)
        out.append("finish:")
        if outstanding != "false":
            out += ["    do", f"    :: !{outstanding} -> break",
                    f"    :: {outstanding} ->"]
            out += self.serve(robot, blocking=True, indent=8)
            out.append("    od;")
        out.append(f"    done_{robot} = true;")
        # the loop() passes: answering what still comes, for ever
        if self.busy(robot, resend=False) != "(false)":
            out += ["end_idle:", "    do", f"    :: {self.busy(robot, resend=False)} ->"]
            out += self.serve(robot, blocking=True, indent=8)
            out.append("    od")
        return out

    def failure(self, robot, stage):
        """The step may fail (within MAX_FAILURES): a step the robot can repair is
        repaired (the step's effects follow) or given up; given up, the robot
        tells every mate and takes no further step."""
        action = self.plan.steps[stage.step].action
        out = ["    if", "    :: failures < MAX_FAILURES ->",
               f'        atomic {{ printf("MSC: {robot} {action.text} fails\\n"); '
               "failures++ };"]
        give_up = [f"failed = true; failed_{robot} = true;"]
        if self.protocol != "untold":
            for mate in self.mates(robot):
                give_up.append(f"told{self.robots.index(mate)} = 1;")
                give_up += self.send(robot, mate, self.fail_msg(robot, mate),
                                     f"{robot} failed", 0)
        give_up.append("goto finish")
        if stage.step in self.repairable:
            out += ["        if",
                    f'        :: printf("MSC: {robot} replans its own part\\n")',
                    "        :: true ->", *(f"            {line}" for line in give_up),
                    "        fi"]
        else:
            out += [f"        {line}" for line in give_up]
        return out + ["    :: true -> skip", "    fi;"]

    def outstanding(self, robot):
        """What the robot sent and waits to be acknowledged, as a condition."""
        parts = [f"sent{h.number} == 1" for h in sent(self.plan, robot)]
        if robot in self.failing:
            parts += [f"told{self.robots.index(m)} == 1" for m in self.mates(robot)]
        return "(" + " || ".join(parts) + ")" if parts else "false"

    def busy(self, robot, resend=True):
        """Something for the service to do: a message in the mailbox, or (with
        resend) something of its own outstanding."""
        polls = [f"to_{robot}??[{self.msg(h)}]" for h in received(self.plan, robot)]
        polls += [f"to_{robot}??[{self.msg(h, True)}]" for h in sent(self.plan, robot)]
        polls += [f"to_{robot}??[{self.fail_msg(r, m)}]" for r, m in self.failures_in(robot)]
        if robot in self.failing:
            polls += [f"to_{robot}??[{self.fail_msg(robot, m, True)}]"
                      for m in self.mates(robot)]
        if resend and self.outstanding(robot) != "false":
            polls.append(self.outstanding(robot))
        return "(" + (" || ".join(polls) or "false") + ")"

    def serve(self, robot, blocking, indent=4):
        """colc_team_serve(): drain the mailbox, acknowledging every copy of a
        hand-over or failure and noting acknowledgements; then resend what is
        outstanding."""
        pad = " " * indent
        branches = []
        for h in received(self.plan, robot):
            branches.append([f"{pad}:: to_{robot}??{self.msg(h)} -> got{h.number} = true;"] +
                            self.send(robot, h.sender, self.msg(h, True),
                                      handover_name(self.goal, h) + "ok", indent + 4))
        for h in sent(self.plan, robot):
            branches.append([f"{pad}:: to_{robot}??{self.msg(h, True)} -> "
                             f"sent{h.number} = 2"])
        for failing, _ in self.failures_in(robot):
            branches.append([f"{pad}:: to_{robot}??{self.fail_msg(failing, robot)} -> "
                             "failed = true;"] +
                            self.send(robot, failing, self.fail_msg(failing, robot, True),
                                      f"{failing}'s failure ok", indent + 4))
        if robot in self.failing:
            for mate in self.mates(robot):
                branches.append([f"{pad}:: to_{robot}??{self.fail_msg(robot, mate, True)} -> "
                                 f"told{self.robots.index(mate)} = 2"])
        out = []
        if branches:
            # (not `else`: SPIN refuses it beside a receive)
            out.append(f"{pad}do")
            for branch in branches:
                out += branch
            out += [f"{pad}:: !{self.busy(robot, resend=False)} -> break", f"{pad}od;"]
        for h in sent(self.plan, robot):
            out += [f"{pad}if", f"{pad}:: sent{h.number} == 1 ->"]
            out += self.send(robot, h.receiver, self.msg(h),
                             handover_name(self.goal, h) + " (again)", indent + 4)
            out += [f"{pad}:: else -> skip", f"{pad}fi;"]
        if robot in self.failing:
            for mate in self.mates(robot):
                out += [f"{pad}if", f"{pad}:: told{self.robots.index(mate)} == 1 ->"]
                out += self.send(robot, mate, self.fail_msg(robot, mate),
                                 f"{robot} failed (again)", indent + 4)
                out += [f"{pad}:: else -> skip", f"{pad}fi;"]
        return out or [f"{pad}skip;"]

    # --- the protocol before issue 23 -----------------------------------------
    def answer_once(self, robot):
        out = []
        for stage in part(self.plan, robot):
            for h in stage.waits:
                # while (!ReceivedMessage(h)) ...; Publish(ok) once
                out += [f"    to_{robot}??{self.msg(h)};",
                        f'    printf("MSC: {robot} takes {handover_name(self.goal, h)}\\n");']
                out += self.send(robot, h.sender, self.msg(h, True),
                                 handover_name(self.goal, h) + "ok", 4)
            out += self.step(robot, stage.step)
            for h in stage.sends:
                # while (!ReceivedMessage(ok)) { Publish(h); ... }
                out += ["    do", f"    :: to_{robot}??{self.msg(h, True)} -> break",
                        f"    :: !to_{robot}??[{self.msg(h, True)}] ->"]
                out += self.send(robot, h.receiver, self.msg(h),
                                 handover_name(self.goal, h), 8)
                out.append("    od;")
        out.append(f"    done_{robot} = true")
        return out


def model(plan: TeamPlan, goal: int = 1, protocol: str = "current", max_loss: int = 2,
          max_failures: int = 1, repairable: frozenset[int] = frozenset()) -> Model:
    """The Promela model of goal number `goal`'s team plan under `protocol`, in
    which up to `max_failures` steps that can fail do; a step of `repairable`
    (plan indices) that fails may be repaired by its robot."""
    writer = _Writer(plan, goal, protocol, max_loss, max_failures, repairable)
    return Model(writer.text(), writer.facts, writer.robots)
