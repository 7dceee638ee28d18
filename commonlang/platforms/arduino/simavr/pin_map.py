"""Arduino pin numbers <-> AVR port pins (D7 <-> PD7 on an Uno), read from the
variant's pins_arduino.h, so every board the core knows maps exactly as the
Arduino core's digitalWrite/digitalRead map it."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.diagnostics import CompileError, Diagnostic, Severity

_COMMENTS = re.compile(r"/\*.*?\*/|//[^\n]*", re.S)


@dataclass(frozen=True)
class PinMap:
    """pins[n] = (port letter, bit) of Arduino pin n."""

    pins: tuple[tuple[str, int], ...]

    def port_bit(self, pin: int, file: str = "", line: int = 0) -> tuple[str, int]:
        """(port, bit) of Arduino pin `pin`; CompileError (pointing at file:line) if the
        board has no such pin."""
        if 0 <= pin < len(self.pins):
            return self.pins[pin]
        raise CompileError([Diagnostic(
            Severity.ERROR, f"this board has no pin {pin} (pins 0 to {len(self.pins) - 1})",
            str(file), line, code="E0709")])

    def name(self, port: str, bit: int) -> str:
        """'D13' for the port pin of Arduino pin 13; 'PB6' for one no Arduino pin uses."""
        try:
            return f"D{self.pins.index((port, bit))}"
        except ValueError:
            return f"P{port}{bit}"


def _array(text: str, name: str) -> list:
    match = re.search(rf"{name}\s*\[\s*\]\s*=\s*\{{(.*?)\}};", text, re.S)
    if not match:
        return []
    body = "\n".join(line for line in match.group(1).splitlines()
                     if not line.strip().startswith("#"))
    return [item.strip() for item in body.split(",") if item.strip()]


def read_pin_map(variant_dir: str | Path) -> PinMap:
    """The pin map of an Arduino variant folder (holding pins_arduino.h)."""
    header = Path(variant_dir) / "pins_arduino.h"
    try:
        text = _COMMENTS.sub("", header.read_text(encoding="utf-8", errors="replace"))
    except OSError as exc:
        raise CompileError([Diagnostic(Severity.ERROR,
                                       f"cannot read the board's pin map: {exc.strerror}",
                                       str(header), code="E0709")])
    ports = _array(text, "digital_pin_to_port_PGM")
    masks = _array(text, "digital_pin_to_bit_mask_PGM")
    pins = []
    for port, mask in zip(ports, masks):
        port_match = re.fullmatch(r"P([A-L])", port)
        bit_match = re.fullmatch(r"_BV\(\s*(\d)\s*\)", mask)
        if not (port_match and bit_match):
            break
        pins.append((port_match.group(1), int(bit_match.group(1))))
    if not pins:
        raise CompileError([Diagnostic(Severity.ERROR, "cannot read the board's pin map "
                                       "(digital_pin_to_port_PGM)", str(header), code="E0709")])
    return PinMap(tuple(pins))
