"""frontend/lexicon.py, the one lexical definition of CommonLang: what it reads from
grammar/commonlang.tx is what textX parses with, its scanners cut any text into
pieces that make the text again, and no other module of colc spells comments or
strings for itself."""

from __future__ import annotations

import ast
import random
import re

import pytest
from colc_testing import ROOT

from commonlang.editor.vocabulary import grammar_terminals
from commonlang.frontend import lexicon, parser
from commonlang.frontend.characters import describe

PACKAGE = ROOT / "commonlang"


@pytest.fixture(scope="module")
def metamodel():
    return parser.metamodel()


def _regex(metamodel, rule):
    return metamodel[rule]._tx_peg_rule.to_match


def test_the_terminals_read_from_the_grammar_text_are_the_metamodels(metamodel):
    for rule in ("Comment", "Name", "BinarySymbol", "AssignmentOperator", "IncrementOperator"):
        assert lexicon.grammar_rules((ROOT / "grammar" / "commonlang.tx").read_text())[rule] \
            == _regex(metamodel, rule)
    (literal,) = [text for rule, text, regex in grammar_terminals(metamodel)
                  if rule == "Literal" and regex]
    assert lexicon.alternatives(literal) == ["[0-9]+", "(true|false)\\b",
                                             '"(\\\\.|[^"\\\\\\n])*"', "'(\\\\.|[^'\\\\\\n])*'"]
    assert lexicon.INTEGER == "[0-9]+" and lexicon.BOOLEANS == ("true", "false")
    assert set(lexicon.STRINGS) == {'"', "'"}


def test_textx_skips_exactly_the_lexicons_whitespace(metamodel):
    assert sorted(metamodel._parser_blueprint.ws) == sorted(lexicon.WHITESPACE)


def test_the_reserved_words_are_those_the_name_rule_refuses(metamodel):
    name = re.compile(_regex(metamodel, "Name"))
    for word in lexicon.RESERVED:
        assert not name.fullmatch(word)
    assert name.fullmatch("integer") and name.fullmatch("EV3_1")
    assert lexicon.WORD == "[A-Za-z_][A-Za-z0-9_]*"


def test_the_symbols_are_every_operator_and_punctuation_the_grammar_matches(metamodel):
    words = re.compile(lexicon.WORD + r"\Z")
    strings = {text for _, text, regex in grammar_terminals(metamodel)
               if not regex and not words.match(text)}
    assert strings <= set(lexicon.SYMBOLS)
    binary = re.compile(_regex(metamodel, "BinarySymbol"))
    assignment = re.compile(_regex(metamodel, "AssignmentOperator"))
    increment = re.compile(_regex(metamodel, "IncrementOperator"))
    for symbol in lexicon.SYMBOLS:
        assert symbol in strings or binary.fullmatch(symbol) or assignment.fullmatch(symbol) \
            or increment.fullmatch(symbol), symbol
    # longest first: '!&&' is one token, not '!' and '&&'
    assert [kind for kind, *_ in lexicon.scan("a!&&b")] == ["word", "symbol", "word"]


def test_the_comment_markers_come_from_the_comment_rule():
    assert lexicon.LINE_COMMENT == "//" and lexicon.BLOCK_COMMENT == ("/*", "*/")
    # other markers are read as they are written
    assert lexicon._comments(r"#[^\n]*|\(\*[\s\S]*?\*\)") == ("#", ("(*", "*)"))
    with pytest.raises(lexicon.GrammarChanged):
        lexicon._comments(r"\/\/[^\n]*")                     # no block comment
    with pytest.raises(lexicon.GrammarChanged):
        lexicon._comments(r"\/\/[^\n]*|\/\*[\s\S]*\*\/")     # greedy: no longer ends at */
    with pytest.raises(lexicon.GrammarChanged):
        lexicon._names("[A-Za-z_][A-Za-z0-9_]*")


def test_a_grammar_of_another_shape_is_refused_with_the_rule_named():
    with pytest.raises(lexicon.GrammarChanged, match="Literal"):
        lexicon._literals(r"[0-9]+")


@pytest.mark.parametrize("text, kinds", [
    ('"a // b"', ["string"]),
    ('"a /* b */"', ["string"]),
    ("'it\\'s'", ["string"]),
    ('"say \\"hi\\" // not a comment"', ["string"]),
    ("// it's \"quoted\"", ["comment"]),
    ("/* 'a */ x", ["comment", "space", "word"]),
    ('"abc\\\nx', ["open_string", "space", "word"]),     # a backslash ends no line
    ("/* never closed\n 'x' ", ["open_comment"]),
    ("/*/ x", ["open_comment"]),
    ("12abc", ["number", "word"]),
    ("a\u00a0b", ["word", "other", "word"]),
])
def test_tricky_texts_are_cut_as_the_grammar_reads_them(text, kinds):
    assert [kind for kind, *_ in lexicon.scan(text)] == kinds


def test_the_pieces_of_any_text_make_the_text_again():
    rng = random.Random(25)
    alphabet = list("ab1 \t\n\r\"'\\/*{}();,=!&|+-<>%") + ["\u00a0", "\x0c", "\u202e", "é"]
    for _ in range(500):
        text = "".join(rng.choice(alphabet) for _ in range(rng.randrange(40)))
        pieces = list(lexicon.scan(text))
        assert "".join(piece for _, piece, _ in pieces) == text
        assert all(text.startswith(piece, offset) for _, piece, offset in pieces)
        blanked = lexicon.without_noise(text)
        assert len(blanked) == len(text) and blanked.count("\n") == text.count("\n")


def test_characters_are_named_by_code_point_and_unicode_name():
    assert describe("\u00a0") == "U+00A0 NO-BREAK SPACE"
    assert describe("\x0c") == "U+000C FORM FEED"
    assert describe("\x0b") == "U+000B LINE TABULATION"
    assert describe("\x7f") == "U+007F DELETE"
    assert describe("\u202e") == "U+202E RIGHT-TO-LEFT OVERRIDE"
    assert describe("@") == "'@' (U+0040 COMMERCIAL AT)"


# Modules that scan other languages than CommonLang, each with its own comments and
# strings: the native code of robot files, a C header, the simulator's trace lines.
_OTHER_LANGUAGES = {
    "backends/cpp/backend.py": "C++ native code of robot files",
    "backends/python/backend.py": "Python native code of robot files",
    "robots/migration/secrets.py": "native code of the original robot files",
    "platforms/arduino/simavr/pin_map.py": "the Arduino core's pins_arduino.h",
    "platform/trace.py": "the argument values of a trace line (docs/simulator.md)",
}
# how a regular expression spells a comment or a string literal
_SPELLINGS = (r"//[^\n]*", r"/\*", r"\*/", r'"(?:\\.', r"'(?:\\.", r'[^"\\', r"[^'\\")


def _docstrings(tree):
    """The docstrings of a module (they may show comments in examples)."""
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            first = node.body[0] if node.body else None
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                yield first.value


def spelling_comments_or_strings(source: str) -> list:
    """(line, text) of every string literal of a module, docstrings aside, that
    spells a comment or a string literal as a regular expression does."""
    tree = ast.parse(source)
    docs = {id(node) for node in _docstrings(tree)}
    return [(node.lineno, node.value) for node in ast.walk(tree)
            if isinstance(node, ast.Constant) and isinstance(node.value, str)
            and id(node) not in docs and any(s in node.value for s in _SPELLINGS)]


def test_no_other_module_spells_comments_or_strings_for_itself():
    assert all((PACKAGE / path).is_file() for path in _OTHER_LANGUAGES)   # none moved away
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE).as_posix()
        if relative == "frontend/lexicon.py" or relative in _OTHER_LANGUAGES:
            continue
        found += [f"{relative}:{line}: {text[:60]!r}"
                  for line, text in spelling_comments_or_strings(path.read_text("utf-8"))]
    assert not found, "\n".join(["scan with commonlang/frontend/lexicon.py instead:"] + found)


def test_the_spelling_check_finds_what_the_modules_it_replaced_had():
    # incremental.py's cutter and call_context.py's, before the lexicon
    before = r'''
_TOKENS = re.compile(r"//[^\n]*|/\*.*?\*/|/\*|\"(?:\\.|[^\"\\\n])*\"|[{};]", re.S)
_NOISE = re.compile(r'//[^\n]*|/\*.*?(?:\*/|\Z)', re.S)
'''
    assert [line for line, _ in spelling_comments_or_strings(before)] == [2, 3]
    assert spelling_comments_or_strings('"""A docstring may say //[^\\n]*."""\n') == []
