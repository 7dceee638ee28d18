"""The two readers of goal requests agree (docs/language.md#goals-at-run-time): the
Shield-Bot's C++ reader, cut out of its generated sketch and built with the host's
g++ (flash reads spelled as plain reads), and the Python back end's, taken from
the EV3's generated program, read thousands of requests, well-formed and not,
and give the same answer to each: the same error text, the same fact that never
holds, or the same id and need set. Requests are seeded, so every run reads the
same ones."""

from __future__ import annotations

import random
import re
import shutil
import subprocess

import pytest
from colc_testing import ROOT

from commonlang.driver import compile_file

SCRIPT = ROOT / "tests" / "fixtures" / "goals" / "TwoRequests.commonlang"
LIMIT = 32      # ShieldBot1's MQTT_PAYLOAD_LIMIT: the script's answers keep to it

# what the host build needs of the Arduino core and the runtime around the reader
SHIM = r"""
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#define PROGMEM
#define pgm_read_byte(p) (*(const uint8_t *)(p))
#define pgm_read_word(p) (*(const uint16_t *)(p))
#define strncmp_P strncmp
#define strlen_P strlen
#define strchr_P strchr
class __FlashStringHelper;
#define F(s) ((const __FlashStringHelper *)(s))
#define PSTR(s) (s)
#define MQTT_PAYLOAD_LIMIT 32
#define MQTT_QUEUE_LIMIT 4
typedef @FACT_T@ ColcFact;
const uint8_t COLC_FACT_BYTES = @FACT_BYTES@;
uint8_t colcGoalNeed[COLC_FACT_BYTES];
static void colcSet(uint8_t *state, ColcFact fact, bool holds) {
    if (holds) {
        state[fact >> 3] |= 1 << (fact & 7);
    } else {
        state[fact >> 3] &= ~(1 << (fact & 7));
    }
}
"""

MAIN = r"""
// one request a line on stdin, its answer (or OK, the id and the need set) on stdout
int main() {
    char line[256];
    while (fgets(line, sizeof line, stdin)) {
        line[strcspn(line, "\n")] = '\0';
        strcpy(colcGoalRequests[0], line);
        ColcGoalAnswer answer;
        if (colcGoalReadRequest(answer)) {
            unsigned long mask = 0;
            for (int i = COLC_FACT_BYTES - 1; i >= 0; i--) {
                mask = mask << 8 | colcGoalNeed[i];
            }
            printf("OK %s %lu\n", colcGoalId, mask);
        } else {
            printf("%s\n", answer.text);
        }
    }
    return 0;
}
"""

WORDS = ["goal", " ", " ", ":", "r1", "b!", "x.y-z_", "at", "placed", "path", "free",
         "carrying", "(", "(", ")", ")", ",", ", ", "&&", " && ", "hall", "cup", "kitchen",
         "office", "attic", "garden", "item", "room", "\t", "", "()", "ñ"]


def _requests(count=4000) -> list:
    chosen = random.Random(20261225)
    found = ["goal", "goal:", "goal :", "goal r1:", "goal r1: ", "goal r1: &&",
             "goal r1: at()", "goal r1: at(hall,)", "goal r1: at(,hall)", "goal r1: (hall)",
             "goal r1: at(hall))", "goal r1: at((hall)", "goal r1: free()", "goal r1: free",
             "goal r1: at(hall) && at(hall)", "goal abcdefghi: at(hall)",
             "goal abcdefghij: at(hall)", "goal r1: path(hall, kitchen)",
             "goal r1: path(kitchen, attic)", "goal r1::at(hall)", "goal\tr1: at(hall)"]
    while len(found) < count:
        text = "goal" + chosen.choice([" ", ":", " r1: ", " r2:", ""]) + "".join(
            chosen.choice(WORDS) for _ in range(chosen.randint(1, 12)))
        if len(text.encode()) <= LIMIT:
            found.append(text)
    return found


def _python_answers(program, requests) -> list:
    start = program.index("# Goals at run time (docs/language.md#goals-at-run-time): what a")
    end = program.index("\ndef colc_goal_serve", start)
    space = {"_colc_plans": (), "_colc_needs": (), "_colc_say_given_up": lambda *a: None}
    exec(program[start:end], space)
    answers = []
    for text in requests:
        ident, mask, never, wrong = space["_colc_request_read"](text)
        if wrong is not None:
            answer = "error " + ident + ": " + wrong
        elif never is not None:
            answer = "given up " + ident + ": never holds " + never
        else:
            answer = f"OK {ident} {mask}"
        answers.append(answer if answer.startswith("OK ") else
                       answer.encode()[:LIMIT].decode("utf-8", "ignore"))
    return answers


@pytest.mark.skipif(shutil.which("g++") is None, reason="needs the host's g++")
def test_the_shieldbot_reads_every_request_as_the_ev3_does(tmp_path):
    outputs = {o.path: o.text for o in compile_file(SCRIPT).outputs}
    sketch = next(text for path, text in outputs.items() if path.endswith(".ino"))
    program = next(text for path, text in outputs.items() if path.endswith(".py"))
    start = sketch.index("// Goals at run time (docs/language.md#goals-at-run-time): the names")
    end = sketch.index("// at the start of a loop() pass: the oldest request", start)
    shim = SHIM.replace("@FACT_T@", re.search(r"typedef (\w+) ColcFact;", sketch).group(1))
    shim = shim.replace("@FACT_BYTES@",
                        re.search(r"COLC_FACT_BYTES = (\d+);", sketch).group(1))
    source = tmp_path / "reader.cpp"
    source.write_text(shim + sketch[start:end] + MAIN)
    exe = tmp_path / "reader"
    built = subprocess.run(["g++", "-std=gnu++11", "-O1", "-Wall", "-Wno-unused-function",
                            "-o", str(exe), str(source)], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    requests = _requests()
    ran = subprocess.run([str(exe)], input="".join(r + "\n" for r in requests),
                         capture_output=True, text=True, timeout=60)
    assert ran.returncode == 0, ran.stderr
    board = ran.stdout.splitlines()
    assert len(board) == len(requests)
    python = _python_answers(program, requests)
    differ = [(r, b, p) for r, b, p in zip(requests, board, python) if b != p]
    assert differ == [], differ[:10]
    # and the requests were of every kind: goals read, and each error
    kinds = {re.sub(r"^(OK|error \S+: \w+|given up \S+: never).*", r"\1", p) for p in python}
    assert {"OK", "given up r1: never"} <= kinds and len(kinds) > 10, kinds
