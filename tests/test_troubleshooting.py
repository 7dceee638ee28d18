"""docs/troubleshooting.md is indexed by the exact messages colc prints: each heading
is a message, `<...>` where it varies, and each must be found in colc's code: its words
between the fields in one module's string literals (an f-string's fields never
match the page's words, so a reworded message or a renamed option fails here until
the page follows)."""

from __future__ import annotations

import ast
import re

import pytest
from colc_testing import ROOT

PAGE = ROOT / "docs" / "troubleshooting.md"
HEADING = re.compile(r"^### `(.+)`$", re.MULTILINE)
FIELD = "\x00"          # an f-string's {field} in the code's text
SEPARATOR = "\x01"      # between two string literals


def messages():
    return HEADING.findall(PAGE.read_text(encoding="utf-8"))


def _literal_text(node) -> str:
    if isinstance(node, ast.Constant):
        return node.value
    return "".join(part.value if isinstance(part, ast.Constant) else FIELD
                   for part in node.values)


def _code_texts():
    """{module: every string literal of it, SEPARATOR between them}."""
    texts = {}
    for path in sorted((ROOT / "commonlang").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        inner = {id(v) for node in ast.walk(tree) if isinstance(node, ast.JoinedStr)
                 for v in node.values}
        literals = [_literal_text(node) for node in ast.walk(tree)
                    if (isinstance(node, ast.JoinedStr) or
                        (isinstance(node, ast.Constant) and isinstance(node.value, str)))
                    and id(node) not in inner]
        texts[path.relative_to(ROOT).as_posix()] = SEPARATOR.join(literals)
    return texts


CODE = _code_texts()


def _fragments(message: str) -> list:
    """The message's literal words, between its `<...>` fields."""
    return [part for part in re.split(r"<[^<>]+>", message) if part.strip()]


def _says(text: str, message: str) -> bool:
    """Whether a module's literals hold every literal fragment of the message. (In
    any order: a message may be built from pieces defined apart, like a hint.)"""
    return all(fragment in text for fragment in _fragments(message))


def test_the_page_names_the_messages_a_newcomer_meets():
    named = messages()
    assert len(named) >= 30
    for expected in ("cannot open serial port <port>",
                     "<host> refused the login of user '<user>'",
                     "'<number>' is a decimal number: CommonLang has no decimal literals",
                     "the Arduino AVR core is not installed"):
        assert expected in named


@pytest.mark.parametrize("message", messages())
def test_every_message_it_names_is_printed_by_colc(message):
    where = [module for module, text in CODE.items() if _says(text, message)]
    assert where, f"no module of colc says {message!r}: reword the page"


def test_a_reworded_message_is_caught():
    assert not any(_says(t, "cannot open the serial port <port>") for t in CODE.values())
    # a field of the code is never matched by the page's literal words
    assert not any(_says(t, "--http-port 8765: cannot listen there") for t in CODE.values())
    assert any(_says(t, "--http-port <n>: cannot listen there") for t in CODE.values())
