"""The language server's member-by-member parsing and lowering give exactly what a
fresh whole-file check gives, for every script of the repository and a run of edits."""

from __future__ import annotations

import random

import pytest
from colc_testing import ROOT

from commonlang.diagnostics import CompileError, Reporter
from commonlang.editor.analysis import DocumentAnalyser, analyse
from commonlang.editor.incremental import IncrementalParser, cut
from commonlang.frontend import syntax as s
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile

SCRIPTS = sorted(p for p in ROOT.glob("**/*.commonlang")
                 if ".git" not in p.parts and "node_modules" not in p.parts)


def tree(node):
    """A syntax tree as plain data, without the checker's annotations."""
    if isinstance(node, list):
        return [tree(x) for x in node]
    if isinstance(node, s.Node):
        # (an expression's type is the checker's; a declaration's is what it declares)
        skip = ("symbol", "callee") + (("type",) if isinstance(node, s.Expr) else ())
        return (type(node).__name__, tuple((k, tree(v)) for k, v in vars(node).items()
                                           if k not in skip))
    return node


def outcome(parse_function, path, text):
    reporter = Reporter()
    try:
        return tree(parse_function(SourceFile(path, text), reporter)), reporter.diagnostics
    except CompileError as exc:
        return None, exc.diagnostics


def edits(text, rng):
    """Versions of `text` an editor could send one after another."""
    yield text
    lines = text.split("\n")
    for _ in range(6):
        row = rng.randrange(len(lines))
        choice = rng.random()
        if choice < 0.3:
            lines.insert(row, "")                              # Enter
        elif choice < 0.5 and lines[row].strip():
            lines[row] = lines[row][:-1]                       # Backspace
        elif choice < 0.7:
            lines[row] = lines[row] + " // note"               # a comment
        elif choice < 0.8:
            lines[row] = lines[row].replace("1", "2", 1)       # a digit
        elif choice < 0.9:
            # a new declaration: every name may now resolve differently
            first = next((i for i, x in enumerate(lines) if x.startswith("script")), None)
            if first is not None and lines[first].rstrip().endswith("{"):
                lines.insert(first + 1, "    int added = 1;")
        else:
            lines[row] = lines[row] + "x"                      # a half-typed name
        yield "\n".join(lines)
    yield text


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_same_tree_and_diagnostics_as_a_whole_parse(path):
    text = path.read_text(encoding="utf-8").replace("\r\n", "\n")
    incremental = IncrementalParser()
    rng = random.Random(str(path.name))
    for version in edits(text, rng):
        assert outcome(incremental.parse, str(path), version) == \
            outcome(parse, str(path), version), version


def test_a_keystroke_parses_one_member_again():
    text = (ROOT / "examples" / "Patrol.commonlang").read_text()
    incremental = IncrementalParser()
    incremental.parse(SourceFile("P.commonlang", text), Reporter())
    changed = text.replace("void loop() {", "void loop() { ", 1)
    incremental.parse(SourceFile("P.commonlang", changed), Reporter())
    assert incremental.reparsed == 1
    incremental.parse(SourceFile("P.commonlang", "\n" + changed), Reporter())
    assert incremental.reparsed == 0          # only moved down one line


def test_texts_that_cannot_be_cut_are_parsed_whole():
    assert cut("script A targets (K, C) { void loop() { /* } }")[1] is False
    assert cut('script A targets (K, C) { void loop() { Log("}); } }')[1] is False
    assert cut("script A targets (K, C) { void loop() { } } }")[1] is False
    members, ok = cut("script A targets (K, C) { int x = 1; void loop() { { } } }\n"
                      "metamethodscollection { meta void A(); }")
    assert ok and len(members) == 2


@pytest.mark.parametrize("path", [p for p in SCRIPTS if "examples" in p.parts],
                         ids=lambda p: p.name)
def test_the_analyser_reports_what_a_fresh_analysis_reports(path):
    text = path.read_text(encoding="utf-8")
    analyser = DocumentAnalyser(str(path))
    rng = random.Random(path.name)
    for version in edits(text, rng):
        assert analyser.analyse(version).diagnostics == \
            analyse(str(path), version).diagnostics
    # a declaration removed and put back: the cached members are checked afresh
    for version in (text.replace("meta ", "meta  ", 1), text, text + "\n// end"):
        assert analyser.analyse(version).diagnostics == \
            analyse(str(path), version).diagnostics


def test_only_the_edited_method_is_lowered_again():
    text = (ROOT / "examples" / "Patrol.commonlang").read_text()
    analyser = DocumentAnalyser(str(ROOT / "examples" / "Patrol.commonlang"))
    analyser.analyse(text)
    assert analyser.lowered_methods > 1
    analyser.analyse(text.replace("void loop() {", "void loop() { ", 1))
    pairs = sum(len(sc.targets) for sc in analyser.analyse(text).program.scripts)
    assert analyser.lowered_methods == pairs       # loop, once per target pair


@pytest.mark.parametrize("path", sorted((ROOT / "tests" / "errors").glob("*.commonlang")),
                         ids=lambda p: p.name)
def test_remembered_checks_report_what_a_fresh_check_reports(path):
    """Scripts full of errors, edited: what the checks of unchanged methods gave last
    time, replayed and moved, is what checking them afresh gives."""
    text = path.read_text(encoding="utf-8")
    analyser = DocumentAnalyser(str(path))
    rng = random.Random(path.name)
    for version in list(edits(text, rng)) + ["\n\n" + text, text]:
        assert analyser.analyse(version).diagnostics == \
            analyse(str(path), version).diagnostics


BIG = """script Big targets (ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1) {
    int count = 0;
    int twice(int n) {
        return n * 2;
    }
    void bad() {
        count = "x";
    }
    void loop() {
        count = twice(count) + 1;
        MoveForward(count);
    }
}
metamethodscollection {
    meta void MoveForward(int time);
}
"""


def test_only_the_edited_method_is_checked_again():
    analyser = DocumentAnalyser(str(ROOT / "examples" / "Big.commonlang"))
    analyser.analyse(BIG)
    assert (analyser.memo.checked, analyser.memo.reused) == (3, 0)
    edited = BIG.replace("return n * 2;", "return n * 3;")
    analysis = analyser.analyse(edited)
    assert (analyser.memo.checked, analyser.memo.reused) == (1, 2)
    assert [(d.line, d.message) for d in analysis.diagnostics if d.severity.name == "ERROR"] \
        == [(7, "cannot assign a string to 'count', which is an int")]
    # loop was not checked again, but its call leads to the new `twice`, and its
    # reference to `count` to this version's global
    script = analysis.program.scripts[0]
    twice, loop = script.methods[0], script.methods[2]
    call = loop.body.statements[0].value.left
    assert call.callee is twice and twice.line == 3
    checked = analysis.checked.scripts[0]
    assert loop.body.statements[0].symbol is checked.globals[0]
    # everything one line down: `bad`, which has an error, is checked again
    analysis = analyser.analyse("\n" + edited)
    assert (analyser.memo.checked, analyser.memo.reused) == (1, 2)
    assert [(d.line, d.message) for d in analysis.diagnostics if d.severity.name == "ERROR"] \
        == [(8, "cannot assign a string to 'count', which is an int")]
    # a parameter renamed is no new signature: `twice` is checked again (and `bad`,
    # moved back up); a parameter's type changed is, and every method is
    analyser.analyse(edited.replace("int twice(int n)", "int twice(int m)")
                     .replace("n * 3", "m * 3"))
    assert (analyser.memo.checked, analyser.memo.reused) == (2, 1)
    analyser.analyse(edited.replace("int twice(int n)", "int twice(boolean n)"))
    assert (analyser.memo.checked, analyser.memo.reused) == (3, 0)


def test_bidirectional_controls_warn_in_text_order_as_a_whole_parse_does():
    # in two members, between them and in the collection: each piece of the cut
    # warns of its own, a whole parse of all of them first
    text = ("script T targets (K, C) {\n    int a = 1; // \u202e\n"
            "    /* \u2066 */\n    void loop() {\n        Log(\"\u202e\" + 1 / 0);\n    }\n}\n"
            "metamethodscollection {\n    meta void Log(string text); // \u200f\n}\n")
    incremental = IncrementalParser()
    expected = outcome(parse, "T.commonlang", text)
    assert len(expected[1]) == 4
    assert outcome(incremental.parse, "T.commonlang", text) == expected
    assert incremental.reparsed == 2
