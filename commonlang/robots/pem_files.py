"""PEM files that a build parameter names and the program embeds (<parameter embed=...>).

A board without a file system (the ESP8266) cannot open a CA file at run time, so
colc reads the file when it builds and the program holds its text: BearSSL's
X509List and PrivateKey take exactly that, PEM text. This module reads such a file
and checks that it is what the parameter wants, before anything is written:

- certificates: one or more `CERTIFICATE` blocks (an authority, or a chain);
- private-key: one unencrypted `PRIVATE KEY`, `RSA PRIVATE KEY` or
  `EC PRIVATE KEY` block (BearSSL cannot decrypt a key).

What the program gets is the blocks alone, with `\\n` line ends: text around them
(`openssl x509 -text` puts a dump before the block) is left out. A problem is a
PemProblem with the line and column in the file; for a key the line is never
shown (it would print key material).
"""

from __future__ import annotations

import base64
import binascii
import re
from dataclasses import dataclass

_BEGIN = re.compile(r"-----BEGIN ([A-Z0-9 ]+)-----\s*$")
_END = re.compile(r"-----END ([A-Z0-9 ]+)-----\s*$")
_BASE64 = re.compile(r"[A-Za-z0-9+/=]+$")
_KEY_LABELS = ("PRIVATE KEY", "RSA PRIVATE KEY", "EC PRIVATE KEY")


@dataclass
class PemProblem(Exception):
    """What is wrong with a PEM file, at line and col of it (0: the whole file)."""

    message: str
    line: int = 0
    col: int = 0

    def __str__(self):
        return self.message


def read_pem(path: str, embed: str) -> str:
    """The PEM blocks of the file at path, checked for `embed` (certificates or
    private-key). OSError when it cannot be read, PemProblem when it is not PEM of
    that kind."""
    with open(path, "rb") as handle:
        data = handle.read()
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise PemProblem("it is not a PEM file (it holds bytes that are not text: a DER "
                         "file? 'openssl x509 -inform der -in FILE -out FILE.pem' makes a "
                         "PEM one)") from None
    blocks = _blocks(text.splitlines())
    if embed == "private-key":
        return _one_key(blocks)
    return _certificates(blocks)


@dataclass
class _Block:
    label: str
    line: int               # of its BEGIN line
    lines: list             # BEGIN .. END


def _blocks(lines) -> list:
    """Every BEGIN..END block, its base64 checked."""
    blocks, current = [], None
    for number, raw in enumerate(lines, 1):
        line = raw.strip()
        if current is None:
            begin = _BEGIN.match(line)
            if begin:
                current = _Block(begin.group(1), number, [line])
            continue
        end = _END.match(line)
        if end:
            if end.group(1) != current.label:
                raise PemProblem(f"the block that begins on line {current.line} as "
                                 f"'{current.label}' ends as '{end.group(1)}'", number, 1)
            current.lines.append(line)
            _check_body(current, number)
            blocks.append(current)
            current = None
        elif _BEGIN.match(line):
            raise PemProblem(f"the block that begins on line {current.line} has no END line",
                             current.line, 1)
        else:
            current.lines.append(line)
    if current is not None:
        raise PemProblem(f"the block that begins on line {current.line} has no END line",
                         current.line, 1)
    return blocks


def _check_body(block: _Block, end_line: int):
    """The lines between BEGIN and END are base64 (after RFC 1421 headers)."""
    body = block.lines[1:-1]
    headers = [i for i, line in enumerate(body) if ":" in line]
    if any("ENCRYPTED" in body[i] for i in headers):
        raise PemProblem("the key is encrypted, and the board cannot decrypt it: write it "
                         "unencrypted ('openssl pkey -in KEY -out PLAIN.pem')", block.line, 0)
    start = headers[-1] + 1 if headers else 0
    data = "".join(line for line in body[start:] if line)
    for offset, line in enumerate(body[start:], block.line + 1 + start):
        if line and not _BASE64.match(line):
            raise PemProblem(f"line {offset} of the '{block.label}' block is not base64",
                             offset, 1)
    try:
        base64.b64decode(data, validate=True)
    except binascii.Error:
        raise PemProblem(f"the '{block.label}' block's base64 is cut short or damaged",
                         end_line, 1) from None


def _text(blocks) -> str:
    return "".join("\n".join(block.lines) + "\n" for block in blocks)


def _certificates(blocks) -> str:
    if not blocks:
        raise PemProblem("it holds no PEM certificate (no '-----BEGIN CERTIFICATE-----' line)")
    for block in blocks:
        if block.label != "CERTIFICATE":
            # a key in a certificate file would be embedded for anyone to read
            raise PemProblem(f"it holds a '{block.label}' block: only certificates go here",
                             block.line, 1)
    return _text(blocks)


def _one_key(blocks) -> str:
    keys = [b for b in blocks if b.label in _KEY_LABELS or b.label == "ENCRYPTED PRIVATE KEY"]
    if not keys:
        raise PemProblem("it holds no PEM private key (no '-----BEGIN PRIVATE KEY-----' line)")
    if len(keys) > 1:
        raise PemProblem(f"it holds {len(keys)} private keys; the robot takes one",
                         keys[1].line, 0)
    if keys[0].label == "ENCRYPTED PRIVATE KEY":
        raise PemProblem("the key is encrypted, and the board cannot decrypt it: write it "
                         "unencrypted ('openssl pkey -in KEY -out PLAIN.pem')", keys[0].line, 0)
    return _text(keys)
