"""Write the wiring pictures of the shipped robots into docs/pictures/ and their
wiring tables into docs/getting-started.md, both drawn from the robot files' pins
and ports (commonlang/robots/wiring.py).

    python tools/wiring_pictures.py

tests/test_getting_started.py fails while either is out of date with the robot
files; this tool is how to bring them back.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# configuration -> (the robot library holding it, the board it is wired on, as the
# picture names it)
ROBOTS = {"ShieldBot1": ("commonlang.platforms.arduino.robots", "Arduino Uno + BOE Shield"),
          "EV3_1": ("commonlang.platforms.ev3dev.robots", "EV3 brick")}
PICTURES = ROOT / "docs" / "pictures"
GUIDE = ROOT / "docs" / "getting-started.md"
# the table of a configuration sits between these lines in the guide
TABLE = re.compile(r"(<!-- wiring: (\w+) -->\n)(.*?)(<!-- /wiring -->)", re.S)


def configuration(name):
    import importlib

    from commonlang.robots.files import read_configuration

    library = Path(importlib.import_module(ROBOTS[name][0]).__file__).parent
    return read_configuration(library / f"{name}.xml", name)


def pictures() -> dict:
    """{path: SVG text} of every shipped robot's picture."""
    from commonlang.robots.wiring import wiring_svg

    return {PICTURES / f"{name}-wiring.svg": wiring_svg(configuration(name), board)
            for name, (_, board) in ROBOTS.items()}


def guide_with_tables(text: str) -> str:
    """The guide's text with each wiring table as the robot file says."""
    from commonlang.robots.wiring import wiring_table

    return TABLE.sub(lambda m: m.group(1) + wiring_table(configuration(m.group(2)))
                     + m.group(4), text)


if __name__ == "__main__":
    PICTURES.mkdir(exist_ok=True)
    for path, text in pictures().items():
        path.write_text(text, encoding="utf-8")
        print(f"wiring_pictures: wrote {path.relative_to(ROOT)}")
    GUIDE.write_text(guide_with_tables(GUIDE.read_text(encoding="utf-8")), encoding="utf-8")
    print(f"wiring_pictures: updated the tables of {GUIDE.relative_to(ROOT)}")
