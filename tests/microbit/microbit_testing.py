"""Where the micro:bit plug-in and the examples are, and the examples' copies with
a micro:bit target pair (a module of its own: every test folder has a conftest,
so `from conftest import` would be ambiguous)."""

import re
import shutil
from pathlib import Path

TESTS = Path(__file__).resolve().parent.parent
ROOT = TESTS.parent
PLUGIN = ROOT / "plugins" / "colc-microbit"
EXAMPLES = ROOT / "examples"
SCENARIOS = EXAMPLES / "scenarios"
PAIR = "(MicrobitMaqueen, Maqueen1)"
FIRMWARE = Path("/usr/share/firmware-microbit-micropython/firmware.hex")
HAVE_QEMU = shutil.which("qemu-system-arm") is not None and FIRMWARE.is_file()


def with_the_microbit(example, folder):
    """A copy of an example whose script targets the micro:bit too (the shipped
    examples stay as they are)."""
    text = (EXAMPLES / f"{example}.commonlang").read_text()
    text, count = re.subn(r"(script \w+ targets [^{]*?)\s*\{", rf"\1, {PAIR} {{", text,
                          count=1)
    assert count == 1
    path = folder / f"{example}.commonlang"
    path.write_text(text)
    return path


def agreeing(stdout):
    """The `agree` lines of `colc sim --compare` that name the micro:bit."""
    return [line for line in stdout.splitlines()
            if " agree: " in line and "Maqueen1 (MicrobitMaqueen)" in line]
