"""What the firmware tests share (a module of its own, not conftest.py: test
modules import it by name, and every test folder has a conftest): a small sketch,
reading Intel HEX images, and stand-ins for a serial port and for ssh/scp.
"""

from __future__ import annotations

from pathlib import Path

BLINK = """\
void setup() {
  pinMode(13, OUTPUT);
}

void loop() {
  digitalWrite(13, HIGH);
  delay(100);
  digitalWrite(13, LOW);
  delay(100);
}
"""


def read_hex(path) -> bytes:
    """The flash image of an Intel HEX file, from address 0, gaps filled with 0xFF."""
    memory: dict[int, int] = {}
    base = 0
    for line in Path(path).read_text().split():
        record = bytes.fromhex(line.lstrip(":"))
        count, address, kind = record[0], record[1] << 8 | record[2], record[3]
        data = record[4:4 + count]
        assert sum(record) & 0xFF == 0, f"bad checksum in {line}"
        if kind == 0:
            for offset, byte in enumerate(data):
                memory[base + address + offset] = byte
        elif kind == 2:
            base = (data[0] << 8 | data[1]) << 4
        elif kind == 4:
            base = (data[0] << 8 | data[1]) << 16
        elif kind == 1:
            break
    size = max(memory) + 1 if memory else 0
    return bytes(memory.get(i, 0xFF) for i in range(size))


class StandInPort:
    """Stand-in for a pyserial ListPortInfo (no hardware in the tests)."""

    def __init__(self, device, vid=None, pid=None, description="n/a"):
        self.device, self.vid, self.pid, self.description = device, vid, pid, description


STAND_IN_TOOL = """#!/bin/sh
# Stand-in for {name}: records its arguments, one per line, then a separator.
for arg in "$@"; do printf '%s\\n' "$arg" >> "{log}"; done
echo "--" >> "{log}"
{extra}
exit {status}
"""
