"""Every module that reads CommonLang text without parsing it sees the comments and
strings the lexicon defines (tests/lexical_cases.py): the formatter, the studio's
layout, the incremental parser's cutter, the outline and folding, and the
language server's completion context. (The TextMate grammar: tests/editor/
test_textmate.py.)"""

from __future__ import annotations

import pytest
from lexical_cases import TRICKY, classes

from commonlang.editor import call_context, structure
from commonlang.editor.incremental import cut
from commonlang.editor.robot_library import in_collection
from commonlang.frontend import formatter, lexicon
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile
from commonlang.studio import layout

CASES = sorted(TRICKY.items())


def _marks(text, spans):
    """Marks like lexical_cases.classes from (kind, start offset, text) spans."""
    marks = ["."] * len(text)
    for kind, start, piece in spans:
        if kind in ("comment", "string"):
            marks[start:start + len(piece)] = kind[0] * len(piece)
    return "".join(marks)


@pytest.mark.parametrize("name, text", CASES, ids=[n for n, _ in CASES])
def test_the_studio_layout_sees_the_lexicons_comments_and_strings(name, text):
    source = SourceFile("t", text)
    starts = source._line_starts
    spans = [(t.kind, starts[t.line - 1] + t.col - 1, t.text) for t in layout.tokens(text)]
    assert _marks(text, spans) == classes(text)


@pytest.mark.parametrize("name, text", CASES, ids=[n for n, _ in CASES])
def test_the_formatter_sees_the_lexicons_comments_and_strings(name, text):
    tokens, _ = formatter._tokens(text)
    scanned = list(lexicon.scan(text))
    assert [(t.kind, t.text) for t in tokens if t.kind in ("comment", "string")] == \
        [(kind, piece) for kind, piece, _ in scanned if kind in ("comment", "string")]
    # an unclosed comment or string is no token it could write: it refuses the text
    assert any(t.kind == "other" for t in tokens) == \
        any(kind in ("open_comment", "open_string", "other") for kind, _, _ in scanned)


_PROGRAM = """script Tricky targets (ArduinoShieldBot, ShieldBot1) {
    string url = "http://a/*b*/c"; // { not a block
    void loop() {
        BODY
    }
    /* a method ' that " was { removed
    void old() { }
    */
    void other() {
        Log('}' + "{");
    }
}

metamethodscollection {
    meta void Log(string text);
}
"""
# statements holding the tricky pieces (each parses)
_BODIES = ['Log("http://example.org");', 'Log("/* no comment"); // */',
           'Log("say \\"hi\\" // still text");', "Log('it\\'s \"/*\" here');",
           "Log(\"x\"); // it's \"quoted\"", "/* don't \"stop\n here */ Log(\"x\");",
           'Log("\\\\" + \'\\\\\'); // "', 'Log("{"); /* } */ Log(\'}\'); // {',
           "Log('/*'); /* ' */"]


def _program(body):
    return _PROGRAM.replace("BODY", body)


@pytest.mark.parametrize("body", _BODIES)
def test_the_incremental_cutter_finds_the_members_the_parser_finds(body):
    text = _program(body)
    (script,) = parse(SourceFile("Tricky.commonlang", text)).scripts
    members, ok = cut(text)
    assert ok
    source = SourceFile("Tricky.commonlang", text)
    assert [source.position(start) for start, _ in members] == \
        sorted([(g.line, g.col) for g in script.globals] +
               [(m.line, m.col) for m in script.methods])


@pytest.mark.parametrize("body", ['Log("abc\\', "/* never closed 'x' \"y\""])
def test_the_incremental_cutter_leaves_an_unclosed_string_or_comment_to_the_parser(body):
    _, ok = cut(_program(body))
    assert not ok


def test_folding_skips_braces_in_strings_and_comments():
    text = _program('Log("{"); // {')
    lines = text.splitlines()
    comment = next(n for n, line in enumerate(lines, 1) if "/* a method" in line)
    blocks = [n for n, line in enumerate(lines, 1)
              if line.endswith("{") and "//" not in line and "/*" not in line]
    folds = structure.folding_ranges(text)
    assert [f for f in folds if f.comment] == [structure.Fold(comment, comment + 2, True)]
    # the script, loop, other and the collection: not the global's comment, nor old()
    assert sorted(f.start for f in folds if not f.comment) == blocks


@pytest.mark.parametrize("before, depth", [
    ('    void loop() {\n        Log("{");', 2),
    ("    void loop() {\n        Log('{'); // {", 2),
    ("    void loop() {\n        /* } */ Log('}", 2),
    ("    void loop() { }\n    // }\n", 1),
])
def test_the_completion_context_counts_braces_outside_strings_and_comments(before, depth):
    lines = ("script S targets (K, C) {\n" + before).split("\n")
    assert call_context.brace_depth(lines, len(lines), len(lines[-1]) + 1) == depth


def test_the_completion_context_finds_the_call_past_a_parenthesis_in_a_string():
    before = call_context.text_before(["        Log('(' + x, "], 1, 21)
    assert call_context.open_call(before) == call_context.OpenCall("Log", 1)


def test_library_completions_ignore_a_collection_in_a_comment():
    lines = ["// metamethodscollection {", "script S targets (K, C) {", "    "]
    assert not in_collection(lines, 3, 5)
    assert in_collection(["metamethodscollection {", "    /* } */ "], 2, 13)
