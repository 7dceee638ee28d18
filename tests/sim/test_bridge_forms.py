"""The Shield-Bot keeps a received message as the *form* it has when every
ReceivedMessage asks for a literal or for a literal, an int and a literal
(backends/cpp/texts.py, COLC_FORMS_): the number of the form and its int, 5 bytes
instead of a copy of the payload. That must take exactly the messages a text
comparison takes: an int written as the language writes it (no leading zero, no
"+", no "-0", within 32 bits, a wrapped product as it wrapped), nothing before or
after it. This runs a board that asks for such texts in a simulated fleet (the
firmware in simavr behind the real bridge logic, an EV3 publishing on a schedule)
twice -- as `colc build` writes it (the texts it asks for passed as their forms,
ColcForm, those it publishes as their pieces, ColcMade, written into the line as
they are) and traced, as `colc sim` builds it (its texts Strings) -- and checks
which payloads it took (by what it published).
"""

from __future__ import annotations

import dataclasses

import pytest

from commonlang.driver import CompileOptions, compile_file
from commonlang.sim.fleet import plan_fleet, run_fleet

# (a payload, whether the board's ReceivedMessage texts include it)
PAYLOADS = [("a05ok", False), ("a5ok", True), ("a-12", True), ("a-012", False),
            ("a12", False), ("a+5ok", False), ("a5okx", False), ("done", True),
            ("b5000000000", False), ("b705032704", True), ("a-0", False),
            ("c-2147483648x", True), ("c2147483648x", False)]

BOARD = """script Board targets (ArduinoShieldBot, ShieldBot1) {
    int five = 5;
    int low = -12;

    void setup() {
        StartConnection();
        Subscribe("to/board");
    }

    void loop() {
        StartConnection();
        if (ReceivedMessage("a" + five + "ok")) {
            Publish("from/board", "took a" + five + "ok");
        }
        if (ReceivedMessage("a" + low)) {
            Publish("from/board", "took a" + low);
        }
        if (ReceivedMessage("done")) {
            Publish("from/board", "took done");
        }
        if (ReceivedMessage("b" + five * 1000000000)) {
            Publish("from/board", "took b" + five * 1000000000);
        }
        if (ReceivedMessage("c" + (low * 0 - 2147483647 - 1) + "x")) {
            Publish("from/board", "took c" + (low * 0 - 2147483647 - 1) + "x");
        }
        Delay(20);
    }
}

"""


def _commander():
    sends = "\n".join(f'        if (round == {10 + 2 * i}) {{\n'
                      f'            Publish("to/board", "{payload}");\n        }}'
                      for i, (payload, _) in enumerate(PAYLOADS))
    return ("script Commander targets (LegoMindstormsEV3, EV3_1) {\n"
            "    int round = 0;\n\n"
            "    void setup() {\n        StartConnection();\n    }\n\n"
            "    void loop() {\n        StartConnection();\n        Delay(100);\n"
            f"        round++;\n{sends}\n    }}\n}}\n\n"
            "metamethodscollection {\n"
            "    meta void StartConnection();\n"
            "    meta void Subscribe(string topic);\n"
            "    meta void Publish(string topic, string message);\n"
            "    meta boolean ReceivedMessage(string message);\n"
            "    meta void Delay(int time);\n"
            "}\n")


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    folder = tmp_path_factory.mktemp("forms")
    script = folder / "Forms.commonlang"
    script.write_text(BOARD + _commander(), encoding="utf-8")
    scenario = folder / "forms.toml"
    seconds = 1 + (10 + 2 * len(PAYLOADS)) // 10 + 1
    scenario.write_text(f'description = "forms"\nduration = "{seconds}s"\n'
                        '[network]\nlatency = "5ms"\n', encoding="utf-8")
    return script, plan_fleet(script, scenario)


def _taken(run):
    return [e.detail.strip('"') for e in run.events if e.source == "send"]


def _board(plan, fleet_run):
    return fleet_run.runs[fleet_run.names.index("Board/ShieldBot1")]


def test_the_forms_are_what_the_board_keeps(fleet):
    script, _ = fleet
    (built,) = [o for o in compile_file(script, CompileOptions(only="ShieldBot1")).outputs
                if o.kind == "ArduinoShieldBot"]
    assert '#define COLC_FORMS_ReceivedMessage_message "N" "a\\000" "ok\\000" "N" "a\\000" ' \
           '"\\000" "L" "done\\000" "N" "b\\000" "\\000" "N" "c\\000" "x\\000"' in built.text
    # what it asks for is passed as the form and its int, no text made and read back
    # (texts.form_parameters); what it publishes goes as its pieces (texts.made_parts)
    assert "ReceivedMessage(colcForm(1, five))" in built.text
    assert "ReceivedMessage(colcForm(3, 0))" in built.text
    assert "Publish(colcLiteral1, colcMade(colcLiteral2, five, colcLiteral3))" in built.text
    # ("ok" is named where the forms' table has it: flash_pool.place_in_tables)
    assert "#define colcLiteral3 ((const __FlashStringHelper *)" \
           "(colcForms_ReceivedMessage_message + 3))" in built.text
    assert "ColcText<" not in built.text
    assert "String" not in built.text.split("// Script Board")[1]


@pytest.mark.parametrize("build", ["untraced", "traced"])
def test_the_board_takes_exactly_the_payloads_its_texts_are(fleet, build):
    script, plan = fleet
    if build == "untraced":
        (built,) = [o for o in compile_file(script, CompileOptions(only="ShieldBot1")).outputs
                    if o.kind == "ArduinoShieldBot"]
        robots = [dataclasses.replace(r, output=dataclasses.replace(r.output, text=built.text))
                  if r.name == "Board/ShieldBot1" else r for r in plan.robots]
        plan = dataclasses.replace(plan, robots=robots)
    taken = _taken(_board(plan, run_fleet(plan)))
    assert taken == [f"took {payload}" for payload, wanted in PAYLOADS if wanted], taken
