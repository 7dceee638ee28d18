"""`colc goal send FILE --target SCRIPT "GOAL"`: send a robot a goal at run time
(docs/language.md#goals-at-run-time).

The goal is read and checked against the script's world here first, with the checks
`achieve` gets (a located error in the goal's text otherwise); then it is published
on the topic the script's `goals from` names, as `goal ID: FACTS`. With `--wait`
the command waits for the robot's answer on TOPIC/answers and prints it: exit
status 0 when the goal was achieved, 1 when the robot gave it up, refused it, or
did not answer in time.
"""

from __future__ import annotations

import argparse
import secrets
from typing import TYPE_CHECKING

from commonlang.cli.options import add_config_path_option
from commonlang.diagnostics import CompileError, Reporter
from commonlang.exit_status import UsageError

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("goal", help="send a running robot a goal over MQTT",
                       description="Goals at run time: send a robot whose script takes "
                                   "goals (`goals from \"TOPIC\";`) a goal to plan and "
                                   "achieve on board.")
    verbs = p.add_subparsers(dest="verb", metavar="VERB")
    verbs.required = True
    send = verbs.add_parser("send", help="check a goal against the script's world and "
                                         "publish it",
                            description="Check GOAL against the world of the script "
                                        "and publish it on its goal topic.")
    send.add_argument("script", help="the .commonlang file the robot runs")
    send.add_argument("goal", help='the goal, as achieve writes it: "placed(cup, office) '
                                   '&& at(hall)"')
    send.add_argument("--target", metavar="SCRIPT",
                      help="the script of FILE the robot runs (needed when FILE has several)")
    send.add_argument("--broker", metavar="URL", default="mqtt://127.0.0.1",
                      help="mqtt://[user[:password]@]host[:port] (default mqtt://127.0.0.1)")
    send.add_argument("--id", metavar="ID", help="the request's id (default: a random one)")
    send.add_argument("--wait", metavar="DURATION",
                      help="wait this long for the robot's answer (e.g. 30s) and print it")
    add_config_path_option(send)
    send.set_defaults(func=run_send, failed_note="nothing was sent")


def _requests(args):
    """(ScriptPlans, GoalRequests) of the script the goal is for."""
    from commonlang.driver import check_source
    from commonlang.frontend.source import read_source

    source = read_source(args.script, "CommonLang file")
    front = check_source(source, args.config_path)
    if front.reporter.errors:
        raise CompileError(sorted(front.reporter.diagnostics,
                                  key=lambda d: (d.file, d.line, d.col)))
    taking = {name: plans for name, plans in front.plans.items()
              if getattr(getattr(plans, "tables", None), "requests", None) is not None}
    if args.target is None:
        if len(taking) != 1:
            names = ", ".join(sorted(taking)) or "none"
            raise UsageError(f"give --target: the scripts of {args.script} that take goals "
                             f"at run time are {names}")
        args.target = next(iter(taking))
    if args.target not in taking:
        raise UsageError(f"script '{args.target}' of {args.script} takes no goals at run "
                         "time: its world block needs goals from \"TOPIC\"; "
                         "(docs/language.md#goals-at-run-time)")
    plans = taking[args.target]
    return plans, plans.tables.requests


def run_send(args: argparse.Namespace, console: Console) -> int:
    from commonlang.messaging.bridge import BridgeError, parse_broker
    from commonlang.planning.domain import check_fact
    from commonlang.planning.goal_requests import read_goal
    from commonlang.platform.options import parse_duration

    wait_s = parse_duration("--wait", args.wait) / 1000.0 if args.wait else 0.0
    ident = args.id or secrets.token_hex(3)
    if not ident or any(not (ch.isalnum() or ch in "-_.") for ch in ident):
        raise UsageError(f"--id {ident!r}: write letters, digits, - _ or .")
    try:
        broker = parse_broker(args.broker)
    except BridgeError as exc:
        raise UsageError(f"--broker: {exc}") from None
    plans, requests = _requests(args)
    # the goal's own text is the "file" its errors point into
    where = "goal"
    console.source(where, args.goal)
    reporter = Reporter()
    facts = read_goal(args.goal, reporter, where)
    for fact in facts:
        check_fact(fact, plans.domain, plans.world, reporter, where)
    if reporter.errors:
        raise CompileError(reporter.diagnostics)
    if len(ident) > requests.id_limit:
        raise UsageError(f"--id {ident!r}: the script's robots take ids of up to "
                         f"{requests.id_limit} characters (so that every answer fits "
                         f"{requests.answer_limit} bytes)")
    text = " && ".join(f"{f.name}({', '.join(f.args)})" for f in facts)
    message = f"goal {ident}: {text}"
    _check_length(message, facts, ident, requests, where)
    from commonlang.messaging.goal_client import GoalClient, GoalClientError

    try:
        with GoalClient(broker) as client:
            if wait_s:
                client.listen(requests.answers)
            client.publish(requests.topic, message)
            console.info(f"colc goal: sent {message!r} on {requests.topic}")
            if not wait_s:
                return 0
            answer = client.answer(ident, wait_s)
    except GoalClientError as exc:
        console.info(f"colc goal: {exc}")
        return 1
    if answer is None:
        console.info(f"colc goal: no answer on {requests.answers} within {args.wait}")
        return 1
    console.info(answer)
    return 0 if answer.startswith("achieved ") else 1


def _check_length(message, facts, ident, requests, where) -> None:
    """A request longer than the script's smallest payload limit would never reach
    the robot whose limit it is (the Shield-Bot's bridge drops it): a located error
    at the first fact that does not fit."""
    size = len(message.encode())
    if size <= requests.answer_limit:
        return
    end = len(f"goal {ident}: ".encode())
    crossing = facts[-1]
    for fact in facts:
        end += len(f"{fact.name}({', '.join(fact.args)})".encode())
        if end > requests.answer_limit:
            crossing = fact
            break
        end += len(" && ")
    reporter = Reporter()
    reporter.error(f"the request 'goal {ident}: ...' takes {size} bytes, more than the "
                   f"{requests.answer_limit} bytes a goal may take on the script's robots "
                   "(their smallest MQTT_PAYLOAD_LIMIT)", where, 1, crossing.col,
                   len(crossing.name),
                   notes=["send fewer facts at a time, or a shorter --id",
                          "docs/language.md#goals-at-run-time"], code="E0665")
    raise CompileError(reporter.diagnostics)
