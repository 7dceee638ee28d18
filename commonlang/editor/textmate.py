"""The TextMate grammar of CommonLang (VS Code, Sublime, GitHub's highlighter...).

Built as a dict from the compiler's vocabulary (vocabulary.py: the string matches of
grammar/commonlang.tx and the operator table of expressions.py) and written with
json.dumps, so highlighting knows exactly the words the parser knows. The regular
expressions are Oniguruma, the engine VS Code uses; names are matched with the
grammar's own Name pattern, so a reserved word is never highlighted as a call.
"""

from __future__ import annotations

import json
import re

from commonlang.editor.vocabulary import vocabulary
from commonlang.frontend import lexicon

SCOPE_NAME = "source.commonlang"
FILE_EXTENSION = "commonlang"
# the scope name of a string in each of the lexicon's quotes (they mean the same)
QUOTE_STYLES = {'"': "double", "'": "single"}
# Words the structure patterns below are written around; the generator refuses a
# grammar that lost one of them rather than silently highlighting wrongly.
STRUCTURE_WORDS = ("script", "targets", "meta")

_SUFFIX = ".commonlang"
OPERATOR_SCOPES = {
    "logical": "keyword.operator.logical" + _SUFFIX,
    "comparison": "keyword.operator.comparison" + _SUFFIX,
    "arithmetic": "keyword.operator.arithmetic" + _SUFFIX,
    "assignment": "keyword.operator.assignment" + _SUFFIX,
    "increment": "keyword.operator.increment" + _SUFFIX,
    "other": "keyword.operator" + _SUFFIX,
}


def _sequence(*parts):
    """Join regex parts; a (regex, scope) part becomes a capture with that scope.

    Returns (regex, captures). Capture numbers are counted with Python's `re`, so
    groups inside a part (the grammar's Name pattern has one) are accounted for.
    """
    regex, captures, group = "", {}, 1
    for part in parts:
        if isinstance(part, tuple):
            text, scope = part
            regex += f"({text})"
            captures[str(group)] = {"name": scope}
            group += 1 + re.compile(text).groups
        else:
            regex += part
            group += re.compile(part).groups
    return regex, captures


def _match(name=None, *parts):
    regex, captures = _sequence(*parts)
    rule = {"match": regex}
    if name:
        rule["name"] = name
    if captures:
        rule["captures"] = captures
    return rule


def _words(words):
    return r"\b(?:" + "|".join(re.escape(w) for w in words) + r")\b"


def _operator_rules(operators):
    """Longest spellings first: at one position the first rule that matches wins, so
    '!&&' must be tried before '!', '+=' and '++' before '+'."""
    rules = []
    for length in sorted({len(op) for op in operators}, reverse=True):
        by_class = {}
        for op, cls in operators.items():
            if len(op) == length:
                by_class.setdefault(cls, []).append(op)
        for cls in sorted(by_class):
            spellings = sorted(by_class[cls])
            rules.append({"match": "|".join(re.escape(op) for op in spellings),
                          "name": OPERATOR_SCOPES[cls]})
    return rules


_CLASS_ESCAPES = {"\t": r"\t", "\n": r"\n", "\r": r"\r"}
# what has a meaning inside an Oniguruma class ('&&' intersects two classes)
_CLASS_SPECIALS = "\\^-[]&"


def _class(chars) -> str:
    """An Oniguruma character class body for `chars`, runs of letters and digits
    as ranges (a-z)."""
    codes = sorted(map(ord, chars))
    out, i = [], 0
    while i < len(codes):
        j = i
        while j + 1 < len(codes) and codes[j + 1] == codes[j] + 1 and chr(codes[j]).isalnum() \
                and chr(codes[j + 1]).isalnum():
            j += 1
        first, last = chr(codes[i]), chr(codes[j])
        if j - i >= 2:
            out.append(f"{first}-{last}")
        else:
            out.extend(_CLASS_ESCAPES.get(c, "\\" + c if c in _CLASS_SPECIALS else c)
                       for c in map(chr, codes[i:j + 1]))
        i = j + 1
    return "".join(out)


def _unexpected():
    """What colc reports as an unexpected character (frontend/characters.py): one no
    token starts with, and one that starts only longer symbols standing alone
    ('&' but not '&&')."""
    alone = []
    for ch in sorted(lexicon.FIRST_CHARACTERS):
        if lexicon.SCANNER.fullmatch(ch).lastgroup == "other":
            rests = [symbol[1:] for symbol in lexicon.SYMBOLS if symbol.startswith(ch)]
            alone.append(re.escape(ch) + "(?!" + "|".join(map(re.escape, rests)) + ")")
    return {"match": "|".join([f"[^{_class(lexicon.FIRST_CHARACTERS)}]", *alone]),
            "name": "invalid.illegal.character" + _SUFFIX}


def grammar() -> dict:
    """The TextMate grammar as a dict (see `grammar_json` for the file text)."""
    v = vocabulary()
    missing = [w for w in STRUCTURE_WORDS if w not in v.keywords]
    if missing:
        raise RuntimeError(f"grammar/commonlang.tx no longer has the keyword(s) "
                           f"{', '.join(missing)} the TextMate grammar is built around")
    name = r"\b" + v.name_pattern + r"\b"
    types = _words(v.types)
    escapes = "".join(re.escape(e) for e in lexicon.ESCAPES)
    unicode_escape = f"{lexicon.UNICODE_ESCAPE}[0-9A-Fa-f]{{{lexicon.UNICODE_DIGITS}}}"
    opener, closer = (re.escape(marker) for marker in lexicon.BLOCK_COMMENT)
    repository = {
        "comments": {"patterns": [
            _match("comment.line.double-slash" + _SUFFIX,
                   (re.escape(lexicon.LINE_COMMENT), "punctuation.definition.comment" + _SUFFIX),
                   ".*$"),
            {"name": "comment.block" + _SUFFIX,
             "begin": opener, "end": closer,
             "beginCaptures": {"0": {"name": "punctuation.definition.comment.begin" + _SUFFIX}},
             "endCaptures": {"0": {"name": "punctuation.definition.comment.end" + _SUFFIX}}},
        ]},
        "strings": {"patterns": [{
            "name": f"string.quoted.{QUOTE_STYLES[quote]}" + _SUFFIX,
            # a string cannot span lines (the grammar excludes \n): end at the line end
            "begin": quote, "end": f"{quote}|$",
            "beginCaptures": {"0": {"name": "punctuation.definition.string.begin" + _SUFFIX}},
            "endCaptures": {"0": {"name": "punctuation.definition.string.end" + _SUFFIX}},
            "patterns": [
                {"match": rf"\\(?:[{escapes}]|{unicode_escape})",
                 "name": "constant.character.escape" + _SUFFIX},
                {"match": r"\\.", "name": "invalid.illegal.unknown-escape" + _SUFFIX},
            ],
        } for quote in lexicon.QUOTES]},
        "script-header": {"patterns": [{
            "name": "meta.script.header" + _SUFFIX,
            "begin": r"\bscript\b",
            "beginCaptures": {"0": {"name": "keyword.control" + _SUFFIX}},
            # the header ends where the body starts; any brace or ';' also ends it
            # so a half-typed header never swallows the rest of the file
            "end": r"(?=[{};])",
            "patterns": [
                {"include": "#comments"},
                {"match": r"\btargets\b", "name": "keyword.control" + _SUFFIX},
                # a target pair may be split over lines and hold comments: begin/end
                # rules (which span lines), the kind's rule running to the ')' so
                # that the one name after it is the configuration
                {"name": "meta.target-pair" + _SUFFIX,
                 "begin": r"\(", "end": r"\)",
                 "beginCaptures": {"0": {"name": "punctuation.section.parens.begin" + _SUFFIX}},
                 "endCaptures": {"0": {"name": "punctuation.section.parens.end" + _SUFFIX}},
                 "patterns": [
                     {"include": "#comments"},
                     {"begin": name, "end": r"(?=\))",
                      "beginCaptures": {"0": {"name": "entity.name.type.robot-kind" + _SUFFIX}},
                      "patterns": [
                          {"include": "#comments"},
                          {"match": ",", "name": "punctuation.separator.comma" + _SUFFIX},
                          {"match": name,
                           "name": "entity.name.type.robot-configuration" + _SUFFIX},
                      ]},
                 ]},
                {"include": "#punctuation"},
                # what is left in a header is the script's name
                _match("entity.name.type.script" + _SUFFIX, name),
            ],
        }]},
        "declarations": {"patterns": [
            _match("meta.metamethod.declaration" + _SUFFIX,
                   (r"\bmeta\b", "keyword.control" + _SUFFIX), r"\s+",
                   (types, "storage.type" + _SUFFIX), r"\s+",
                   (name, "entity.name.function.metamethod" + _SUFFIX)),
            _match("meta.method.declaration" + _SUFFIX,
                   (types, "storage.type" + _SUFFIX), r"\s+",
                   (name, "entity.name.function" + _SUFFIX), r"(?=\s*\()"),
        ]},
        "keywords": {"match": _words(v.keywords), "name": "keyword.control" + _SUFFIX},
        # the words of goals and tasks are keywords only where they start their form
        # (a name may be spelt like them anywhere else)
        "goal-words": {"patterns": [
            {"match": r"\bworld\b(?=\s*\{)", "name": "keyword.control" + _SUFFIX},
            # (`goals from "TOPIC";` is not marked yet: a new rule means a new
            # shipped package, tools/build_vsix.py)
            {"match": _words(tuple(w for w in v.contextual
                                   if w not in ("world", "goals", "from"))) +
             r"(?=\s*!?\s*[A-Za-z_])", "name": "keyword.control" + _SUFFIX},
        ]} if v.contextual else {"patterns": []},
        "types": {"match": types, "name": "storage.type" + _SUFFIX},
        "booleans": {"match": _words(v.booleans),
                     "name": "constant.language.boolean" + _SUFFIX},
        "calls": {"patterns": [
            # naming rule (docs/language.md#naming-rule): in a body only a metamethod is
            # capitalised,
            # so it is one with its '(' on the next line too (a line is all a
            # TextMate rule sees; the language server's semantic tokens tell a user
            # method's call from a variable in that case)
            _match(None, ("(?=[A-Z])" + name, "support.function.metamethod" + _SUFFIX)),
            _match(None, (name, "entity.name.function.call" + _SUFFIX), r"(?=\s*\()"),
        ]},
        "numbers": {"patterns": [
            # what looks like a number but is none: 12abc, 0x1F, 3.14 (ints only)
            {"match": r"\b[0-9]+(?:\.[0-9]*|[A-Za-z_][A-Za-z0-9_]*)",
             "name": "invalid.illegal.number" + _SUFFIX},
            {"match": rf"\b{v.integer_pattern}\b", "name": "constant.numeric" + _SUFFIX},
        ]},
        "operators": {"patterns": _operator_rules(v.operators)},
        "punctuation": {"patterns": [
            {"match": ";", "name": "punctuation.terminator.statement" + _SUFFIX},
            {"match": ",", "name": "punctuation.separator.comma" + _SUFFIX},
            {"match": r"\{", "name": "punctuation.section.block.begin" + _SUFFIX},
            {"match": r"\}", "name": "punctuation.section.block.end" + _SUFFIX},
            {"match": r"\(", "name": "punctuation.section.parens.begin" + _SUFFIX},
            {"match": r"\)", "name": "punctuation.section.parens.end" + _SUFFIX},
        ]},
        "identifiers": {"match": name, "name": "variable.other" + _SUFFIX},
        "unexpected": _unexpected(),
    }
    order = ["comments", "strings", "script-header", "declarations", "keywords",
             "goal-words", "types",
             "booleans", "calls", "numbers", "operators", "punctuation", "identifiers",
             "unexpected"]
    return {
        "information_for_contributors": [
            ("Generated by `colc editor textmate` from grammar/commonlang.tx and "
             "commonlang/frontend/expressions.py; do not edit by hand.")],
        "name": "CommonLang",
        "scopeName": SCOPE_NAME,
        "fileTypes": [FILE_EXTENSION],
        "patterns": [{"include": f"#{key}"} for key in order],
        "repository": repository,
    }


def grammar_json() -> str:
    """The text of commonlang.tmLanguage.json."""
    return json.dumps(grammar(), indent=2, ensure_ascii=False) + "\n"
