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
    programs = parsed_programs()
    assert len(programs) > 30
    for path in programs:
        text = path.read_text(encoding="utf-8")
        blocks = blocks_of(text, str(path))
        printed = program_text(blocks).text
        assert _shape(parse(SourceFile("a", printed), Reporter())) == \
            _shape(parse(SourceFile("a", text), Reporter())), path
        assert [t.text for t in tokens(printed) if t.kind == "comment"] == \
            [t.text for t in tokens(text) if t.kind == "comment"], path
        assert program_text(blocks_of(printed)).text == printed, path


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
