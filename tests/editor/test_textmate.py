"""The TextMate grammar, run by the engine VS Code uses (vscode-textmate + oniguruma)."""

from __future__ import annotations

import pytest
from colc_testing import EXAMPLES

from commonlang.editor.analysis import analyse
from commonlang.editor.document_index import index_document
from commonlang.editor.vocabulary import vocabulary

TRICKY = {
    "call": "    MoveForward(100);",
    "line_comment": "x = 1; // x",
    "keyword_in_string": 'string s = "if while return int true";',
    "escaped_quote": 's = "a\\"b"; t = 1;',
    "unknown_escape": 's = "bad \\q";',
    "single_quoted": "s = 'it\\'s \"x\" \\u00e9\\r'; t = 1;",
    "quote_in_double": 's = "it\'s"; u = 2;',
    "nand_nor": "b = a !&& c !|| d != !e;",
    "integer": "integer = interval(1); int x = 2;",
    "metamethod_declaration": "    meta boolean Touching();",
    "method_declaration": "    int twice(int n) {",
    "user_call": "x = twice(3) + 42;",
    "compound": "i++; j += 2; k -= 1; m--;",
    "block_comment": "/* starts here\n   if while\n ends */ int y;",
    "unterminated_string": 'x = "abc\nint y;',
    "header": "script Demo targets (ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1) {",
    "keyword_prefix": "iffy = returned + format;",
    "split_header": "script Split targets (ArduinoShieldBot,\n    ShieldBot1),\n"
                    "    (LegoMindstormsEV3, /* the brick */ EV3_1) {",
    "not_numbers": "x = 12abc + 0x1F + 3.14 + 7;",
    "call_on_two_lines": "    MoveForward\n        (100);",
    "goals": "    world {\n        achieve placed(cup, office);\n        observe !path(a, b);\n"
             "        achieve = world + observe;",
}


@pytest.fixture(scope="module")
def tricky(tokenize):
    return tokenize(TRICKY)


def tokens(lines):
    return [tok for line in lines for tok in line]


def scopes_of(lines, text, nth=0):
    """The scopes of the nth token whose text is exactly `text`."""
    matches = [sc for t, sc in tokens(lines) if t == text]
    assert len(matches) > nth, f"no token {text!r} in {[t for t, _ in tokens(lines)]}"
    return matches[nth]


def has(scopes, prefix):
    return any(sc == prefix or sc.startswith(prefix + ".") for sc in scopes)


def test_goal_words_are_keywords_only_where_they_start_their_form(tricky):
    lines = tricky["goals"]
    for word in ("world", "achieve", "observe"):
        assert has(scopes_of(lines, word), "keyword.control"), word
    # the same words as plain names: variables
    assert not has(scopes_of(lines, "achieve", 1), "keyword.control")
    assert not has(scopes_of(lines, "world", 1), "keyword.control")
    assert not has(scopes_of(lines, "observe", 1), "keyword.control")


def test_metamethod_call(tricky):
    assert "support.function.metamethod.commonlang" in scopes_of(tricky["call"], "MoveForward")
    assert "constant.numeric.commonlang" in scopes_of(tricky["call"], "100")


def test_line_comment(tricky):
    lines = tricky["line_comment"]
    assert "comment.line.double-slash.commonlang" in scopes_of(lines, " x")
    assert not has(scopes_of(lines, "x"), "comment")


def test_keyword_inside_a_string_is_not_a_keyword(tricky):
    lines = tricky["keyword_in_string"]
    inside = [(t, sc) for t, sc in tokens(lines) if "string.quoted.double.commonlang" in sc]
    assert "".join(t for t, _ in inside) == '"if while return int true"'
    for text, scopes in inside:
        assert not has(scopes, "keyword") and not has(scopes, "storage.type"), text
    # the type before the string is still a type
    assert "storage.type.commonlang" in scopes_of(lines, "string")


def test_escaped_quote_is_inside_one_string(tricky):
    toks = tokens(tricky["escaped_quote"])
    start = next(i for i, (t, _) in enumerate(toks) if t == '"')
    end = next(i for i, (t, _) in enumerate(toks) if i > start and t == '"')
    string_part = toks[start:end + 1]
    assert "".join(t for t, _ in string_part) == '"a\\"b"'
    assert all("string.quoted.double.commonlang" in sc for _, sc in string_part)
    assert "constant.character.escape.commonlang" in scopes_of(tricky["escaped_quote"], '\\"')
    # after the string, code again: 't' is a variable, not string text
    assert not has(scopes_of(tricky["escaped_quote"], "t"), "string")


def test_single_quoted_string_holds_double_quotes_and_escapes(tricky):
    lines = tricky["single_quoted"]
    toks = tokens(lines)
    start = next(i for i, (t, _) in enumerate(toks) if t == "'")
    end = next(i for i, (t, _) in enumerate(toks) if i > start and t == "'")
    string_part = toks[start:end + 1]
    assert "".join(t for t, _ in string_part) == "'it\\'s \"x\" \\u00e9\\r'"
    assert all("string.quoted.single.commonlang" in sc for _, sc in string_part)
    assert not any(has(sc, "string.quoted.double") for _, sc in string_part)
    for escape in ("\\'", "\\u00e9", "\\r"):
        assert "constant.character.escape.commonlang" in scopes_of(lines, escape)
    assert not has(scopes_of(lines, "t"), "string")


def test_single_quote_inside_double_quotes_is_text(tricky):
    lines = tricky["quote_in_double"]
    assert "string.quoted.double.commonlang" in scopes_of(lines, "it's")
    assert not has(scopes_of(lines, "u"), "string")


def test_unknown_escape_is_marked_invalid(tricky):
    assert has(scopes_of(tricky["unknown_escape"], "\\q"), "invalid.illegal")


def test_nand_and_nor_are_one_operator_token(tricky):
    lines = tricky["nand_nor"]
    texts = [t.strip() for t, _ in tokens(lines)]
    assert "!&&" in texts and "!||" in texts
    assert "keyword.operator.logical.commonlang" in scopes_of(lines, "!&&")
    assert "keyword.operator.logical.commonlang" in scopes_of(lines, "!||")
    assert "keyword.operator.comparison.commonlang" in scopes_of(lines, "!=")
    assert "keyword.operator.logical.commonlang" in scopes_of(lines, "!")


def test_integer_is_not_the_keyword_int(tricky):
    lines = tricky["integer"]
    assert not has(scopes_of(lines, "integer"), "storage.type")
    assert "variable.other.commonlang" in scopes_of(lines, "integer")
    assert "entity.name.function.call.commonlang" in scopes_of(lines, "interval")
    assert "storage.type.commonlang" in scopes_of(lines, "int")


def test_words_that_start_with_a_keyword_are_names(tricky):
    lines = tricky["keyword_prefix"]
    for word in ("iffy", "returned", "format"):
        assert not has(scopes_of(lines, word), "keyword"), word


def test_declarations(tricky):
    meta = tricky["metamethod_declaration"]
    assert "keyword.control.commonlang" in scopes_of(meta, "meta")
    assert "storage.type.commonlang" in scopes_of(meta, "boolean")
    assert "entity.name.function.metamethod.commonlang" in scopes_of(meta, "Touching")
    method = tricky["method_declaration"]
    assert "entity.name.function.commonlang" in scopes_of(method, "twice")
    assert "storage.type.commonlang" in scopes_of(method, "int", 1)


def test_user_call_and_number(tricky):
    lines = tricky["user_call"]
    assert "entity.name.function.call.commonlang" in scopes_of(lines, "twice")
    assert "constant.numeric.commonlang" in scopes_of(lines, "42")


def test_increment_and_compound_assignment(tricky):
    lines = tricky["compound"]
    for op in ("++", "--"):
        assert "keyword.operator.increment.commonlang" in scopes_of(lines, op)
    for op in ("+=", "-="):
        assert "keyword.operator.assignment.commonlang" in scopes_of(lines, op)


def test_block_comment_spans_lines(tricky):
    lines = tricky["block_comment"]
    assert all("comment.block.commonlang" in sc for _, sc in lines[1])
    assert "storage.type.commonlang" in scopes_of(lines, "int")


def test_unterminated_string_ends_at_the_line_end(tricky):
    assert "storage.type.commonlang" in scopes_of(tricky["unterminated_string"], "int")


def test_script_header(tricky):
    lines = tricky["header"]
    assert "entity.name.type.script.commonlang" in scopes_of(lines, "Demo")
    assert "keyword.control.commonlang" in scopes_of(lines, "targets")
    assert "entity.name.type.robot-kind.commonlang" in scopes_of(lines, "LegoMindstormsEV3")
    assert "entity.name.type.robot-configuration.commonlang" in scopes_of(lines, "ShieldBot1")


def test_every_keyword_type_and_boolean_alone(tokenize):
    v = vocabulary()
    words = {f"w_{w}": w for w in v.keywords + v.types + v.booleans}
    result = tokenize(words)
    for key, word in words.items():
        (text, scopes), = [t for t in tokens(result[key]) if t[0].strip()]
        assert text == word
        expected = ("constant.language.boolean" if word in v.booleans else
                    "storage.type" if word in v.types else "keyword.control")
        assert has(scopes, expected), (word, scopes)


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_examples_agree_with_the_parser(tokenize, example):
    """Every name the parser resolves is highlighted as what it is."""
    text = example.read_text()
    lines = tokenize({"doc": text})["doc"]
    analysis = analyse(example, text)
    assert analysis.parsed
    index = index_document(analysis.program, analysis.source)

    def scopes_at(line, col):
        pos = 0
        for tok_text, scopes in lines[line - 1]:
            if pos <= col - 1 < pos + len(tok_text):
                return tok_text, scopes
            pos += len(tok_text)
        raise AssertionError(f"no token at {line}:{col}")

    expected = {"metamethod": ("support.function.metamethod", "entity.name.function.metamethod"),
                "method": ("entity.name.function",),
                "robot-kind": ("entity.name.type.robot-kind",),
                "robot-configuration": ("entity.name.type.robot-configuration",),
                "script": ("entity.name.type.script",),
                "variable": ("variable",)}
    checked = 0
    for occ in index.occurrences:
        text_at, scopes = scopes_at(occ.line, occ.col)
        assert text_at == occ.name, (occ, text_at)
        assert any(has(scopes, prefix) for prefix in expected[occ.kind]), \
            (occ.name, occ.kind, scopes)
        checked += 1
    assert checked > 0
    for tok_text, scopes in tokens(lines):
        assert not has(scopes, "invalid"), tok_text
    for number, line in enumerate(text.split("\n"), 1):
        if line.lstrip().startswith("//"):
            assert all(has(sc, "comment") for t, sc in lines[number - 1] if t.strip())


def test_a_target_pair_split_over_lines_or_with_a_comment(tricky):
    lines = tricky["split_header"]
    assert "entity.name.type.script.commonlang" in scopes_of(lines, "Split")
    assert "entity.name.type.robot-kind.commonlang" in scopes_of(lines, "ArduinoShieldBot")
    assert "entity.name.type.robot-configuration.commonlang" in scopes_of(lines, "ShieldBot1")
    assert "entity.name.type.robot-kind.commonlang" in scopes_of(lines, "LegoMindstormsEV3")
    assert "entity.name.type.robot-configuration.commonlang" in scopes_of(lines, "EV3_1")
    assert has(scopes_of(lines, " the brick "), "comment.block")
    for name in ("ShieldBot1", "EV3_1", "LegoMindstormsEV3"):
        assert not has(scopes_of(lines, name), "entity.name.type.script"), name


def test_what_looks_like_a_number_but_is_not_is_invalid(tricky):
    lines = tricky["not_numbers"]
    for text in ("12abc", "0x1F", "3.14"):
        assert has(scopes_of(lines, text), "invalid.illegal"), text
    assert "constant.numeric.commonlang" in scopes_of(lines, "7")


def test_a_metamethod_call_with_its_parenthesis_on_the_next_line(tricky):
    lines = tricky["call_on_two_lines"]
    assert "support.function.metamethod.commonlang" in scopes_of(lines, "MoveForward")


def _textmate_classes(lines):
    """lexical_cases.classes of a text as the TextMate grammar scopes it (the line
    breaks, which TextMate never sees, as '.')."""
    marks = []
    for line in lines:
        for text, scopes in line:
            comment = any(sc.startswith("comment.") for sc in scopes)
            string = any(sc.startswith("string.") for sc in scopes)
            marks.append(("c" if comment else "s" if string else ".") * len(text))
        marks.append(".")
    return "".join(marks)[:-1]


def test_comments_and_strings_are_where_the_lexicon_has_them(tokenize):
    from lexical_cases import TRICKY, classes

    scoped = tokenize(TRICKY)
    for name, text in TRICKY.items():
        lexicon_marks = "".join("." if ch == "\n" else mark
                                for ch, mark in zip(text, classes(text)))
        assert _textmate_classes(scoped[name]) == lexicon_marks, name


def test_unexpected_characters_are_marked_where_colc_reports_them(tokenize):
    from commonlang.frontend import lexicon

    text = ("x\u00a0= 1;\x0c y = a & b && c | d || e;\u200b z = caf\u00e9 @ 2;\n"
            '    Log("\u00a0 & ok"); // \u00a0 & ok')
    (lines,) = tokenize({"odd": text}).values()
    marked = [t for line in lines for t, scopes in line
              if "invalid.illegal.character.commonlang" in scopes]
    assert marked == [piece for kind, piece, _ in lexicon.scan(text) if kind == "other"]
    assert marked == ["\u00a0", "\x0c", "&", "|", "\u200b", "\u00e9", "@"]
