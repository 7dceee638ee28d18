"""The hand-written parser (commonlang/frontend/fast_parser.py) and the textX grammar
(grammar/commonlang.tx, the definition of the language) accept the same programs
and build the same syntax trees.

Compared on every .commonlang file of the repository (examples, golden inputs, the
error corpus, the same-behaviour scripts, fixtures), on generated programs (the
compiler benchmark's), and on seeded mutations of all of them (tokens dropped,
doubled, swapped, replaced), where most inputs are wrong in some way: for each,
either both accept and the trees are equal, position for position, or the fast
parser gives up and textX reports the error.
"""

from __future__ import annotations

import dataclasses
import random
import sys

import pytest
from colc_testing import ROOT

from commonlang.diagnostics import CompileError, Reporter
from commonlang.frontend import parser
from commonlang.frontend.fast_parser import NotAccepted, parse_fast, tokens
from commonlang.frontend.source import SourceFile

sys.path.insert(0, str(ROOT / "bench"))
from bench_compiler import script as generated_script  # noqa: E402

CORPUS = sorted(p for p in ROOT.rglob("*.commonlang")
                if ".git" not in p.parts and "build" not in p.parts)
MUTATIONS_PER_FILE = 40
SEED = 20261216


def textx_tree(source):
    """(tree, diagnostics) through textX, or (None, None) when it rejects the text."""
    reporter = Reporter()
    try:
        tree, _ = parser._parse_textx(source, reporter)
    except CompileError:
        return None, None
    return tree, reporter.diagnostics


def fast_tree(source):
    reporter = Reporter()
    try:
        return parse_fast(source, parser._TreeBuilder(source, reporter)), reporter.diagnostics
    except NotAccepted:
        return None, None


def same_tree(a, b, path="program"):
    """None when two syntax trees are equal field by field (the nodes compare by
    identity, as the checker keys dictionaries on them), else where they differ."""
    if type(a) is not type(b):
        return f"{path}: {type(a).__name__} != {type(b).__name__}"
    if dataclasses.is_dataclass(a):
        for field in dataclasses.fields(a):
            found = same_tree(getattr(a, field.name), getattr(b, field.name),
                              f"{path}.{field.name}")
            if found:
                return found
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path}: {len(a)} != {len(b)} items"
        for index, (x, y) in enumerate(zip(a, b)):
            found = same_tree(x, y, f"{path}[{index}]")
            if found:
                return found
        return None
    return None if a == b else f"{path}: {a!r} != {b!r}"


def agree(source):
    """Both reject, or both accept with equal trees and literal diagnostics."""
    slow, slow_notes = textx_tree(source)
    fast, fast_notes = fast_tree(source)
    if slow is None:
        assert fast is None, f"the fast parser accepts what the grammar rejects:\n{source.text}"
        return False
    assert fast is not None, f"the fast parser rejects what the grammar accepts:\n{source.text}"
    assert same_tree(fast, slow) is None, same_tree(fast, slow)
    assert fast_notes == slow_notes
    return True


def test_the_corpus_is_there():
    assert len(CORPUS) >= 40


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_file_of_the_repository(path):
    agree(SourceFile(str(path), path.read_text(encoding="utf-8")))


def test_generated_programs():
    for lines in (40, 300, 2000):
        assert agree(SourceFile("Generated.commonlang", generated_script(lines)))


def _mutants(text, rng, count):
    """Texts made from `text` by one token-level edit each."""
    try:
        toks = [t for t in tokens(text) if t.kind != "end"]
    except NotAccepted:
        return
    spans = [(t._tx_position, t._tx_position + len(t.text)) for t in toks]
    fillers = ["(", ")", "{", "}", ";", ",", "=", "==", "-", "--", "!", "+", "++", "if",
               "else", "int", "void", "x", "F", "1", '"s"', "true", "/*c*/", "&&", "!&&"]
    for _ in range(count):
        start, end = spans[rng.randrange(len(spans))]
        edit = rng.randrange(4)
        if edit == 0:                          # drop a token
            yield text[:start] + text[end:]
        elif edit == 1:                        # double it
            yield text[:end] + " " + text[start:end] + text[end:]
        elif edit == 2:                        # replace it
            yield text[:start] + rng.choice(fillers) + text[end:]
        else:                                  # glue it to the next one
            yield text[:end] + text[end:].lstrip(" \t")


def test_mutations_of_the_corpus():
    rng = random.Random(SEED)
    accepted = rejected = 0
    for path in CORPUS:
        for text in _mutants(path.read_text(encoding="utf-8"), rng, MUTATIONS_PER_FILE):
            if agree(SourceFile(str(path), text)):
                accepted += 1
            else:
                rejected += 1
    # both outcomes are exercised, many times
    assert accepted > 100 and rejected > 100, (accepted, rejected)


def test_a_rejected_text_is_reported_by_the_grammar():
    source = SourceFile("Bad.commonlang", "script X targets (A, B) {\n    void loop() {\n"
                                          "        MoveForward(100)\n    }\n}\n")
    with pytest.raises(CompileError) as caught:
        parser.parse(source)
    (diagnostic,) = caught.value.diagnostics
    assert (diagnostic.line, diagnostic.col) == (3, 25)
    assert diagnostic.message == "expected ';', found '}'"


def test_the_comparison_sees_one_column_moved():
    text = (ROOT / "examples" / "MyScript.commonlang").read_text()
    source = SourceFile("MyScript.commonlang", text)
    fast, _ = fast_tree(source)
    slow, _ = textx_tree(source)
    assert same_tree(fast, slow) is None
    call = fast.scripts[0].methods[0].body.statements[0]
    call.col += 1
    assert same_tree(fast, slow) == "program.scripts[0].methods[0].body.statements[0].col: 10 != 9"


# ----- characters no token starts with (frontend/characters.py) ------------------------

_CLEAN = (ROOT / "examples" / "MyScript.commonlang").read_text(encoding="utf-8")


def _with(character, before):
    """MyScript with `character` put before the first `before`, and its offset."""
    offset = _CLEAN.index(before)
    return _CLEAN[:offset] + character + _CLEAN[offset:], offset


@pytest.mark.parametrize("character, name", [
    ("\u00a0", "U+00A0 NO-BREAK SPACE"), ("\x0c", "U+000C FORM FEED"),
    ("\x0b", "U+000B LINE TABULATION"), ("\u202e", "U+202E RIGHT-TO-LEFT OVERRIDE"),
    ("\u200b", "U+200B ZERO WIDTH SPACE"), ("@", "'@' (U+0040 COMMERCIAL AT)"),
])
@pytest.mark.parametrize("before", ["targets", "(LegoMindstormsEV3", "{\n        ReadSensors",
                                    "MoveBackward(500)", "metamethodscollection"])
def test_both_parsers_stop_at_an_unexpected_character_and_name_it(character, name, before):
    text, offset = _with(character, before)
    source = SourceFile("Odd.commonlang", text)
    with pytest.raises(NotAccepted) as declined:
        tokens(text)
    assert declined.value.args == (offset,)
    with pytest.raises(CompileError) as caught:
        parser._parse_textx(source, Reporter())
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.message == f"unexpected character {name}"
    assert (diagnostic.line, diagnostic.col) == source.position(offset)
    with pytest.raises(CompileError) as whole:
        parser.parse(source)
    assert whole.value.diagnostics == caught.value.diagnostics


def test_an_unexpected_character_is_reported_before_an_earlier_syntax_error():
    # the fast parser cuts the whole text before it parses, so the textX path must
    # also look at every character first for the two to say the same
    text, _ = _with("\u00a0", "metamethodscollection")
    text = text.replace("ReadSensors();", "ReadSensors()", 1)
    with pytest.raises(CompileError) as caught:
        parser.parse(SourceFile("Odd.commonlang", text))
    assert [d.message for d in caught.value.diagnostics] == \
        ["unexpected character U+00A0 NO-BREAK SPACE"]


def test_a_run_of_one_character_is_one_error_and_every_run_is_reported():
    text = _CLEAN.replace("    ", "\u00a0\u00a0\u00a0\u00a0")
    with pytest.raises(CompileError) as caught:
        parser.parse(SourceFile("Indented.commonlang", text))
    assert [(d.line, d.col, d.length) for d in caught.value.diagnostics] == \
        [(n, 1, len(line) - len(line.lstrip(" "))) for n, line in
         enumerate(_CLEAN.splitlines(), 1) if line.startswith("    ")]
    note = ("only space, tab, carriage return and line feed may stand between tokens: "
            "replace it with a space")
    assert all(d.notes == (note,) for d in caught.value.diagnostics)


def test_in_a_10000_line_file_the_character_is_found_where_it_is():
    text = generated_script(10000)
    lines = text.split("\n")
    target = len(lines) // 2
    lines[target] = lines[target] + "\x0c"
    source = SourceFile("Big.commonlang", "\n".join(lines))
    with pytest.raises(CompileError) as caught:
        parser.parse(source)
    (diagnostic,) = caught.value.diagnostics
    assert (diagnostic.line, diagnostic.col) == (target + 1, len(lines[target]))


@pytest.mark.parametrize("text, strings", [
    ('"user\u202e"', 1), ("'\u2066x\u2069'", 1), ('"\u200f" + "\u061c"', 2)])
def test_bidirectional_controls_in_strings_and_comments_warn_the_same_on_both_paths(text,
                                                                                     strings):
    source = SourceFile("Trojan.commonlang", _CLEAN.replace(
        "ReadSensors();", f"ReadSensors(); /* \u202e */ Log({text}); // \u2067", 1)
        .replace("meta void ReadSensors();", "meta void ReadSensors();\n    "
                 "meta void Log(string s);"))
    assert agree(source)
    _, notes = textx_tree(source)
    assert [d.message.split(" character")[0] for d in notes] == \
        ["comment holds the bidirectional control"] + \
        ["string literal holds the bidirectional control"] * strings + \
        ["comment holds the bidirectional control"]
    assert all(d.severity.value == "warning" and "CVE-2021-42574" in d.notes[0] for d in notes)
