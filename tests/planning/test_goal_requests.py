"""`goals from "TOPIC";` at compile time (docs/language.md#goals-at-run-time): each
problem of the line is a located error, and the search limits of a script that takes
goals are those of a whole plan."""

from __future__ import annotations

import pytest
from colc_testing import ROOT

from commonlang.diagnostics import CompileError
from commonlang.driver import compile_file

WORLD = """    world {
        %s
        room hall, kitchen;
        item cup;
        path(hall, kitchen);
        at(hall);
        free();
        placed(cup, hall);
    }
"""

MQTT = """    meta void StartConnection();
    meta void Subscribe(string topic);
    meta void Publish(string topic, string message);
"""


def _program(line, kind="(LegoMindstormsEV3, EV3_1)", mqtt=MQTT, loop=True):
    return ("script Errand targets %s {\n" % kind + WORLD % line +
            ("\n    void loop() {\n        Idle(100);\n    }\n" if loop else "") +
            "}\n\nmetamethodscollection {\n"
            "    meta boolean GoTo(int origin, int destination);\n"
            "    meta void PickUp(int item, int room);\n"
            "    meta void PutDown(int item, int room);\n"
            "    meta void Idle(int time);\n" + mqtt + "}\n")


def _errors(tmp_path, text):
    path = tmp_path / "Errand.commonlang"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(CompileError) as raised:
        compile_file(path)
    return [(d.code, d.line, d.col, d.message) for d in raised.value.diagnostics
            if d.code.startswith("E")]


@pytest.mark.parametrize("line, expected", [
    ('goals from "robots/+/goals";',
     ("E0660", 3, 20, "goals cannot come from topic 'robots/+/goals': it holds the wildcard '+' "
                      "(wildcards are for subscriptions only)")),
    ('goals from "";', ("E0660", 3, 20, "goals cannot come from topic '': it is empty")),
    ("goals from 7;", ("E0660", 3, 20, "the topic goals come from must be a string")),
])
def test_a_topic_that_is_not_a_plain_topic_is_an_error_at_it(tmp_path, line, expected):
    assert _errors(tmp_path, _program(line)) == [expected]


def test_two_topics(tmp_path):
    line = 'goals from "a/goals";\n        goals from "b/goals";'
    assert _errors(tmp_path, _program(line)) == [
        ("E0663", 4, 9, "a world block takes goals from one topic only")]


def test_the_mqtt_metamethods_and_a_loop_are_needed(tmp_path):
    got = _errors(tmp_path, _program('goals from "a/goals";', mqtt="", loop=False))
    assert got == [
        ("E0661", 3, 9, "goals at run time need the MQTT metamethods StartConnection, "
                        "Subscribe, Publish"),
        ("E0661", 3, 9, "script 'Errand' takes goals at the start of every loop() pass but "
                        "has no loop()"),
    ]


def test_the_wifi_shield_bot_refuses_for_now(tmp_path):
    got = _errors(tmp_path, _program('goals from "a/goals";',
                                     kind="(ESP8266ShieldBot, ShieldBotWiFi1)"))
    # (it has no transport actions either: those errors come after)
    assert got[:1] == [("E0662", 3, 9, "robot kind 'ESP8266ShieldBot' cannot take goals at run "
                                   "time yet: the MQTT links that read them are the Python "
                                   "back end's (the EV3, the Raspberry Pi) and the Uno's "
                                   "colc bridge (the Shield-Bot)")]


def test_the_shield_bot_takes_goals(tmp_path):
    path = tmp_path / "Errand.commonlang"
    path.write_text(_program('goals from "a/goals";', kind="(ArduinoShieldBot, ShieldBot1)"),
                    encoding="utf-8")
    sketch = next(o.text for o in compile_file(path).outputs if o.path.endswith(".ino"))
    assert '#define COLC_GOAL_TOPIC "a/goals"' in sketch
    assert "bool colcGoalOffered(const char *payload) {" in sketch
    # ids as long as the 32-byte answers allow: "given up ID: search limit"
    assert "const uint16_t COLC_GOAL_ID_LIMIT = 9;" in sketch


def test_a_world_whose_facts_cannot_be_requested_in_32_bytes(tmp_path):
    text = _program('goals from "a/goals";', kind="(ArduinoShieldBot, ShieldBot1)")
    text = text.replace("item cup;", "item saucepan;").replace("(cup,", "(saucepan,")
    text = text.replace("kitchen", "dining_room")
    assert _errors(tmp_path, text) == [
        ("E0665", 3, 9, "a goal request for one fact of this world takes up to 37 bytes "
                        "('goal x: placed(saucepan, dining_room)'), more than the 32-byte "
                        "payload limit of robot 'ShieldBot1'")]


def test_a_payload_limit_that_leaves_no_room_for_an_id(tmp_path):
    shipped = (ROOT / "commonlang" / "platforms" / "arduino" / "robots" /
               "ShieldBot1.xml").read_text()
    (tmp_path / "ShieldBotTiny.xml").write_text(
        shipped.replace('name="ShieldBot1"', 'name="ShieldBotTiny"').replace(
            '<assign name="MQTT_PAYLOAD_LIMIT">32</assign>',
            '<assign name="MQTT_PAYLOAD_LIMIT">24</assign>'))
    got = _errors(tmp_path, _program('goals from "a/goals";',
                                     kind="(ArduinoShieldBot, ShieldBotTiny)"))
    assert got == [("E0665", 3, 9, "robot 'ShieldBotTiny' cannot answer goals: its payload "
                                   "limit MQTT_PAYLOAD_LIMIT of 24 bytes leaves no room for "
                                   "an id (answers take 23 bytes and the id)")]


def test_a_script_that_takes_goals_searches_as_deep_as_a_whole_plan(tmp_path):
    from commonlang.driver import check_source
    from commonlang.frontend.source import read_source

    path = tmp_path / "Errand.commonlang"
    path.write_text(_program('goals from "a/goals";'), encoding="utf-8")
    tables = check_source(read_source(str(path), "CommonLang file")).plans["Errand"].tables
    # 5 actions here (one way, the cup picked up or put down in either room): the
    # search may take all of them, where a script's own goals would give it 4
    assert tables.requests.topic == "a/goals"
    assert tables.depth == len(tables.actions) == 5
