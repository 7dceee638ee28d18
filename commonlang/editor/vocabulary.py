"""The words and symbols of CommonLang, read from the parser the compiler uses.

The TextMate grammar and the language server's keyword completion are built from
this, never from a list of their own, so they cannot drift from the parser:

- reserved words are the words the grammar's `Name` rule refuses (read from the
  textX metamodel built from grammar/commonlang.tx);
- types are the string matches of the grammar's type rules;
- keywords are the reserved words that are neither types nor literal values;
- the expression operators and their classes come from commonlang/frontend/expressions.py,
  the table the parser applies.

What the grammar cannot say by itself (the spellings of the assignment and
increment operators, which it matches with a regular expression) is written once in
frontend/lexicon.py, from docs/language.md, and the tests check it against the parser.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from typing import TYPE_CHECKING

from commonlang.frontend import expressions, lexicon
from commonlang.frontend.lexicon import ASSIGNMENT_OPERATORS, INCREMENT_OPERATORS

if TYPE_CHECKING:
    from textx.metamodel import TextXMetaModel

# Rules of grammar/commonlang.tx whose string matches are types, not keywords.
TYPE_RULES = ("ReturnType", "VariableType")
VARIABLE_TYPE_RULE = "VariableType"
NAME_RULE = "Name"
# the reserved words that are values: the grammar's Literal rule has them
LITERAL_WORDS = lexicon.BOOLEANS

_WORD = re.compile(lexicon.WORD + r"\Z")
_WORDS_IN = re.compile(lexicon.WORD)


@dataclass(frozen=True)
class Vocabulary:
    """Everything an editor needs to know about CommonLang's lexical surface."""

    keywords: tuple[str, ...]        # in grammar order: 'script', 'targets', ...
    types: tuple[str, ...]           # 'void', 'int', 'boolean', 'string'
    variable_types: tuple[str, ...]  # the types a variable or parameter may have
    booleans: tuple[str, ...]        # 'true', 'false'
    operators: dict[str, str]        # spelling -> class: logical, comparison, ...
    name_pattern: str        # the grammar's regular expression for names
    integer_pattern: str     # decimal integer literals
    # words the grammar matches that the Name rule still accepts: they start a form
    # only where no name could stand (goals and tasks: world, achieve, observe)
    contextual: tuple[str, ...] = ()

    @property
    def reserved(self) -> tuple:
        """Words that can never be a name."""
        return self.keywords + self.types + self.booleans


def _terminals(expression, rule, seen, out) -> None:
    if id(expression) in seen:
        return
    seen.add(id(expression))
    name = getattr(expression, "rule_name", "")
    # textX names its helper expressions '__asgn_...'; they belong to the rule above
    if name and not name.startswith("__"):
        rule = name
    children = getattr(expression, "nodes", None)
    to_match = getattr(expression, "to_match", None)
    if to_match is not None and not children:
        out.append((rule, to_match, type(expression).__name__ == "RegExMatch"))
    for child in children or ():
        _terminals(child, rule, seen, out)


def grammar_terminals(metamodel: TextXMetaModel | None = None) -> list[tuple[str, str, bool]]:
    """Every terminal of the CommonLang grammar as (rule name, text, is_regex).

    A keyword shows up as a regular expression whose text is the word itself: the
    metamodel is built with autokwd, which matches keywords with a word boundary.
    """
    if metamodel is None:
        from commonlang.frontend.parser import metamodel as build

        metamodel = build()
    out: list[tuple[str, str, bool]] = []
    _terminals(metamodel.rootcls._tx_peg_rule, "", set(), out)
    return out


def _unique(items):
    return tuple(dict.fromkeys(items))


def _operator_class(symbol) -> str:
    if symbol in expressions.LOGICAL or symbol == "!":
        return "logical"
    if symbol in expressions.EQUALITY or symbol in expressions.RELATIONAL:
        return "comparison"
    if symbol in expressions.ARITHMETIC:
        return "arithmetic"
    return "other"


def _operators():
    operators = {}
    for symbol in (*expressions.BINARY_PRECEDENCE, *expressions.UNARY_OPERATORS):
        operators.setdefault(symbol, _operator_class(symbol))
    for symbol in ASSIGNMENT_OPERATORS:
        operators.setdefault(symbol, "assignment")
    for symbol in INCREMENT_OPERATORS:
        operators.setdefault(symbol, "increment")
    return operators


@cache
def vocabulary() -> Vocabulary:
    """The vocabulary of the grammar the compiler parses with (computed once)."""
    from commonlang.frontend.parser import metamodel

    mm = metamodel()
    terminals = grammar_terminals(mm)
    name_pattern = mm[NAME_RULE]._tx_peg_rule.to_match
    name = re.compile(name_pattern)
    # every word written anywhere in the grammar; the reserved ones are those the
    # Name rule refuses (its negative lookahead lists them)
    candidates = _unique(word for _, text, _ in terminals for word in _WORDS_IN.findall(text))
    reserved = [w for w in candidates if not name.fullmatch(w)]
    word_matches = [(rule, text) for rule, text, _ in terminals if _WORD.match(text)]
    types = _unique(text for rule, text in word_matches if rule in TYPE_RULES)
    variable_types = _unique(text for rule, text in word_matches if rule == VARIABLE_TYPE_RULE)
    booleans = tuple(w for w in LITERAL_WORDS if w in reserved)
    if not types or booleans != LITERAL_WORDS:
        raise RuntimeError("grammar/commonlang.tx no longer has the types (rules "
                           f"{', '.join(TYPE_RULES)}) or reserved literals "
                           f"({', '.join(LITERAL_WORDS)}) the editor support expects")
    # grammar order first (the order a reader meets them), then any reserved word
    # that only the Name rule mentions
    ordered = _unique([text for _, text in word_matches] + reserved)
    keywords = tuple(w for w in ordered
                     if w in reserved and w not in types and w not in booleans)
    contextual = _unique(text for _, text in word_matches if name.fullmatch(text))
    return Vocabulary(keywords, types, variable_types, booleans, _operators(),
                      name_pattern, lexicon.INTEGER, contextual)
