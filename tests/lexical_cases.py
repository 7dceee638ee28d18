"""Texts where a scanner that spells comments and strings its own way goes wrong, and
what the one lexical definition (commonlang/frontend/lexicon.py) says of each
character: the formatter, the incremental parser, the editor's outline and
completion, the studio and the TextMate grammar are each checked against it."""

from __future__ import annotations

from commonlang.frontend import lexicon

TRICKY = {
    "slashes_in_string": 'Log("http://example.org"); x = 1;',
    "opener_in_string": 'Log("/* no comment"); y = 2; // */',
    "escaped_quote": 'Log("say \\"hi\\" // still text"); z = 3;',
    "single_quotes": "Log('it\\'s \"/*\" here'); w = 4;",
    "quote_in_line_comment": "x = 1; // it's \"quoted\"\ny = 2;",
    "quote_in_block_comment": "/* don't \"stop\n here */ x = 1;",
    "escaped_backslash": 's = "\\\\" + \'\\\\\'; // "',
    "backslash_at_line_end": 'Log("abc\\\nx = 1;',
    "division_then_comment": "x = a / b; /* c */ y = a /b;",
    "slash_star_slash": "x = 1; /*/ still a comment */ y = 2;",
    "braces_in_noise": 'Log("{"); /* } */ Log(\'}\'); // {',
    "unclosed_comment": "x = 1; /* never\nclosed 'x' \"y\"",
}


def classes(text: str) -> str:
    """One mark per character: 'c' in a comment, 's' in a string literal (closed or
    not), '.' elsewhere."""
    marks = []
    for kind, piece, _ in lexicon.scan(text):
        mark = "c" if "comment" in kind else "s" if "string" in kind else "."
        marks.append(mark * len(piece))
    return "".join(marks)
