"""Goals at run time in C++ (docs/language.md#goals-at-run-time), for the Uno behind
colc bridge: the robot kind's MQTT link hands a payload on the goal topic that
starts with `goal` to colcGoalOffered(), which queues it; the service, first in
every loop() pass, reads it against the world's names (tables in
flash), makes the facts it names the need set of one more goal whose plan is empty
(goal_runtime.py's need-set branch), runs it with the executor of the script's own
goals and publishes the answer.

The reader takes the request exactly as the Python back end's does
(python/goal_requests.py): the same checks in the same order, the same texts, so
the same request gets the same answer on every robot. An answer is built in a
buffer of the script's smallest payload limit and cut there: its fixed parts fit
any id the reader takes (planning/goal_requests.py id_limit), a part of the
request it repeats may be cut. Nothing a payload holds can overrun a buffer:
every copy is bounded.

Requests wait in a queue of their own, as long as the link's (MQTT_QUEUE_LIMIT;
when it is full the oldest goes, as in the link's queue), so that goals sent
while one runs are served one after the other, in the order they came.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import cast

from commonlang.middle import ir
from commonlang.planning.goal_requests import GIVEN_UP, ID_CHARACTERS, GoalRequests
from commonlang.planning.goal_tables import GoalTables

_PER_LINE = 16


def _array(kind, name, values) -> list:
    values = list(values) or [0]
    lines = [f"const {kind} {name}[{len(values)}] PROGMEM = {{"]
    for start in range(0, len(values), _PER_LINE):
        lines.append("    " + ", ".join(str(v) for v in values[start:start + _PER_LINE]) + ",")
    lines.append("};")
    return lines


def _c_string(text) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def defines(program: ir.Program, spell: Callable[[str], str]) -> list[tuple[str, str]]:
    """[(macro, value)] for the sketch's defines: COLC_GOAL_TOPIC, the topic the
    robot kind's link hands requests from, when the program takes goals."""
    for fn in program.functions:
        if isinstance(fn, ir.GoalRuntime) and fn.part == "serve":
            requests = cast(GoalRequests, cast(GoalTables, fn.tables).requests)
            return [("COLC_GOAL_TOPIC", spell(requests.topic))]
    return []


def _tables(requests: GoalRequests) -> list[str]:
    """The C lines of the request tables (a name's number is a byte while there are
    fewer than 256 names)."""
    facts = [name for name, _ in requests.facts]
    objects = [name for name, _ in requests.objects]
    types = sorted({t for _, ts in requests.facts for t in ts} |
                   {t for _, t in requests.objects})
    names = facts + objects + types
    wide = len(names) >= 256
    index_t = "uint16_t" if wide else "uint8_t"
    fact_at = {name: i for i, name in enumerate(facts)}
    object_at = {name: i for i, name in enumerate(objects)}
    type_at = {name: i for i, name in enumerate(types)}
    arity = max((len(ts) for _, ts in requests.facts), default=0)
    type_list: list[int] = []
    type_from: list[int] = []
    for _, ts in requests.facts:
        type_from.append(len(type_list))
        type_list.extend(type_at[t] for t in ts)

    def rows(facts_of):
        values: list[int] = []
        for name, args in facts_of:
            values.append(fact_at[name])
            values.extend([object_at[a] for a in args] + [0] * (arity - len(args)))
        return values

    out = [
        "// Goals at run time (docs/language.md#goals-at-run-time): the names a request",
        "// may use (facts, then objects, then types, each ending in a NUL), what each",
        "// fact takes, the facts that change by their bit number and the static facts",
        "// that hold, each as its name and objects (backends/cpp/goal_requests.py)",
        f"typedef {index_t} ColcGoalName;",
        f"const uint16_t COLC_GOAL_FACTS = {len(facts)};",
        f"const uint16_t COLC_GOAL_OBJECTS = {len(objects)};",
        f"const uint8_t COLC_GOAL_ARITY = {arity};",
        f"const uint16_t COLC_GOAL_BITS = {len(requests.dynamic)};",
        f"const uint16_t COLC_GOAL_HOLDING = {len(requests.holding_facts)};",
        "// the longest id (the same on every robot of the script: they answer alike)",
        f"const uint16_t COLC_GOAL_ID_LIMIT = {requests.id_limit};",
        f"const uint16_t COLC_GOAL_ANSWER_LIMIT = {requests.answer_limit};",
        "const char colcGoalNames[] PROGMEM =",
        *[f"    {_c_string(name)} \"\\0\"" for name in names[:-1]],
        f"    {_c_string(names[-1])};" if names else '    "";',
        *_array("uint8_t", "colcGoalArity", [len(ts) for _, ts in requests.facts]),
        *_array("uint16_t", "colcGoalTypeFrom", type_from),
        *_array(index_t, "colcGoalTypes", type_list),
        *_array(index_t, "colcGoalObjectType",
                [len(facts) + len(objects) + type_at[t] for _, t in requests.objects]),
        *_array(index_t, "colcGoalBitFacts", rows(requests.dynamic)),
        *_array(index_t, "colcGoalHoldingFacts", rows(requests.holding_facts)),
        f"const char colcGoalIdCharacters[] PROGMEM = {_c_string(ID_CHARACTERS)};",
        "// why the executor gave a goal up (its reason numbers from 1), as answers say it",
        "const char colcGoalWhyTexts[] PROGMEM = " +
        " ".join(_c_string(GIVEN_UP[n]) + ' "\\0"' for n in sorted(GIVEN_UP)) + ";",
        f"const uint8_t COLC_GOAL_WHYS = {len(GIVEN_UP)};",
    ]
    return out


def runtime_parts(tables: GoalTables) -> dict[str, str]:
    """What goal_runtime.py's shared runtime takes in when the script takes goals:
    the need set in RAM, and the branches that test it instead of a plan's need."""
    goal = len(tables.goals)
    return {
        "globals": (f"// the received goal: one more goal (number {goal + 1}), whose plan is "
                    "empty and\n// whose need set is the request's facts, in RAM\n"
                    f"const uint8_t COLC_GOAL_REQUEST = {goal};\n"
                    "uint8_t colcGoalNeed[COLC_FACT_BYTES];\n"
                    "uint8_t colcGoalWhy = 0;      // why the executor gave it up\n\n"
                    "static bool colcGoalNeedHolds(const uint8_t *state) {\n"
                    "    for (uint8_t i = 0; i < COLC_FACT_BYTES; i++) {\n"
                    "        if ((state[i] & colcGoalNeed[i]) != colcGoalNeed[i]) {\n"
                    "            return false;\n"
                    "        }\n"
                    "    }\n"
                    "    return true;\n"
                    "}\n"),
        "rejoin": ("    if (goal == COLC_GOAL_REQUEST) {\n"
                   "        return colcGoalNeedHolds(state) ? 0 : -1;\n"
                   "    }\n"),
        "need": ("    if (goal == COLC_GOAL_REQUEST) {\n"
                 "        return colcGoalNeedHolds(state);\n"
                 "    }\n"),
    }


def serve_text(fn: ir.GoalRuntime, trace: bool = False) -> str:
    """The service function `fn` (an ir.GoalRuntime of part 'serve'), with the
    request tables and the reader; `trace`: a traced build (its log lines go to the
    trace when the robots have no Log)."""
    lines = _tables(cast(GoalRequests, cast(GoalTables, fn.tables).requests))
    logs = bool(fn.say) or trace
    code = _CODE.replace("@NAME@", fn.name).replace("@LISTEN@", fn.listen)
    code = code.replace("@ANSWER@", fn.answer)
    code = code.replace("@RECEIVED@", _RECEIVED if logs else "")
    code = code.replace("@ANSWERED@", _ANSWERED if logs else "")
    return "\n".join(lines) + "\n" + code


_RECEIVED = """    {
        String line = F("colc goal received: ");
        line += colcGoalRequests[0];
        colcSay(line);
    }
"""

_ANSWERED = """    {
        String line = F("colc goal answered: ");
        line += answer.text;
        colcSay(line);
    }
"""

_CODE = r"""
// the requests received and not yet read, the oldest first: filled by the robot
// kind's MQTT link, as many as it queues messages (MQTT_QUEUE_LIMIT)
char colcGoalRequests[MQTT_QUEUE_LIMIT][MQTT_PAYLOAD_LIMIT + 1];
uint8_t colcGoalQueued = 0;
char colcGoalId[COLC_GOAL_ID_LIMIT + 1];

// The link's hook (ArduinoShieldBot.xml, bridgeHandle) for a payload on the goal
// topic: true when it is a request (it starts with "goal", as on every robot) and
// was taken; false for any other payload, which the link queues as a message.
// When the queue is full the oldest request goes, as the link's own queue does.
bool colcGoalOffered(const char *payload) {
    if (strncmp_P(payload, PSTR("goal"), 4) != 0 ||
        (payload[4] && payload[4] != ' ' && payload[4] != ':')) {
        return false;
    }
    if (strlen(payload) > MQTT_PAYLOAD_LIMIT) {       // (the link checked it too)
        return true;
    }
    if (colcGoalQueued == MQTT_QUEUE_LIMIT) {
        memmove(colcGoalRequests[0], colcGoalRequests[1],
                sizeof colcGoalRequests[0] * (MQTT_QUEUE_LIMIT - 1));
        colcGoalQueued--;
    }
    strcpy(colcGoalRequests[colcGoalQueued++], payload);
    return true;
}

// an answer, cut where the script's smallest payload limit cuts it on every robot
struct ColcGoalAnswer {
    char text[COLC_GOAL_ANSWER_LIMIT + 1];
    uint8_t length = 0;
    bool cut = false;

    ColcGoalAnswer() {
        text[0] = '\0';
    }

    void add(char c) {
        if (cut) {
            return;
        }
        if (length < COLC_GOAL_ANSWER_LIMIT) {
            text[length++] = c;
        } else {
            // the first byte that does not fit: a character cut short goes whole
            // (the answer stays UTF-8, as Python's cut keeps it)
            cut = true;
            uint8_t tail = 0;
            while (tail < length && tail < 3 && (text[length - 1 - tail] & 0xC0) == 0x80) {
                tail++;
            }
            uint8_t lead = tail < length ? (uint8_t)text[length - 1 - tail] : 0;
            uint8_t size = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
            if (size > tail + 1) {
                length -= tail + 1;
            }
        }
        text[length] = '\0';
    }
    void add(const char *from, const char *to) {
        while (from < to) {
            add(*from++);
        }
    }
    void add(const __FlashStringHelper *flash) {
        const char *at = (const char *)flash;
        for (char c = pgm_read_byte(at); c; c = pgm_read_byte(++at)) {
            add(c);
        }
    }
    void addNumber(uint8_t n) {
        if (n >= 10) {
            addNumber(n / 10);
        }
        add((char)('0' + n % 10));
    }
};

static ColcGoalName colcGoalRead(const ColcGoalName *table, uint16_t at) {
    return sizeof(ColcGoalName) == 1 ? pgm_read_byte(&table[at]) : pgm_read_word(&table[at]);
}

// name number `number` of colcGoalNames, in flash
static const char *colcGoalName(uint16_t number) {
    const char *at = colcGoalNames;
    while (number--) {
        at += strlen_P(at) + 1;
    }
    return at;
}

// the number of the name [from, to) among `count` names from `first`, or -1
static int16_t colcGoalFind(const char *from, const char *to, uint16_t first, uint16_t count) {
    const char *name = colcGoalName(first);
    for (uint16_t i = 0; i < count; i++) {
        uint16_t length = strlen_P(name);
        if (length == (uint16_t)(to - from) && strncmp_P(from, name, length) == 0) {
            return first + i;
        }
        name += length + 1;
    }
    return -1;
}

// white space as Python's str.strip() takes it away (ASCII)
static bool colcGoalSpace(char c) {
    return c == ' ' || (c >= '\t' && c <= '\r') || (c >= 0x1c && c <= 0x1f);
}

static void colcGoalStrip(const char *&from, const char *&to) {
    while (from < to && colcGoalSpace(*from)) {
        from++;
    }
    while (to > from && colcGoalSpace(to[-1])) {
        to--;
    }
}

// the row of a fact (its name and objects) in a table of `rows` rows, or -1
static int16_t colcGoalRow(const ColcGoalName *table, uint16_t rows, const ColcGoalName *fact) {
    for (uint16_t row = 0; row < rows; row++) {
        uint8_t i = 0;
        while (i <= COLC_GOAL_ARITY &&
               colcGoalRead(table, row * (1 + COLC_GOAL_ARITY) + i) == fact[i]) {
            i++;
        }
        if (i > COLC_GOAL_ARITY) {
            return row;
        }
    }
    return -1;
}

static void colcGoalFactText(ColcGoalAnswer &answer, const ColcGoalName *fact) {
    answer.add((const __FlashStringHelper *)colcGoalName(fact[0]));
    answer.add('(');
    uint8_t arity = pgm_read_byte(&colcGoalArity[fact[0]]);
    for (uint8_t i = 0; i < arity; i++) {
        if (i) {
            answer.add(',');
            answer.add(' ');
        }
        answer.add((const __FlashStringHelper *)colcGoalName(COLC_GOAL_FACTS + fact[1 + i]));
    }
    answer.add(')');
}

static void colcGoalError(ColcGoalAnswer &answer, const char *id, const __FlashStringHelper *what) {
    answer.add(F("error "));
    answer.add(id, id + strlen(id));
    answer.add(F(": "));
    answer.add(what);
}

// Read the request in the slot: false when it is answered already (an error, or a
// fact that never holds), true when colcGoalId and colcGoalNeed hold the goal.
static bool colcGoalReadRequest(ColcGoalAnswer &answer) {
    const char *text = colcGoalRequests[0];
    const char *end = text + strlen(text);
    const char *colon = strchr(text, ':');
    const char *id = text + 4, *idEnd = colon ? colon : end;
    colcGoalStrip(id, idEnd);
    if (!colon || id == idEnd) {
        colcGoalError(answer, "?", F("not a goal"));
        return false;
    }
    for (const char *c = id; c < idEnd; c++) {
        if (!strchr_P(colcGoalIdCharacters, *c)) {
            colcGoalError(answer, "?", F("bad id"));
            return false;
        }
    }
    if (idEnd - id > COLC_GOAL_ID_LIMIT) {
        colcGoalError(answer, "?", F("id too long"));
        return false;
    }
    memcpy(colcGoalId, id, idEnd - id);
    colcGoalId[idEnd - id] = '\0';
    memset(colcGoalNeed, 0, COLC_FACT_BYTES);
    ColcGoalName never[1 + COLC_GOAL_ARITY];
    bool neverFound = false;
    for (const char *part = colon + 1; part <= end;) {
        const char *partEnd = strstr(part, "&&");
        if (!partEnd) {
            partEnd = end;
        }
        const char *next = partEnd + 2;
        colcGoalStrip(part, partEnd);
        if (part == partEnd) {
            colcGoalError(answer, colcGoalId, F("missing fact"));
            return false;
        }
        const char *paren = (const char *)memchr(part, '(', partEnd - part);
        if (!paren || partEnd[-1] != ')' || partEnd - 1 == paren) {
            colcGoalError(answer, colcGoalId, F("not a fact: "));
            answer.add(part, partEnd);
            return false;
        }
        const char *name = part, *nameEnd = paren;
        colcGoalStrip(name, nameEnd);
        // the objects: between the parentheses, split at commas
        const char *inside = paren + 1, *insideEnd = partEnd - 1;
        uint8_t count = 1;
        for (const char *c = inside; c < insideEnd; c++) {
            count += *c == ',';
        }
        const char *first = inside, *firstEnd = insideEnd;
        colcGoalStrip(first, firstEnd);
        if (count == 1 && first == firstEnd) {
            count = 0;
        }
        int16_t fact = colcGoalFind(name, nameEnd, 0, COLC_GOAL_FACTS);
        if (fact < 0) {
            colcGoalError(answer, colcGoalId, F("unknown fact "));
            answer.add(name, nameEnd);
            return false;
        }
        uint8_t arity = pgm_read_byte(&colcGoalArity[fact]);
        if (count != arity) {
            colcGoalError(answer, colcGoalId, (const __FlashStringHelper *)colcGoalName(fact));
            answer.add(F(" takes "));
            answer.addNumber(arity);
            answer.add(arity == 1 ? F(" object") : F(" objects"));
            return false;
        }
        ColcGoalName wanted[1 + COLC_GOAL_ARITY];
        memset(wanted, 0, sizeof wanted);
        wanted[0] = fact;
        const char *arg = inside;
        for (uint8_t i = 0; i < arity; i++) {
            const char *argEnd = (const char *)memchr(arg, ',', insideEnd - arg);
            if (!argEnd) {
                argEnd = insideEnd;
            }
            const char *after = argEnd + 1;
            colcGoalStrip(arg, argEnd);
            int16_t object = colcGoalFind(arg, argEnd, COLC_GOAL_FACTS, COLC_GOAL_OBJECTS);
            if (object < 0) {
                colcGoalError(answer, colcGoalId, F("unknown object "));
                answer.add(arg, argEnd);
                return false;
            }
            ColcGoalName type = colcGoalRead(colcGoalTypes,
                                             pgm_read_word(&colcGoalTypeFrom[fact]) + i);
            ColcGoalName is = colcGoalRead(colcGoalObjectType, object - COLC_GOAL_FACTS);
            if (is != COLC_GOAL_FACTS + COLC_GOAL_OBJECTS + type) {
                colcGoalError(answer, colcGoalId, F(""));
                answer.add(arg, argEnd);
                answer.add(F(" is not a "));
                uint16_t typeName = COLC_GOAL_FACTS + COLC_GOAL_OBJECTS + type;
                answer.add((const __FlashStringHelper *)colcGoalName(typeName));
                return false;
            }
            wanted[1 + i] = object - COLC_GOAL_FACTS;
            arg = after;
        }
        int16_t bit = colcGoalRow(colcGoalBitFacts, COLC_GOAL_BITS, wanted);
        if (bit >= 0) {
            colcSet(colcGoalNeed, bit, true);
        } else if (colcGoalRow(colcGoalHoldingFacts, COLC_GOAL_HOLDING, wanted) < 0 &&
                   !neverFound) {
            neverFound = true;
            memcpy(never, wanted, sizeof never);
        }
        part = next;
    }
    if (neverFound) {
        answer.add(F("given up "));
        answer.add(colcGoalId, colcGoalId + strlen(colcGoalId));
        answer.add(F(": never holds "));
        colcGoalFactText(answer, never);
        return false;
    }
    return true;
}

// at the start of a loop() pass: the oldest request, if there is one
void @NAME@() {
    static bool listening = false;
    if (!listening) {
        // once: the link subscribes again by itself after a reconnection
        listening = true;
        @LISTEN@();
    }
    if (!colcGoalQueued) {
        return;
    }
@RECEIVED@    ColcGoalAnswer answer;
    bool read = colcGoalReadRequest(answer);
    // read: out of the queue (more may come while this goal runs)
    colcGoalQueued--;
    memmove(colcGoalRequests[0], colcGoalRequests[1], sizeof colcGoalRequests[0] * colcGoalQueued);
    if (read) {
        colcGoalWhy = 0;
        if (colcAchieve(COLC_GOAL_REQUEST + 1)) {
            answer.add(F("achieved "));
            answer.add(colcGoalId, colcGoalId + strlen(colcGoalId));
        } else {
            answer.add(F("given up "));
            answer.add(colcGoalId, colcGoalId + strlen(colcGoalId));
            answer.add(F(": "));
            const char *why = colcGoalWhyTexts;
            for (uint8_t n = 1; n < colcGoalWhy; n++) {
                why += strlen_P(why) + 1;
            }
            if (colcGoalWhy >= 1 && colcGoalWhy <= COLC_GOAL_WHYS) {
                answer.add((const __FlashStringHelper *)why);
            }
        }
    }
@ANSWERED@    @ANSWER@(answer.text);
}
"""
