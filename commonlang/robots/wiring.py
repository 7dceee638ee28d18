"""How to wire a robot, read from its configuration's pins and ports: a table and an
SVG picture (docs/getting-started.md shows both; tools/wiring_pictures.py writes the
pictures into docs/pictures/).

An assign is a connection when its name ends in _PIN or _PORT, the convention every
shipped robot keeps (LEFT_WHISKER_PIN = 7, TOUCH_PORT = "in1"; robots/doc.py groups
them the same way). Nothing here touches the disk: the functions return text.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.robots.model import RobotConfiguration

# words that stay capitals in a part's name
_ACRONYMS = {"IR", "LED", "RGB", "US", "USB"}
_SUFFIX = re.compile(r"_(PIN|PORT)$")
ROW_HEIGHT = 30
BOARD_WIDTH = 200
LABEL_X = 360
WIDTH = 660


@dataclass(frozen=True)
class Connection:
    """One part of the robot and where it connects: 'left whisker' at 'pin 7'."""

    part: str
    terminal: str        # as printed on the board: 'D7', 'outA', 'in1'
    assign: str          # the assign that says so: LEFT_WHISKER_PIN

    @property
    def sort_key(self) -> tuple[str, int, str]:
        number = re.search(r"\d+", self.terminal)
        return (self.terminal.rstrip("0123456789") if not number else
                self.terminal[:number.start()], int(number.group()) if number else 0,
                self.terminal)


def _part(name: str) -> str:
    words = _SUFFIX.sub("", name).split("_")
    return " ".join(w if w in _ACRONYMS else w.lower() for w in words)


def connections(config: RobotConfiguration) -> list[Connection]:
    """Every pin and port a robot configuration assigns, by terminal."""
    found = []
    for constant in config.constants:
        match = _SUFFIX.search(constant.name)
        if match is None:
            continue
        value = str(constant.value)
        terminal = f"D{value}" if match.group(1) == "PIN" and value.isdigit() else value
        found.append(Connection(_part(constant.name), terminal, constant.name))
    return sorted(found, key=lambda c: c.sort_key)


def wiring_table(config: RobotConfiguration) -> str:
    """A Markdown table: part, where it connects, the assign that says so."""
    rows = ["| part | connect to | set by |", "|---|---|---|"]
    for c in connections(config):
        rows.append(f"| {c.part} | {c.terminal} | `{c.assign}` |")
    return "\n".join(rows) + "\n"


def wiring_svg(config: RobotConfiguration, board: str) -> str:
    """A picture of the board (`board`: 'Arduino Uno + BOE Shield', 'EV3 brick') with
    a wire from each terminal the configuration uses to the part on it."""
    wires = connections(config)
    height = 70 + ROW_HEIGHT * max(len(wires), 1)
    # (an empty attrib first: the ** keywords below cannot be taken for it)
    svg = ET.Element("svg", {}, xmlns="http://www.w3.org/2000/svg", width=str(WIDTH),
                     height=str(height), viewBox=f"0 0 {WIDTH} {height}",
                     **{"font-family": "sans-serif", "font-size": "13"})
    ET.SubElement(svg, "title").text = f"{config.name} ({config.kind}): wiring"
    ET.SubElement(svg, "rect", x="10", y="10", width=str(BOARD_WIDTH),
                  height=str(height - 20), rx="8", fill="#2b6cb0", stroke="#1a365d")
    ET.SubElement(svg, "text", {}, x=str(10 + BOARD_WIDTH // 2), y="32", fill="white",
                  **{"text-anchor": "middle", "font-weight": "bold"}).text = board
    ET.SubElement(svg, "text", {}, x=str(LABEL_X), y="32", **{"font-weight": "bold"}).text = \
        f"{config.name} ({config.kind})"
    for row, wire in enumerate(wires):
        y = 60 + ROW_HEIGHT * row
        edge = 10 + BOARD_WIDTH
        ET.SubElement(svg, "rect", x=str(edge - 52), y=str(y - 11), width="44", height="20",
                      rx="3", fill="#1a202c")
        ET.SubElement(svg, "text", {}, x=str(edge - 30), y=str(y + 4), fill="white",
                      **{"text-anchor": "middle"}).text = wire.terminal
        ET.SubElement(svg, "line", {}, x1=str(edge - 8), y1=str(y), x2=str(LABEL_X - 10),
                      y2=str(y), stroke="#c05621", **{"stroke-width": "3"})
        ET.SubElement(svg, "circle", cx=str(LABEL_X - 10), cy=str(y), r="4", fill="#c05621")
        ET.SubElement(svg, "text", x=str(LABEL_X), y=str(y + 4)).text = \
            f"{wire.part} ({wire.assign})"
    ET.indent(svg)
    return ET.tostring(svg, encoding="unicode") + "\n"
