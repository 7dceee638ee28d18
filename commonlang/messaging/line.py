"""The line protocol between a board without network hardware and `colc bridge`
(docs/mqtt.md, "Line protocol"): framing, line check and field escapes.

Every protocol line is `@mqtt BODY *LLCCCC`: it starts at its '@', which no field
holds (fields escape it), so what stands before the '@' is noise; LL is the length
of BODY in bytes and CCCC its CRC-16/CCITT-FALSE, both in upper-case hex. A stray
byte inserted into a line changes its length and a changed byte its CRC, so either
is always seen; more damage passes with a chance of 1 in 65536 at most. The board's
side is the `bridge` helper of commonlang/platforms/arduino/robots/ArduinoShieldBot.xml;
the simulator's stand-in bridge is in commonlang/platforms/arduino/simavr/avr_harness.c.
"""

from __future__ import annotations

import binascii

PREFIX = "@mqtt "
_ESCAPES = {"\\": "\\\\", "\n": "\\n", "\r": "\\r", "@": "\\a"}
_UNESCAPES = {"\\": "\\", "n": "\n", "r": "\r", "s": " ", "a": "@"}


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE (polynomial 0x1021, start 0xFFFF): the check of a line.
    binascii's CRC-HQX is that polynomial, unreflected, with the start value given."""
    return binascii.crc_hqx(data, 0xFFFF)


def frame(body: str) -> bytes:
    """The protocol line for `body` ('poll 1 0 2', 'msg 7 a/b go'), with its newline."""
    raw = body.encode("utf-8")
    return PREFIX.encode() + raw + b" *%02X%04X\n" % (len(raw), crc16(raw))


def unframe(line: bytes):
    """(body, problem) of a line (without its newline) from its last protocol marker
    on: problem is None, 'damaged' (no marker, a wrong or cut check) or 'unframed'
    (a poll without any check: a program built by an older colc)."""
    at = line.rfind(PREFIX.encode())
    if at < 0:
        return None, "damaged"
    line = line[at + len(PREFIX):]
    if line == b"poll":              # what an older board polls with
        return None, "unframed"
    body, _, check = line.rpartition(b" *")
    if len(check) != 6 or check.strip(b"0123456789ABCDEF") or \
            int(check[:2], 16) != len(body) or int(check[2:], 16) != crc16(body):
        return None, "damaged"
    return body.decode("utf-8", "replace"), None


def escape(text: str, topic: bool = False) -> str:
    """Escape a field of a protocol line (a space ends a topic field)."""
    out = "".join(_ESCAPES.get(ch, ch) for ch in text)
    return out.replace(" ", "\\s") if topic else out


def unescape(text: str) -> str:
    """Undo `escape`; ValueError on a malformed field."""
    out, i = [], 0
    while i < len(text):
        ch = text[i]
        if ch == "\\":
            if i + 1 >= len(text) or text[i + 1] not in _UNESCAPES:
                raise ValueError(f"bad escape in {text!r}")
            out.append(_UNESCAPES[text[i + 1]])
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)
