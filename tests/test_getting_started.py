"""docs/getting-started.md stays true: its wiring tables and pictures are what the
robot files say, every `colc` command it shows is one colc's parser takes, and its
links (and those of the other pages) lead somewhere."""

from __future__ import annotations

import os
import re
import shlex
import sys

import pytest
from colc_testing import ROOT

from commonlang.cli.main import _parser

sys.path.insert(0, str(ROOT / "tools"))
import wiring_pictures  # noqa: E402  (tools/ is no package)

GUIDE = ROOT / "docs" / "getting-started.md"


def test_the_wiring_tables_are_the_robot_files():
    text = GUIDE.read_text(encoding="utf-8")
    assert len(wiring_pictures.TABLE.findall(text)) == len(wiring_pictures.ROBOTS)
    assert wiring_pictures.guide_with_tables(text) == text, \
        "the tables are stale: python tools/wiring_pictures.py"
    assert "| left servo | D13 | `LEFT_SERVO_PIN` |" in text
    assert "| left motor | outA | `LEFT_MOTOR_PORT` |" in text


def test_the_wiring_pictures_are_the_robot_files():
    for path, svg in wiring_pictures.pictures().items():
        if os.environ.get("COLC_REGENERATE"):
            path.write_text(svg, encoding="utf-8")
        assert path.read_text(encoding="utf-8") == svg, \
            f"{path.name} is stale: python tools/wiring_pictures.py"
        assert f"](pictures/{path.name})" in GUIDE.read_text()


def test_a_picture_draws_every_pin_of_its_robot():
    svg = (ROOT / "docs" / "pictures" / "ShieldBot1-wiring.svg").read_text()
    terminals = re.findall(r">(D\d+)</text>", svg)
    assert terminals == ["D2", "D3", "D5", "D7", "D8", "D9", "D10", "D12", "D13"]


def _commands():
    text = GUIDE.read_text(encoding="utf-8")
    for block in text.split("```")[1::2]:
        for line in block.splitlines():
            line = line.split("  #")[0].strip()
            if line.startswith("colc "):
                yield line


@pytest.mark.parametrize("line", list(_commands()))
def test_every_colc_command_it_shows_is_one_colc_takes(line, capsys):
    words = shlex.split(line)[1:]
    try:
        _parser(words).parse_args(words)
    except SystemExit as exc:          # (--version and --help exit 0)
        if exc.code:
            pytest.fail(f"{line}: {capsys.readouterr().err or exc}")
    assert "warning" not in capsys.readouterr().err     # no old spelling shown


def _anchor(title: str) -> str:
    """GitHub's anchor for a heading."""
    return re.sub(r"[^\w\- ]", "", title.strip().lower()).replace(" ", "-")


@pytest.mark.parametrize("page", sorted((ROOT / "docs").glob("*.md")), ids=lambda p: p.name)
def test_relative_links_lead_to_a_page_and_heading(page):
    text = page.read_text(encoding="utf-8")
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        linked = (page.parent / path) if path else page
        assert linked.exists(), f"{page.name}: {target}"
        if anchor and linked.suffix == ".md":
            linked_text = linked.read_text(encoding="utf-8")
            headings = re.findall(r"^#+ (.+)$", linked_text, re.M)
            # an anchor the page sets itself, <a id="..."></a>, is a target as well
            # (docs/language.md#planning-time-limit)
            explicit = set(re.findall(r'<a id="([^"]+)"></a>', linked_text))
            assert anchor in {_anchor(h) for h in headings} | explicit, \
                f"{page.name}: {target}"
