"""Goals at run time in Python (docs/language.md#goals-at-run-time): the service
that takes a goal message from the MQTT link's queue at the start of a loop() pass,
reads it against the world (planning/goal_requests.py has the formats), runs it
with the executor of the script's own goals as one more goal whose plan is empty
(so the executor plans it whole from what the robot believes, within its search
limits) and publishes the answer. A request that does not fit the world is
answered with an error and never raised: nothing a message holds stops the robot.
Python 3.5 and MicroPython: no f-strings.
"""

from __future__ import annotations

from commonlang.planning.goal_requests import GIVEN_UP, ID_CHARACTERS


def _rows(name, pairs) -> list:
    lines = [f"{name} = {{"]
    lines += [f"    {key!r}: {value!r}," for key, value in pairs]
    lines.append("}")
    return lines


def serve_text(fn, say_line) -> str:
    """The service function `fn` (an ir.GoalRuntime of part 'serve'), with the tables
    it reads; `say_line`: the function a log line goes to, or '' for none."""
    tables, requests = fn.tables, fn.tables.requests
    bits = [(text, number) for number, text in enumerate(tables.facts)]
    out = ["# Goals at run time (docs/language.md#goals-at-run-time): what a request may",
           "# name, and one more goal whose plan is empty, its need set per request"]
    out += _rows("_COLC_REQUEST_FACTS", requests.facts)
    out += _rows("_COLC_REQUEST_OBJECTS", requests.objects)
    out += _rows("_COLC_REQUEST_BITS", bits)
    out.append(f"_COLC_REQUEST_HOLDING = {tuple(requests.holding)!r}")
    out.append(f"_COLC_REQUEST_WHY = {dict(sorted(GIVEN_UP.items()))!r}")
    out.append(f"_COLC_REQUEST_ID_CHARACTERS = {ID_CHARACTERS!r}")
    out.append(f"_COLC_REQUEST_ID_LIMIT = {requests.id_limit}")
    out.append(f"_COLC_REQUEST_ANSWER_LIMIT = {requests.answer_limit}")
    out.append("_colc_plans = _colc_plans + ((),)")
    out.append("_colc_needs = _colc_needs + ((0,),)")
    out.append("# the request's goal number (from 1), as _colc_achieve takes it")
    out.append("_COLC_REQUEST = len(_colc_plans)")
    out.append("# why the executor gave the last goal up (its reason number)")
    out.append("_colc_why = [0]")
    out.append("_colc_listening = []")
    say = say_line or "_colc_request_quiet"
    code = _CODE.replace("@LISTEN@", fn.listen).replace("@ANSWER@", fn.answer)
    code = code.replace("@SAY@", say).replace("@NAME@", fn.name)
    out.append(code)
    if not say_line:
        out.append(_QUIET)
    return "\n".join(out)


_CODE = '''

# the executor says why it gave up only in its log; the service answers with it
_colc_say_given_up_logged = _colc_say_given_up


def _colc_say_given_up(goal, why):
    _colc_why[0] = why
    _colc_say_given_up_logged(goal, why)


def _colc_request_read(text):
    # (id, need mask, the first fact that never holds or None, what is wrong or None),
    # with the texts and in the order of the C++ reader (backends/cpp/goal_requests.py)
    head, colon, body = text.partition(":")
    ident = head[len("goal"):].strip()
    if not colon or not ident:
        return ("?", 0, None, "not a goal")
    for ch in ident:
        if ch not in _COLC_REQUEST_ID_CHARACTERS:
            return ("?", 0, None, "bad id")
    if len(ident) > _COLC_REQUEST_ID_LIMIT:
        return ("?", 0, None, "id too long")
    mask = 0
    never = None
    for part in body.split("&&"):
        part = part.strip()
        name, paren, rest = part.partition("(")
        name = name.strip()
        if not part:
            return (ident, 0, None, "missing fact")
        if not paren or not rest.endswith(")"):
            return (ident, 0, None, "not a fact: " + part)
        args = [a.strip() for a in rest[:-1].split(",")]
        if args == [""]:
            args = []
        if name not in _COLC_REQUEST_FACTS:
            return (ident, 0, None, "unknown fact " + name)
        types = _COLC_REQUEST_FACTS[name]
        if len(args) != len(types):
            return (ident, 0, None, name + " takes " + str(len(types)) +
                    (" object" if len(types) == 1 else " objects"))
        for arg, wanted in zip(args, types):
            if arg not in _COLC_REQUEST_OBJECTS:
                return (ident, 0, None, "unknown object " + arg)
            if _COLC_REQUEST_OBJECTS[arg] != wanted:
                return (ident, 0, None, arg + " is not a " + wanted)
        fact = name + "(" + ", ".join(args) + ")"
        if fact in _COLC_REQUEST_BITS:
            mask |= 1 << _COLC_REQUEST_BITS[fact]
        elif fact not in _COLC_REQUEST_HOLDING and never is None:
            never = fact
    return (ident, mask, never, None)


def @NAME@():
    # at the start of a loop() pass: one goal message from the queue, if there is one
    global _colc_needs
    if not _colc_listening:
        # once: the link subscribes again by itself after a reconnection
        _colc_listening.append(True)
        @LISTEN@()
    queue = mqtt_link().queue
    text = None
    for message in queue:
        if message == "goal" or message.startswith("goal ") or message.startswith("goal:"):
            text = message
            break
    if text is None:
        return
    queue.remove(text)
    @SAY@("colc goal received: " + text)
    if len(text.encode("utf-8")) > _COLC_REQUEST_ANSWER_LIMIT:
        # longer than the script's smallest payload limit: a Shield-Bot of the script
        # never gets it (its bridge drops it), so no robot of the script takes it
        @SAY@("colc goal ignored: longer than " + str(_COLC_REQUEST_ANSWER_LIMIT) + " bytes")
        return
    try:
        ident, mask, never, wrong = _colc_request_read(text)
    except Exception as error:      # nothing in a message may stop the robot
        ident, mask, never, wrong = "?", 0, None, "unreadable"
    if wrong is not None:
        answer = "error " + ident + ": " + wrong
    elif never is not None:
        answer = "given up " + ident + ": never holds " + never
    else:
        _colc_needs = _colc_needs[:-1] + ((mask,),)
        _colc_why[0] = 0
        if _colc_achieve(_COLC_REQUEST):
            answer = "achieved " + ident
        else:
            answer = "given up " + ident + ": " + _COLC_REQUEST_WHY.get(_colc_why[0], "")
    # (the answers' fixed parts fit any id up to the limit; what a request repeats is
    # cut where the script's smallest payload limit cuts it on every robot, in bytes,
    # a character cut short left out whole)
    answer = answer.encode("utf-8")[:_COLC_REQUEST_ANSWER_LIMIT].decode("utf-8", "ignore")
    @SAY@("colc goal answered: " + answer)
    @ANSWER@(answer)
'''

_QUIET = '''

def _colc_request_quiet(line):
    pass
'''
