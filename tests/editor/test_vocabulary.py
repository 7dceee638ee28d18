"""The editor's vocabulary and grammar agree with the parser and grammar/commonlang.tx."""

from __future__ import annotations

import json
import re

import pytest
from colc_testing import ROOT

from commonlang.diagnostics import CompileError
from commonlang.editor.textmate import grammar
from commonlang.editor.vocabulary import vocabulary
from commonlang.frontend import syntax as s
from commonlang.frontend.lexicon import ESCAPES
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile

# docs/language.md#types: the types and literal words every CommonLang file may use
TYPES = {"int", "boolean", "string", "void"}
LITERALS = {"true", "false"}


def _quoted_words(grammar_text):
    """Single-quoted words of a textX grammar, skipping comments and /regex/ literals
    (the grammar's own regexes contain // and /*, so comments cannot be cut naively)."""
    words, i, n = [], 0, len(grammar_text)
    while i < n:
        ch = grammar_text[i]
        if ch == "'":
            end = grammar_text.index("'", i + 1)
            words.append(grammar_text[i + 1:end])
            i = end + 1
        elif grammar_text.startswith("//", i):
            end = grammar_text.find("\n", i)
            i = n if end < 0 else end
        elif grammar_text.startswith("/*", i):
            i = grammar_text.index("*/", i) + 2
        elif ch == "/":
            i += 1
            while grammar_text[i] != "/":
                i += 2 if grammar_text[i] == "\\" else 1
            i += 1
        else:
            i += 1
    return [w for w in words if re.fullmatch(r"[A-Za-z_]\w*", w)]


def _alternatives(pattern):
    """The words of a `\\b(?:a|b|c)\\b` pattern."""
    found = re.fullmatch(r"\\b\(\?:([\w|]+)\)\\b", pattern)
    assert found, pattern
    return found.group(1).split("|")


def test_generated_keywords_are_the_grammar_keywords():
    words = set(_quoted_words((ROOT / "grammar" / "commonlang.tx").read_text()))
    expected = words - TYPES - LITERALS
    tm = grammar()["repository"]
    # goals and tasks: words the grammar matches but the Name rule accepts
    contextual = {"world", "goals", "from", "achieve", "observe"}
    assert set(vocabulary().contextual) == contextual
    assert set(_alternatives(tm["keywords"]["match"])) == expected - contextual
    assert set(_alternatives(tm["types"]["match"])) == TYPES
    assert set(_alternatives(tm["booleans"]["match"])) == LITERALS
    # the keywords the issue names are all there
    assert {"script", "targets", "metamethodscollection", "meta", "if", "else", "while",
            "for", "return"} <= expected


def test_reserved_words_are_what_the_name_rule_refuses():
    v = vocabulary()
    name = re.compile(v.name_pattern)
    for word in v.reserved:
        assert not name.fullmatch(word), word
    for word in ("integer", "scripts", "Meta", "iff", "truely", "voidx", "x"):
        assert name.fullmatch(word), word
    assert set(v.reserved) == set(v.keywords) | TYPES | LITERALS


def _parse_statement(text):
    source = SourceFile("t.commonlang", "script T targets (A, B) {\n void loop() {\n  "
                        + text + "\n }\n}\nmetamethodscollection { }\n")
    return parse(source).scripts[0].methods[0].body.statements[0]


@pytest.mark.parametrize("op", [op for op, cls in vocabulary().operators.items()
                                if cls not in ("assignment", "increment")
                                and op not in ("!",)])
def test_every_binary_operator_is_one_token_for_the_parser(op):
    statement = _parse_statement(f"x = a {op} b;")
    value = statement.value
    if op.startswith("!") and op != "!=":
        # NAND / NOR: one operator token, read as !(a && b) / !(a || b)
        assert isinstance(value, s.Unary) and value.op == "!"
        assert isinstance(value.operand, s.Binary) and value.operand.op == op[1:]
    else:
        assert isinstance(value, s.Binary) and value.op == op


@pytest.mark.parametrize("op", [op for op, cls in vocabulary().operators.items()
                                if cls == "assignment"])
def test_assignment_operators_parse(op):
    statement = _parse_statement(f"x {op} 1;")
    assert isinstance(statement, s.Assign) and statement.op == op


def test_increment_operators_and_unary_operators_parse():
    v = vocabulary()
    for op in (o for o, cls in v.operators.items() if cls == "increment"):
        statement = _parse_statement(f"x{op};")
        assert isinstance(statement, s.Increment) and statement.op == op
    for op in ("-", "!"):
        assert op in v.operators
        assert isinstance(_parse_statement(f"x = {op}y;").value, s.Unary)


def test_string_escapes_match_the_parser():
    for escape in (*ESCAPES, "u00e9"):
        _parse_statement(f'x = "a\\{escape}b";')
        _parse_statement(f"x = 'a\\{escape}b';")
    with pytest.raises(CompileError) as caught:
        _parse_statement('x = "a\\qb";')
    assert "unknown escape" in caught.value.diagnostics[0].message


def test_textmate_json_is_plain_json(grammar_file):
    data = json.loads(grammar_file.read_text())
    assert data == json.loads(json.dumps(grammar()))
    assert data["scopeName"] == "source.commonlang"
