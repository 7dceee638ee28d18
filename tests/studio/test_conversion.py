"""Blocks and text are one program: the conversion both ways (commonlang/studio/
blocks.py and text.py) on every example and on the test suite's programs."""

from __future__ import annotations

import copy
import json

import pytest

from colc_testing import EXAMPLES, ROOT
from commonlang.diagnostics import CompileError, Reporter
from commonlang.frontend.checker import check
from commonlang.frontend.formatter import _shape, format_text
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile
from commonlang.studio.blocks import workspace_state
from commonlang.studio.layout import tokens
from commonlang.studio.text import program_text, string_literal


def blocks_of(text, path="t.commonlang"):
    program = parse(SourceFile(path, text), Reporter())
    check(program, Reporter())
    return workspace_state(program, text)


def without_ids(state):
    """A workspace with its block ids left out: what two conversions must agree on."""
    state = copy.deepcopy(state)

    def strip(node):
        if isinstance(node, dict):
            node.pop("id", None)
            for value in node.values():
                strip(value)
        elif isinstance(node, list):
            for value in node:
                strip(value)
    strip(state)
    return state


def parsed_programs():
    """Every .commonlang file of the repository that parses."""
    found = []
    for path in sorted(ROOT.glob("examples/*.commonlang")) + \
            sorted((ROOT / "tests").rglob("*.commonlang")):
        text = path.read_text(encoding="utf-8")
        try:
            parse(SourceFile(str(path), text), Reporter())
        except (CompileError, RecursionError):
            continue
        found.append(path)
    return found


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_text_to_blocks_to_text_is_the_formatted_example(example):
    text = example.read_text(encoding="utf-8")
    printed = program_text(blocks_of(text, str(example)))
    assert printed.problems == []
    assert printed.text == format_text(text)


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_blocks_to_text_to_blocks_is_lossless_on_every_example(example):
    blocks = blocks_of(example.read_text(encoding="utf-8"), str(example))
    again = blocks_of(program_text(blocks).text, str(example))
    assert json.dumps(without_ids(again), sort_keys=True) == \
        json.dumps(without_ids(blocks), sort_keys=True)


def test_every_program_of_the_tests_keeps_its_meaning_and_its_comments():
    """Beyond the examples: the text of a program's blocks is the same program
    (the syntax tree without positions), with the same comments in the same order,
    and converting it again changes nothing."""
    from commonlang.studio.blocks import NoBlock

    programs = parsed_programs()
    assert len(programs) > 30
    as_text = []
    for path in programs:
        text = path.read_text(encoding="utf-8")
        try:
            blocks = blocks_of(text, str(path))
        except NoBlock:
            # `achieve` as a condition and `goals from` have no block yet: the
            # studio shows such a program as text only
            # (test_achieve_as_a_condition_stays_text)
            as_text.append(path.name)
            continue
        printed = program_text(blocks).text
        assert _shape(parse(SourceFile("a", printed), Reporter())) == \
            _shape(parse(SourceFile("a", text), Reporter())), path
        assert [t.text for t in tokens(printed) if t.kind == "comment"] == \
            [t.text for t in tokens(text) if t.kind == "comment"], path
        assert program_text(blocks_of(printed)).text == printed, path
    assert sorted(as_text) == ["AchieveCondition.commonlang", "PlanLines.commonlang",
                               "Requests.commonlang", "Ring.commonlang",
                               "TwoRequests.commonlang"]


def test_achieve_as_a_condition_stays_text():
    """The studio has no block for `achieve` as a condition yet: a program with one
    is shown as text, with its diagnostics and generated code, and no blocks."""
    from commonlang.studio.analysis import view_of_text

    path = ROOT / "tests" / "fixtures" / "goals" / "Ring.commonlang"
    view = view_of_text(path, path.read_text(encoding="utf-8"))
    assert view["blocks"] is None and view["diagnostics"] == []
    assert len(view["generated"]) == 2


def test_member_order_comments_and_blank_lines_survive():
    text = """// head
script S targets (ArduinoShieldBot, ShieldBot1) {
    int b(int x) {
        return x; // answer
    }

    int count = 0;
    // the loop
    void loop() {
        /* first */
        count++;

        count = b(count);
        // last
    }
}

metamethodscollection {
    // none used
    meta void Delay(int time);
}
"""
    assert format_text(text) == text
    blocks = blocks_of(text)
    stack = blocks["blocks"]["blocks"]
    assert len(stack) == 1 and stack[0]["type"] == "cl_comment"
    script = stack[0]["next"]["block"]
    member = script["inputs"]["MEMBERS"]["block"]
    kinds = []
    while member:
        kinds.append((member["type"], member.get("fields", {}).get("NAME")))
        member = (member.get("next") or {}).get("block")
    assert kinds == [("cl_method", "b"), ("cl_global", "count"), ("cl_comment", None),
                     ("cl_method", "loop")]
    ret = script["inputs"]["MEMBERS"]["block"]["inputs"]["BODY"]["block"]
    assert ret["icons"]["comment"]["text"] == "// answer"
    assert program_text(blocks).text == text


def test_types_are_on_the_blocks():
    blocks = json.dumps(blocks_of((ROOT / "examples" / "BumpCounter.commonlang")
                                  .read_text(encoding="utf-8")))
    assert '"type": "cl_var_ref", "id": "b' in blocks
    assert '{"type": "boolean"}' in blocks and '{"type": "int"}' in blocks
    assert '"cl_concat"' in blocks           # "bumps: " + bumps joins text


def test_expressions_get_the_parentheses_precedence_needs():
    text = ("script S targets (A, B) {\n    void loop() {\n"
            "        x = (a + b) * -(c - d) - (e - f);\n"
            "        y = !(p || q) && (r == s);\n    }\n}\n\nmetamethodscollection {\n}\n")
    printed = program_text(blocks_of(text)).text
    assert "x = (a + b) * -(c - d) - (e - f);" in printed
    assert "y = !(p || q) && r == s;" in printed


def test_an_empty_socket_reads_as_its_default_and_is_said_on_its_block():
    blocks = blocks_of((ROOT / "examples" / "MyScript.commonlang").read_text(encoding="utf-8"))
    text = json.dumps(blocks)
    # take the condition out of the if
    state = json.loads(text)
    script = state["blocks"]["blocks"][0]
    while script["type"] != "cl_script":
        script = script["next"]["block"]
    loop = script["inputs"]["MEMBERS"]["block"]
    the_if = loop["inputs"]["BODY"]["block"]["next"]["block"]
    del the_if["inputs"]["IF0"]
    printed = program_text(state)
    assert "if (false) {" in printed.text
    assert [block_id for block_id, _ in printed.problems] == [the_if["id"]]


def test_a_block_out_of_place_is_left_out_and_said_so():
    state = {"blocks": {"languageVersion": 0, "blocks": [
        {"type": "cl_incr", "id": "stray", "fields": {"NAME": "x", "OP": "++"}, "x": 0, "y": 0}]}}
    printed = program_text(state)
    assert printed.text == ""
    assert printed.problems[0][0] == "stray"


def test_diagnostics_find_their_block():
    text = (ROOT / "examples" / "MyScript.commonlang").read_text(encoding="utf-8")
    blocks = blocks_of(text)
    printed = program_text(blocks)
    line = printed.text.splitlines().index("            TurnLeft(90);") + 1
    block_id = printed.block_at(line, 22)           # the 90
    found = json.dumps(blocks)
    assert f'"type": "cl_int", "id": "{block_id}", "fields": {{"NUM": "90"}}' in found
    statement = printed.block_at(line, 0)
    assert f'"type": "cl_call_stmt", "id": "{statement}"' in found


def test_string_literals_are_written_back_with_their_escapes():
    assert string_literal('a"b\\c\n\t\x01') == '"a\\"b\\\\c\\n\\t\\u0001"'


def test_diagnostics_find_their_block_after_a_block_comment():
    """Patrol opens with a comment over three lines: the lines after it still
    point at their blocks."""
    text = (ROOT / "examples" / "Patrol.commonlang").read_text(encoding="utf-8")
    blocks = blocks_of(text)
    printed = program_text(blocks)
    assert printed.text == text
    line = text.splitlines().index("            side = (side + 1) % 4;") + 1
    statement = printed.block_at(line, 0)
    assert f'"type": "cl_assign", "id": "{statement}", "fields": {{"NAME": "side"' in \
        json.dumps(blocks)


def _members(script):
    member = script["inputs"]["MEMBERS"]["block"]
    while member:
        yield member
        member = (member.get("next") or {}).get("block")


def _stack_of(block):
    while block:
        yield block
        block = (block.get("next") or {}).get("block")


def _script(state):
    top = state["blocks"]["blocks"][0]
    while top["type"] != "cl_script":
        top = top["next"]["block"]
    return top


def test_delivery_has_its_world_and_its_goals_as_their_own_blocks():
    """The world block holds the objects and the initial facts in the text's order,
    with the comment between them; achieve holds one fact block per fact."""
    text = (ROOT / "examples" / "Delivery.commonlang").read_text(encoding="utf-8")
    blocks = blocks_of(text)
    world = next(m for m in _members(_script(blocks)) if m["type"] == "cl_world")
    entries = [(e["type"], e["fields"].get("TYPE") or e["fields"].get("NAME")
                or e["fields"].get("TEXT"),
                e["fields"].get("NAMES", e["fields"].get("ARGS")))
               for e in _stack_of(world["inputs"]["ENTRIES"]["block"])]
    assert entries[:4] == [("cl_objects", "room", "hall, kitchen, office, lab"),
                           ("cl_objects", "item", "cup, book"),
                           ("cl_comment", "// the floor plan: a ring hall - kitchen - "
                                          "office - lab - hall", None),
                           ("cl_world_fact", "path", "hall, kitchen")]
    assert ("cl_world_fact", "free", "") in entries and len(entries) == 15
    errand = next(m for m in _members(_script(blocks)) if m.get("fields", {}).get("NAME") == "errand")
    goals = list(_stack_of(errand["inputs"]["BODY"]["block"]))
    assert [g["type"] for g in goals] == ["cl_achieve", "cl_achieve"]
    assert goals[1]["extraState"] == {"facts": 2}
    assert [goals[1]["inputs"][f"FACT{i}"]["block"]["fields"] for i in range(2)] == [
        {"NAME": "placed", "ARGS": "book, kitchen"}, {"NAME": "at", "ARGS": "hall"}]
    assert program_text(blocks).text == text


def test_observe_keeps_its_sign_and_a_world_its_layout():
    # (two worlds are the checker's error; the blocks keep what the text says)
    text = ("script S targets (A, B) {\n    world {\n    }\n\n    void loop() {\n"
            "        observe !path(hall, lab);\n        observe free();\n"
            "        achieve a(x) && b() && c(y, z); // three\n    }\n"
            "    world {\n        room a, b; // two rooms\n\n        f(a);\n"
            "        /* last */\n    }\n}\n\nmetamethodscollection {\n}\n")
    assert format_text(text) == text
    blocks = blocks_of(text)
    body = list(_stack_of(list(_members(_script(blocks)))[1]["inputs"]["BODY"]["block"]))
    assert [(b["type"], b.get("fields", {}).get("HOLDS")) for b in body] == [
        ("cl_observe", "false"), ("cl_observe", "true"), ("cl_achieve", None)]
    assert program_text(blocks).text == text


def test_goal_blocks_built_by_hand_read_and_say_what_is_missing():
    """Blocks the page makes (no layout data): names are tidied, an empty fact
    socket is left out and said so, an achieve with no fact at all is left out."""
    fact = {"type": "cl_fact", "id": "f1", "fields": {"NAME": "at", "ARGS": " hall ,lab,"}}
    loop_body = {"type": "cl_achieve", "id": "a1", "extraState": {"facts": 3},
                 "inputs": {"FACT1": {"block": fact}},
                 "next": {"block": {"type": "cl_achieve", "id": "a2",
                                    "extraState": {"facts": 1},
                                    "next": {"block": {"type": "cl_observe", "id": "o1",
                                                       "fields": {"HOLDS": "false"},
                                                       "inputs": {"FACT": {"block": {
                                                           "type": "cl_fact", "id": "f2",
                                                           "fields": {"NAME": "free",
                                                                      "ARGS": ""}}}}}}}}}
    world = {"type": "cl_world", "id": "w1", "inputs": {"ENTRIES": {"block": {
        "type": "cl_objects", "id": "o2", "fields": {"TYPE": "room", "NAMES": "hall,lab"},
        "next": {"block": {"type": "cl_objects", "id": "o3", "fields": {"TYPE": "item",
                                                                        "NAMES": " "},
                           "next": {"block": {"type": "cl_world_fact", "id": "i1",
                                              "fields": {"NAME": "at", "ARGS": "hall"}}}}}}}}}
    loop = {"type": "cl_method", "id": "m1",
            "fields": {"TYPE": "void", "NAME": "loop", "PARAMS": ""},
            "inputs": {"BODY": {"block": loop_body}}}
    world["next"] = {"block": loop}
    state = {"blocks": {"languageVersion": 0, "blocks": [{
        "type": "cl_script", "id": "s1", "x": 0, "y": 0, "fields": {"NAME": "S"},
        "inputs": {"TARGETS": {"block": {"type": "cl_target", "id": "t1",
                                         "fields": {"KIND": "A", "CONFIG": "B"}}},
                   "MEMBERS": {"block": world}}}]}}
    printed = program_text(state)
    assert printed.text == ("script S targets (A, B) {\n    world {\n        room hall, lab;\n"
                            "        at(hall);\n    }\n\n    void loop() {\n"
                            "        achieve at(hall, lab);\n        observe !free();\n"
                            "    }\n}\n")
    assert [block_id for block_id, _ in printed.problems] == ["o3", "a1", "a2"]
    line = printed.text.splitlines().index("        achieve at(hall, lab);") + 1
    assert printed.block_at(line, 17) == "f1" and printed.block_at(line, 9) == "a1"
    assert printed.block_at(line, 0) == "a1"


def test_a_goal_s_diagnostics_land_on_its_fact_and_its_achieve():
    """An unknown object is the fact's fault; a goal no plan reaches is the
    achieve's (colc's own planner says so). The blocks are the goals as written,
    not what the planner expands them into."""
    from commonlang.studio.analysis import view_of_text

    path = ROOT / "examples" / "Delivery.commonlang"
    text = path.read_text(encoding="utf-8")

    def errors_on_blocks(changed):
        view = view_of_text(path, changed)
        ids = {}

        def walk(node):
            if isinstance(node, dict):
                if "type" in node and "id" in node:
                    ids[node["id"]] = node
                for value in node.values():
                    walk(value)
            elif isinstance(node, list):
                for value in node:
                    walk(value)
        walk(view["blocks"])
        assert sum(b["type"] == "cl_achieve" for b in ids.values()) == 2
        assert not any(b.get("extraState", {}).get("name", "").startswith("colc_")
                       for b in ids.values())
        return [(ids[d["id"]]["type"], d["message"]) for d in view["block_diagnostics"]
                if d["severity"] == "error"]

    unknown = errors_on_blocks(text.replace("achieve placed(cup, office);",
                                            "achieve placed(cup, attic);"))
    assert unknown == [("cl_fact", "unknown world object 'attic'")]
    # no way into the office any more
    unreachable = errors_on_blocks(text.replace("path(kitchen, office);", "").replace(
        "path(lab, office);", ""))
    assert [kind for kind, _ in unreachable] == ["cl_achieve"], unreachable
    assert "cannot be reached" in unreachable[0][1]
