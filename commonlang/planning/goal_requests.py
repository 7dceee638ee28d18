"""Goals at run time (docs/language.md#goals-at-run-time): a script whose world block
says `goals from "TOPIC";` takes goals as MQTT messages on TOPIC while it runs,
checks them against its world, plans them on board with the executor of its own
goals, and answers on TOPIC/answers.

The message formats, shared by the robots' programs and `colc goal send`:

    goal ID: placed(cup, office) && at(hall)      a request (ID: letters, digits, - _ .)
    achieved ID                                   the goal holds
    given up ID: why                              unreachable, search limit, failures,
                                                  never holds FACT
    error ID: what is wrong                       the request does not fit the world

The answers are short, the same on every robot, so that they fit the Shield-Bot's
32-byte payloads (backends/cpp/goal_requests.py): an answer with an id of up to
id_limit(payload limit) characters is whole; one that repeats a longer part of the
request is cut at the script's smallest payload limit, on every robot alike.

This module holds the compile-time side: the checks of the `goals from` line, what
the back end needs to read a request on the robot (GoalRequests, beside the goal
tables), and the CommonLang members through which the back end's code reaches the
script's MQTT metamethods.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.frontend import syntax as s
from commonlang.messaging.topics import topic_problem

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.planning.domain import Domain, Grounded, World
    from commonlang.robots.model import Robot

SERVE = "colc_goal_serve"
LISTEN = "colc_goal_listen"
ANSWER = "colc_goal_answer"
ANSWERS = "/answers"
NOTE = "docs/language.md#goals-at-run-time"
# the metamethods the members call
NEEDED = {
    "StartConnection": "meta void StartConnection();",
    "Subscribe": "meta void Subscribe(string topic);",
    "Publish": "meta void Publish(string topic, string message);",
}
# what an `achieve` gives up with (the executor's reason numbers), as an answer says
GIVEN_UP = {1: "unreachable", 2: "search limit", 3: "failures"}
# the characters an id may have (ASCII only: the same test on every robot)
ID_CHARACTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_."
# what the Python back end's MQTT link takes when its configuration says nothing
PYTHON_PAYLOAD_LIMIT = 1024
# the longest answer but for its id: "given up ID: search limit"
_LONGEST_ANSWER = len("given up : ") + max(len(why) for why in GIVEN_UP.values())


def id_limit(payload_limit: int) -> int:
    """The longest id whose every answer fits a payload of `payload_limit` bytes."""
    return payload_limit - _LONGEST_ANSWER


@dataclass(frozen=True)
class GoalRequests:
    """What a robot needs to read a goal it receives: the topic, the facts its kinds
    know (name -> object types), the world's objects (name -> type), the facts that
    hold for good (static), and by elimination those that never hold."""

    topic: str
    facts: tuple                # (name, (type, ...)), by name
    objects: tuple              # (name, type), in the world block's order
    holding: tuple              # texts of the static facts that hold
    # the same as (name, (object, ...)): the facts that change in the goal tables'
    # order (their bit numbers), and the static facts that hold
    dynamic: tuple = ()
    holding_facts: tuple = ()
    # the longest answer every robot of the script can send (the smallest payload
    # limit): all of them cut answers there and take ids as long as it allows, so
    # that they answer alike
    answer_limit: int = PYTHON_PAYLOAD_LIMIT

    @property
    def answers(self) -> str:
        return self.topic + ANSWERS

    @property
    def id_limit(self) -> int:
        return max(0, id_limit(self.answer_limit))


def goal_topic(script: s.Script, reporter: Reporter, file: str) -> str | bool | None:
    """The script's `goals from` topic (a str), None when it has none, or False after
    an error (reported at the line)."""
    topics = [t for world in script.worlds[:1] for t in world.goal_topics]
    if not topics:
        return None
    for extra in topics[1:]:
        reporter.error("a world block takes goals from one topic only", file, extra.line,
                       extra.col, len("goals"),
                       notes=[f"the first is at line {topics[0].line}", NOTE], code="E0663")
    literal = topics[0].topic
    if not isinstance(literal, s.StringLiteral):
        reporter.error("the topic goals come from must be a string", file, literal.line,
                       literal.col, 1, notes=['goals from "robots/ev3/goals";', NOTE],
                       code="E0660")
        return False
    problem = topic_problem(literal.value) or topic_problem(literal.value + ANSWERS)
    if problem:
        reporter.error(f"goals cannot come from topic {literal.value!r}: {problem}", file,
                       literal.line, literal.col, literal.length,
                       notes=["the robot subscribes to it and answers on TOPIC/answers, "
                              "so it is a plain topic (no wildcards)", NOTE], code="E0660")
        return False
    return literal.value if len(topics) == 1 else False


def check_script(script: s.Script, program: s.Program, robots: Mapping[tuple[str, str], Robot],
                 reporter: Reporter, file: str) -> bool:
    """Whether a script with `goals from` can take goals: it declares the MQTT
    metamethods the answers go through, has a loop() (where goals are served), and
    every robot kind runs the Python back end's MQTT link."""
    place = script.worlds[0].goal_topics[0]
    ok = True
    declared = {m.name for m in program.metamethods}
    missing = [name for name in NEEDED if name not in declared]
    if missing:
        reporter.error(f"goals at run time need the MQTT metamethods {', '.join(missing)}",
                       file, place.line, place.col, len("goals"),
                       notes=["declare them in the metamethodscollection: " +
                              " ".join(NEEDED[n] for n in missing), NOTE], code="E0661")
        ok = False
    if not any(m.name == "loop" for m in script.methods):
        reporter.error(f"script '{script.name}' takes goals at the start of every loop() "
                       "pass but has no loop()", file, place.line, place.col, len("goals"),
                       notes=["void loop() { StartConnection(); Idle(100); }", NOTE],
                       code="E0661")
        ok = False
    for pair in script.targets:
        robot = robots.get((pair.kind, pair.config))
        if robot is None:
            continue
        if not takes_goals(robot):
            reporter.error(f"robot kind '{robot.kind.name}' cannot take goals at run time "
                           "yet: the MQTT links that read them are the Python back end's "
                           "(the EV3, the Raspberry Pi) and the Uno's colc bridge (the "
                           "Shield-Bot)", file, place.line, place.col, len("goals"),
                           notes=["`colc explain E0662` says why the others do not, with "
                                  "the figures", NOTE],
                           code="E0662")
            ok = False
    return ok


def takes_goals(robot: Robot) -> bool:
    """Whether a robot's MQTT link hands goal requests to the goal service: the
    Python back end's link (its queue holds whole payloads), or a C++ robot kind
    whose link has the hook for them (colcGoalOffered, backends/cpp/goal_requests.py)."""
    subscribe = robot.kind.metamethods.get("Subscribe")
    body = getattr(getattr(subscribe, "body", None), "text", "") or str(
        getattr(subscribe, "body", ""))
    return "mqtt_link()" in body or any("colcGoalOffered" in (h.code.text or "")
                                        for h in robot.helpers)


def payload_limit(robot: Robot) -> int | None:
    """The robot configuration's MQTT_PAYLOAD_LIMIT, or None when it sets none (the
    Python links then take PYTHON_PAYLOAD_LIMIT bytes)."""
    for constant in robot.config.constants:
        if constant.name == "MQTT_PAYLOAD_LIMIT" and isinstance(constant.value, int):
            return constant.value
    return None


def check_payloads(requests: GoalRequests, script: s.Script,
                   robots: Mapping[tuple[str, str], Robot], reporter: Reporter,
                   file: str) -> None:
    """Requests and answers must fit the payload limit of every robot that takes
    them: an id of at least a few characters, and a request for any one fact of the
    world with a one-character id (a world whose names are too long for the
    Shield-Bot's 32 bytes is an error at `goals from`)."""
    place = script.worlds[0].goal_topics[0]
    longest = max((f"goal x: {name}({', '.join(args)})" for name, args in requests.dynamic),
                  key=lambda text: len(text.encode()), default="")
    for pair in script.targets:
        robot = robots.get((pair.kind, pair.config))
        limit = None if robot is None else payload_limit(robot)
        if limit is None:
            continue
        if id_limit(limit) < 2:
            reporter.error(f"robot '{pair.config}' cannot answer goals: its payload limit "
                           f"MQTT_PAYLOAD_LIMIT of {limit} bytes leaves no room for an id "
                           f"(answers take {_LONGEST_ANSWER} bytes and the id)", file,
                           place.line, place.col, len("goals"),
                           notes=[f"give it MQTT_PAYLOAD_LIMIT {_LONGEST_ANSWER + 8} or "
                                  "more", NOTE], code="E0665")
        elif len(longest.encode()) > limit:
            reporter.error(f"a goal request for one fact of this world takes up to "
                           f"{len(longest.encode())} bytes ('{longest}'), more than the "
                           f"{limit}-byte payload limit of robot '{pair.config}'", file,
                           place.line, place.col, len("goals"),
                           notes=["give the world's objects shorter names, or the robot a "
                                  "higher MQTT_PAYLOAD_LIMIT (the Uno takes up to 64)",
                                  NOTE], code="E0665")


def requests_of(topic: str, domain: Domain, world: World, grounded: Grounded,
                script: s.Script, robots: Mapping[tuple[str, str], Robot]) -> GoalRequests:
    """The GoalRequests of a checked script."""
    from commonlang.planning.domain import fact_text

    facts = tuple(sorted((name, tuple(fact.types)) for name, fact in domain.facts.items()))
    holding = sorted(grounded.static, key=fact_text)
    limits = [payload_limit(robots[(p.kind, p.config)]) or PYTHON_PAYLOAD_LIMIT
              for p in script.targets if (p.kind, p.config) in robots]
    return GoalRequests(topic, facts, tuple(world.objects.items()),
                        tuple(fact_text(f) for f in holding),
                        tuple((name, tuple(args)) for name, args in grounded.dynamic),
                        tuple((name, tuple(args)) for name, args in holding),
                        min(limits, default=PYTHON_PAYLOAD_LIMIT))


def members(requests: GoalRequests) -> str:
    """The CommonLang members of a script that takes goals: the service (its body
    written by the back end), and the MQTT calls it makes through the language."""
    def quoted(text):
        return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'

    return "\n".join([
        f"    void {SERVE}() {{",
        "    }",
        f"    void {LISTEN}() {{",
        "        StartConnection();",
        f"        Subscribe({quoted(requests.topic)});",
        "    }",
        f"    void {ANSWER}(string text) {{",
        f"        Publish({quoted(requests.answers)}, text);",
        "    }",
    ]) + "\n"


def serve_in_loop(script: s.Script) -> None:
    """Put a call of the service first in the script's loop(): goals are taken at the
    start of every pass, where no goal of the script's own is running."""
    loop = next(m for m in script.methods if m.name == "loop")
    line, col = loop.line, loop.col
    call = s.CallStmt(line, col, s.Call(line, col, SERVE, []))
    call.generated = True
    loop.body.statements.insert(0, call)


# ----- a goal's text, as `colc goal send` reads it before sending -------------------

_FACT = None


def read_goal(text: str, reporter: Reporter, file: str = "goal") -> list[s.Fact]:
    """The facts of a goal's text (`placed(cup, office) && at(hall)`) as syntax.Fact
    nodes on line 1 of `file`, with the columns of their names and objects; a part
    that is not a fact is error E0664 at it (and the list is then incomplete)."""
    import re

    global _FACT
    if _FACT is None:
        _FACT = re.compile(r"\s*([A-Za-z_]\w*)\s*\("
                           r"\s*((?:[A-Za-z_]\w*\s*(?:,\s*[A-Za-z_]\w*\s*)*)?)"
                           r"\)\s*$")
    facts, start = [], 0
    for part in text.split("&&"):
        match = _FACT.match(part)
        if match is None:
            col = start + len(part) - len(part.lstrip()) + 1
            reporter.error(f"{part.strip()!r} is not a fact" if part.strip() else
                           "a fact is missing here", file, 1, col, max(1, len(part.strip())),
                           notes=["a goal is facts joined by &&: placed(cup, office) && "
                                  "at(hall)", NOTE], code="E0664")
        else:
            args, cols = [], []
            for word in re.finditer(r"[A-Za-z_]\w*", match.group(2)):
                args.append(word.group())
                cols.append(start + match.start(2) + word.start() + 1)
            facts.append(s.Fact(1, start + match.start(1) + 1, match.group(1), args, cols))
        start += len(part) + 2
    return facts
