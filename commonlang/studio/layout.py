"""Where the text's comments and blank lines are: what the syntax tree leaves out
and the block editor must keep.

The text is cut into the lexicon's tokens with positions (comments and string
literals whole, so a `//` inside a string is no comment and a brace inside one does
not count). A comment is *trailing* when code comes before it on its line, like the
formatter's end-of-line comments; otherwise it stands on a line of its own. A token
has a blank line before it when two or more line breaks separate it from the token
before (the formatter keeps one blank line there).
"""

from __future__ import annotations

from dataclasses import dataclass

from commonlang.frontend import lexicon

# the lexicon's token kinds as the block editor tells them apart; an unclosed
# comment or string (the text may be half typed) is still a comment or a string
_KINDS = {"comment": "comment", "open_comment": "comment", "string": "string",
          "open_string": "string", "word": "word", "number": "word", "space": "space",
          "symbol": "other", "other": "other"}


@dataclass(frozen=True)
class Token:
    kind: str               # 'comment', 'string', 'word' or 'other' (an operator, a brace...)
    text: str
    line: int               # 1-based, like the syntax tree's positions
    col: int
    end_line: int
    end_col: int            # the column of its last character
    blank_before: bool      # a blank line separates it from the token before
    code_before: bool       # another token ends earlier on its first line

    @property
    def trailing(self) -> bool:
        return self.kind == "comment" and self.code_before

    @property
    def start(self) -> tuple[int, int]:
        return (self.line, self.col)


def tokens(text: str) -> list[Token]:
    """Every token of a text, in order, with positions."""
    out: list[Token] = []
    line, col = 1, 1
    newlines = 0
    last_code_line = 0          # the line the previous token ended on
    for kind, piece, _ in lexicon.scan(text):
        kind = _KINDS[kind]
        breaks = piece.count("\n")
        if breaks:
            end_line, end_col = line + breaks, len(piece) - piece.rfind("\n") - 1
        else:
            end_line, end_col = line, col + len(piece) - 1
        if kind == "space":
            newlines += breaks
        else:
            out.append(Token(kind, piece, line, col, end_line, end_col,
                             blank_before=bool(out) and newlines > 1,
                             code_before=bool(out) and last_code_line == line))
            newlines = 0
            last_code_line = end_line
        line, col = end_line, end_col + 1
    return out


def closing_brace(toks: list[Token], start: tuple[int, int]) -> Token | None:
    """The token that closes the first `{` at or after position `start`, or None."""
    depth = 0
    for token in toks:
        if token.start < start or token.kind != "other":
            continue
        if token.text == "{":
            depth += 1
        elif token.text == "}" and depth:
            depth -= 1
            if depth == 0:
                return token
    return None
