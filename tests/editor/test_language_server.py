"""`colc lsp` driven over stdio by pygls' language client, as an editor would."""

from __future__ import annotations

import random
import re

import pytest
from colc_testing import EXAMPLES

from commonlang.editor.vocabulary import vocabulary

FEATURES = """\
script Demo targets (LegoMindstormsEV3, EV3_1), (ArduinoShieldBot, ShieldBot1) {
    int count = 0;
    int helper(int step) {
        int other = step;
        return other + count;
    }
    void loop() {
        ReadSensors();
        int near = Distance();
        count = helper(near);

        int later = 1;
        if (Touching()) {
            LightOn();
        }
    }
}

metamethodscollection {
    meta void ReadSensors();
    meta boolean Touching();
    meta int Distance();
    meta void LightOn();
}
"""

ERRORS = """\
script Demo targets (LegoMindstormsEV3, EV3_1) {
    int count = 0;
    void loop() {
        count = "x";
        Beep();
        MoveForward(true);
        undefinedThing++;
    }
}

metamethodscollection {
    meta void MoveForward(int time);
}
"""


def at(text, needle, nth=0, offset=0):
    """0-based (line, character) of the nth occurrence of needle (+ offset)."""
    index = -1
    for _ in range(nth + 1):
        index = text.index(needle, index + 1)
    index += offset
    line = text.count("\n", 0, index)
    return line, index - (text.rfind("\n", 0, index) + 1)


def span(diagnostic):
    r = diagnostic.range
    return (r.start.line, r.start.character, r.end.line, r.end.character)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("scripts")


@pytest.fixture
def features_doc(lsp, folder):
    uri = (folder / "Features.commonlang").as_uri()
    diagnostics = lsp.open(uri, FEATURES)
    yield uri, diagnostics
    lsp.close(uri)


# ----- diagnostics ------------------------------------------------------------------

def test_every_error_of_a_document_with_its_exact_range(lsp, folder):
    uri = (folder / "Errors.commonlang").as_uri()
    got = lsp.open(uri, ERRORS)
    expected = [
        # an expression is underlined whole: '"x"', 'true'
        ((3, 16, 3, 19), "cannot assign a string to 'count'"),
        ((4, 8, 4, 12), "unknown metamethod 'Beep'"),
        ((5, 20, 5, 24), "argument 1 of metamethod 'MoveForward' must be an int"),
        ((6, 8, 6, 22), "unknown variable 'undefinedThing'"),
    ]
    assert [span(d) for d in got] == [where for where, _ in expected]
    for diagnostic, (_, fragment) in zip(got, expected):
        assert diagnostic.severity.name == "Error"
        assert diagnostic.message.startswith(fragment), diagnostic.message
    assert all(d.source == "colc" for d in got)
    # notes travel with their message
    assert "note: declare it in metamethodscollection" in got[1].message
    lsp.close(uri)


def test_warnings_for_metamethods_a_target_lacks(features_doc):
    _, got = features_doc
    warnings = [(span(d), d.message) for d in got]
    assert len(warnings) == 2 and all(d.severity.name == "Warning" for d in got)
    line, char = at(FEATURES, "Distance()")
    assert warnings[0][0] == (line, char, line, char + len("Distance"))
    assert "robot kind 'ArduinoShieldBot'" in warnings[0][1]
    line, char = at(FEATURES, "LightOn()")
    assert warnings[1][0] == (line, char, line, char + len("LightOn"))
    assert "robot kind 'LegoMindstormsEV3'" in warnings[1][1]


def test_a_syntax_error_and_then_its_fix(lsp, folder):
    uri = (folder / "Syntax.commonlang").as_uri()
    broken = FEATURES.replace("ReadSensors();\n        int near", "ReadSensors()\n        int near")
    got = lsp.open(uri, broken)
    assert len(got) == 1 and got[0].severity.name == "Error"
    # a missing ';' is reported right after what precedes it, as gcc and rustc do
    line, char = at(broken, "ReadSensors()\n        int near")
    assert span(got[0])[:2] == (line, char + len("ReadSensors()"))
    assert got[0].message.startswith("expected")
    fixed = lsp.change(uri, FEATURES)
    assert [d.severity.name for d in fixed] == ["Warning", "Warning"]
    lsp.close(uri)


def test_the_unsaved_text_is_checked_not_the_file(lsp, folder):
    path = folder / "Saved.commonlang"
    path.write_text(FEATURES)
    uri = path.as_uri()
    got = lsp.open(uri, FEATURES.replace("ReadSensors();", "ReadSensorz();", 1))
    assert [d.message.split("\n")[0] for d in got if d.severity.name == "Error"] == [
        "unknown metamethod 'ReadSensorz'"]
    assert "did you mean 'ReadSensors'?" in got[0].message
    assert len(lsp.change(uri, FEATURES)) == 2      # back to the two warnings
    # an empty buffer is empty, even though the file on disk is not
    (empty,) = lsp.change(uri, "")
    assert span(empty) == (0, 0, 0, 0) and empty.message.startswith("expected")
    lsp.close(uri)


def test_ranges_are_in_utf16_code_units(lsp, folder):
    uri = (folder / "Emoji.commonlang").as_uri()
    text = FEATURES.replace("ReadSensors();", 'string s = "\U0001F600\U0001F600"; missing = 1;', 1)
    got = [d for d in lsp.open(uri, text) if d.severity.name == "Error"]
    line, char = at(text, "missing")
    # two characters outside the BMP before it: two UTF-16 units each
    assert span(got[0]) == (line, char + 2, line, char + 2 + len("missing"))
    lsp.close(uri)


def test_broken_robot_file_is_reported_in_it_and_at_the_target_pair(lsp, folder):
    (folder / "BrokenKind.xml").write_text('<robot-kind name="BrokenKind" target="arduino">\n'
                                           "  <doc>unclosed\n</robot-kind>\n")
    uri = (folder / "Robots.commonlang").as_uri()
    xml_uri = (folder / "BrokenKind.xml").as_uri()
    text = FEATURES.replace("(LegoMindstormsEV3, EV3_1), ", "(BrokenKind, EV3_1), ")
    got = lsp.open(uri, text)
    line, char = at(text, "BrokenKind")
    summary = [d for d in got if "BrokenKind.xml" in d.message]
    assert len(summary) == 1 and summary[0].severity.name == "Error"
    assert span(summary[0]) == (line, char, line, char + len("BrokenKind"))
    in_xml = lsp.diagnostics[xml_uri].diagnostics
    assert in_xml and "malformed XML" in in_xml[0].message
    # once the script no longer names it, the robot file's diagnostics are withdrawn
    lsp.change(uri, FEATURES)
    assert list(lsp.diagnostics[xml_uri].diagnostics) == []
    lsp.close(uri)


def test_closing_clears_diagnostics(lsp, folder):
    uri = (folder / "Closing.commonlang").as_uri()
    assert lsp.open(uri, ERRORS)
    lsp.close(uri)
    lsp.hover(uri.replace("Closing", "Other"), 0, 0)   # a round trip: the close is handled
    assert list(lsp.diagnostics[uri].diagnostics) == []


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_examples_check_clean_like_colc_check(lsp, example):
    uri = example.resolve().as_uri()
    got = lsp.open(uri, example.read_text())
    assert [d for d in got if d.severity.name == "Error"] == []
    lsp.close(uri)


# ----- hover, completion, definition, outline ----------------------------------------

def test_hover_on_a_metamethod_call(lsp, features_doc):
    uri, _ = features_doc
    hover = lsp.hover(uri, *at(FEATURES, "Distance()", offset=3))
    text = hover.contents.value
    assert "meta int Distance()" in text
    assert "Distance in centimetres to the nearest object" in text   # EV3's <doc>
    assert "Implemented by (LegoMindstormsEV3, EV3_1)." in text
    assert "Not implemented by (ArduinoShieldBot, ShieldBot1): a call evaluates to 0 there" \
        in text
    line, char = at(FEATURES, "Distance()")
    assert (hover.range.start.line, hover.range.start.character,
            hover.range.end.character) == (line, char, char + len("Distance"))


def test_hover_on_a_void_metamethod_and_on_its_declaration(lsp, features_doc):
    uri, _ = features_doc
    call = lsp.hover(uri, *at(FEATURES, "LightOn();")).contents.value
    assert "Not implemented by (LegoMindstormsEV3, EV3_1): a call is left out there" in call
    assert "**ArduinoShieldBot**" in call and "**LegoMindstormsEV3**" not in call
    declaration = lsp.hover(uri, *at(FEATURES, "ReadSensors();", 1)).contents.value
    assert "meta void ReadSensors()" in declaration
    assert "Implemented by (LegoMindstormsEV3, EV3_1), (ArduinoShieldBot, ShieldBot1)." \
        in declaration


def test_hover_on_variables_methods_and_nothing(lsp, features_doc):
    uri, _ = features_doc
    variable = lsp.hover(uri, *at(FEATURES, "count", 1)).contents.value
    assert "int count" in variable and "global variable of script Demo" in variable
    param = lsp.hover(uri, *at(FEATURES, "step;")).contents.value
    assert "int step" in param and "parameter of helper" in param
    method = lsp.hover(uri, *at(FEATURES, "helper(near)")).contents.value
    assert "int helper(int step)" in method
    assert lsp.hover(uri, *at(FEATURES, "\n\n", offset=1)) is None
    assert lsp.hover(uri, 500, 3) is None


def labels(items):
    return {item.label for item in items}


def test_completion_in_a_method_body(lsp, features_doc):
    uri, _ = features_doc
    got = lsp.completion(uri, *at(FEATURES, "\n\n        int later", offset=1))
    names = labels(got)
    assert {"ReadSensors", "Touching", "Distance", "LightOn"} <= names      # metamethods
    assert {"helper", "loop"} <= names                                     # methods
    assert {"count", "near"} <= names                                      # in scope
    assert not {"later", "other", "step"} & names                          # not in scope
    assert {"while", "if", "return", "int"} <= names                       # statements
    # what cannot start a statement is not offered there
    assert not {"script", "meta", "metamethodscollection", "targets", "true"} & names
    distance = next(i for i in got if i.label == "Distance")
    assert distance.detail == "meta int Distance()"
    assert "Distance in centimetres" in distance.documentation.value


def test_completion_while_the_line_is_half_typed(lsp, folder):
    uri = (folder / "Typing.commonlang").as_uri()
    typing = FEATURES.replace("\n\n        int later", "\n        Dis\n        int later")
    diagnostics = lsp.open(uri, typing)
    assert diagnostics[0].severity.name == "Error"          # it does not parse
    names = labels(lsp.completion(uri, *at(typing, "Dis\n", offset=3)))
    assert {"Distance", "count", "near", "helper"} <= names
    assert "later" not in names
    lsp.close(uri)


def test_completion_in_the_collection_offers_no_variables(lsp, features_doc):
    uri, _ = features_doc
    names = labels(lsp.completion(uri, *at(FEATURES, "meta int Distance")))
    assert {"meta", "int", "void"} <= names
    assert not {"count", "near", "Distance", "helper"} & names


def test_definition_of_variables_and_methods(lsp, features_doc):
    uri, _ = features_doc
    (found,) = lsp.definition(uri, *at(FEATURES, "near)"))
    line, char = at(FEATURES, "near =")
    assert found.uri == uri
    assert (found.range.start.line, found.range.start.character,
            found.range.end.character) == (line, char, char + 4)
    (found,) = lsp.definition(uri, *at(FEATURES, "helper(near)", offset=2))
    assert (found.range.start.line, found.range.start.character) == at(FEATURES, "helper(int")
    (found,) = lsp.definition(uri, *at(FEATURES, "step;"))
    assert (found.range.start.line, found.range.start.character) == at(FEATURES, "step)")


def test_definition_of_a_metamethod_includes_its_implementations(lsp, features_doc):
    uri, _ = features_doc
    found = lsp.definition(uri, *at(FEATURES, "Touching()"))
    assert found[0].uri == uri
    assert (found[0].range.start.line, found[0].range.start.character) == \
        at(FEATURES, "Touching();")
    robot_files = sorted(loc.uri.rsplit("/", 1)[1] for loc in found[1:])
    assert robot_files == ["ArduinoShieldBot.xml", "LegoMindstormsEV3.xml"]


def test_outline(lsp, features_doc):
    uri, _ = features_doc
    symbols = lsp.symbols(uri)
    assert [s.name for s in symbols] == ["Demo", "metamethodscollection"]
    assert [c.name for c in symbols[0].children] == ["count", "helper", "loop"]
    assert [c.name for c in symbols[1].children] == ["ReadSensors", "Touching", "Distance",
                                                     "LightOn"]
    # LSP's rule: a symbol's range holds its selection range and its children's ranges
    def key(position):
        return (position.line, position.character)

    def holds(outer, inner):
        return key(outer.start) <= key(inner.start) and key(inner.end) <= key(outer.end)

    def check(symbol):
        assert holds(symbol.range, symbol.selection_range), symbol.name
        for child in symbol.children or []:
            assert holds(symbol.range, child.range), (symbol.name, child.name)
            check(child)

    for symbol in symbols:
        check(symbol)
    script = symbols[0]
    closing = FEATURES[:FEATURES.index("\n\nmetamethodscollection")].count("\n")
    assert (script.range.start.line, script.range.end.line) == (0, closing)
    loop = script.children[2]
    assert key(loop.range.start) == at(FEATURES, "void loop")
    assert key(loop.range.end) == at(FEATURES, "    }\n}", offset=5)


# ----- robustness -------------------------------------------------------------------

RESERVED = set(vocabulary().reserved)


def _mutations(seed, count):
    rng = random.Random(seed)
    pieces = ["{", "}", "(", ")", ";", '"', "\\", "/*", "*/", "//", "!&&", "meta", "int",
              "\U0001F600", "\x00", "\t", "\n", "script", "=", "9" * 30, "é"]
    words = ["loop", "setup", "x", "Beep", "EV3_1", "ShieldBot1", "LightOn", "Distance",
             "Nowhere", "count"]
    texts = []
    base = EXAMPLES[0].read_text() if EXAMPLES else FEATURES
    for _ in range(count):
        text = rng.choice([base, FEATURES, ERRORS])
        # half of the texts only get names swapped, so that most of those still parse
        gentle = rng.random() < 0.5
        for _ in range(rng.randint(1, 6)):
            i = rng.randrange(len(text) + 1)
            op = 0.6 if gentle else rng.random()
            if op < 0.3:
                text = text[:i] + text[i + rng.randint(1, 20):]
            elif op < 0.55:
                text = text[:i] + rng.choice(pieces) + text[i:]
            elif op < 0.85:
                # swap one name for another: still parses, so the checker, the robot
                # lookup, lowering and the index get odd but well-formed trees
                names = [m for m in re.finditer(r"[A-Za-z_]\w*", text)
                         if m.group() not in RESERVED]
                if names:
                    victim = rng.choice(names)
                    word = rng.choice([m.group() for m in names] + words)
                    text = text[:victim.start()] + word + text[victim.end():]
            else:
                j = rng.randrange(len(text) + 1)
                text = text[:i] + text[j:j + 30] + text[i:]
        texts.append(text)
    texts += ["", "\n\n", "script", "metamethodscollection {", "}" * 50,
              "script A targets (B, C) { void loop() { x = " + "(" * 400 + "1" + ")" * 400
              + "; } } metamethodscollection { }",
              "script A targets (B, C) { void loop() { x = " + "+".join(["1"] * 3000)
              + "; } } metamethodscollection { }",
              FEATURES.replace("}", ""), "\ufeff" + FEATURES, FEATURES.replace("\n", "\r\n")]
    return texts


def test_random_and_broken_texts_never_kill_the_server(lsp, folder):
    uri = (folder / "Fuzz.commonlang").as_uri()
    lsp.open(uri, FEATURES)
    rng = random.Random(7)
    for text in _mutations(seed=1, count=120):
        diagnostics = lsp.change(uri, text)      # every version gets an answer
        assert isinstance(diagnostics, (list, tuple))
        lines = text.split("\n")
        line = rng.randrange(len(lines) + 2)
        char = rng.randrange(len(lines[line]) + 3) if line < len(lines) else 0
        lsp.hover(uri, line, char)
        lsp.completion(uri, line, char)
        lsp.definition(uri, line, char)
    assert lsp.alive
    # and it still works properly afterwards
    assert [d.severity.name for d in lsp.change(uri, FEATURES)] == ["Warning", "Warning"]
    assert "meta int Distance()" in lsp.hover(uri, *at(FEATURES, "Distance()")).contents.value
    lsp.close(uri)


def test_a_too_deeply_nested_text_becomes_a_diagnostic(lsp, folder):
    uri = (folder / "Deep.commonlang").as_uri()
    deep = FEATURES.replace("int near = Distance();",
                            "int near = " + "(" * 2000 + "1" + ")" * 2000 + ";")
    got = lsp.open(uri, deep)
    assert len(got) >= 1 and got[0].severity.name == "Error"
    assert lsp.alive
    lsp.close(uri)
