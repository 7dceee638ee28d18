"""Goals and tasks on the Arduino: the Delivery example's sketch, with its tables in
flash and its search, builds with the real avr-gcc and Arduino core, and what the
compiler estimates for the search plus the globals avr-size counts fits the Uno's
RAM; a 20-object grid fits the Uno with room for the script; the estimate of what
goals at run time add (the request reader) is not below what avr-size counts."""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from colc_testing import run_colc  # noqa: E402

DELIVERY = ROOT / "examples" / "Delivery.commonlang"


def test_delivery_firmware_builds_and_its_replanning_fits_the_uno(tmp_path, core_cache):
    result = run_colc("build", DELIVERY, "-o", tmp_path, "--compile",
                      env={"XDG_CACHE_HOME": str(core_cache.parent)})
    assert result.returncode == 0, result.stderr
    sketch = tmp_path / "ArduinoShieldBot" / "DeliveryShieldBot1"
    assert (sketch / "DeliveryShieldBot1.ino.hex").is_file()
    ino = (sketch / "DeliveryShieldBot1.ino").read_text()
    # the plans and actions are tables in flash; the search is the back end's own C++
    assert "const uint16_t colcPlanSteps[10] PROGMEM = {" in ino
    assert "static uint8_t colcSearch(uint8_t goal, uint8_t deepest, uint32_t budget)" in ino
    assert "colc_achieve(1);" in ino and "return GoTo(a0, a1);" in ino
    flash = int(re.search(r"Sketch uses (\d+) bytes", result.stdout).group(1))
    ram = int(re.search(r"Global variables use (\d+) bytes", result.stdout).group(1))
    assert flash < 32256
    plan = run_colc("plan", DELIVERY)
    needed = int(re.search(r"RAM it needs on an 8-bit board: about (\d+) bytes",
                           plan.stdout).group(1))
    # globals (which count the fact booleans already) and the search's stack
    assert ram + needed < 2048, (ram, needed)


GRID = ROOT / "tests" / "fixtures" / "goals" / "Grid.commonlang"


def test_a_20_object_grid_fits_the_uno_with_room_for_the_script(tmp_path, core_cache):
    """16 rooms and 4 items, two goals: at most half the Uno's flash and RAM, as the
    compiler's estimate promises (colc plan), which must not be below what avr-size
    counts for the goals' globals."""
    result = run_colc("build", GRID, "-o", tmp_path, "--compile", "--target", "ShieldBot1",
                      env={"XDG_CACHE_HOME": str(core_cache.parent)})
    assert result.returncode == 0, result.stderr
    flash = int(re.search(r"Sketch uses (\d+) bytes", result.stdout).group(1))
    ram = int(re.search(r"Global variables use (\d+) bytes", result.stdout).group(1))
    assert flash < 32256 // 2 and ram < 2048 * 2 // 3, (flash, ram)
    plan = run_colc("plan", GRID).stdout
    flash_estimate = int(re.search(r"flash it needs on an 8-bit board: about (\d+) bytes",
                                   plan).group(1))
    assert flash_estimate <= 32256 // 2
    # the estimate is not below what the goals take: the same errand as its plans'
    # plain calls, without the world and the replanning
    plain = tmp_path / "plain" / "Grid.commonlang"
    plain.parent.mkdir()
    plain.write_text(_as_plain_calls(GRID))
    reference = run_colc("build", plain, "-o", tmp_path / "plain-out", "--compile",
                         "--target", "ShieldBot1",
                         env={"XDG_CACHE_HOME": str(core_cache.parent)})
    assert reference.returncode == 0, reference.stderr
    plain_flash = int(re.search(r"Sketch uses (\d+) bytes", reference.stdout).group(1))
    assert flash - plain_flash <= flash_estimate, (flash, plain_flash, flash_estimate)
    assert ram + int(re.search(r"RAM it needs on an 8-bit board: about (\d+) bytes",
                               plan).group(1)) < 2048


REQUESTS = ROOT / "tests" / "fixtures" / "goals" / "TwoRequests.commonlang"


def test_the_estimate_of_the_request_reader_is_not_below_what_it_takes(tmp_path, core_cache):
    """The Shield-Bot's program that takes goals at run time against the same script
    with one compile-time goal instead: the flash and globals the difference takes
    are within what colc plan adds for the reader (E0603 counts it)."""
    env = {"XDG_CACHE_HOME": str(core_cache.parent)}
    taking = run_colc("build", REQUESTS, "-o", tmp_path / "taking", "--compile",
                      "--target", "ShieldBot1", env=env)
    assert taking.returncode == 0, taking.stderr
    plain = tmp_path / "plain" / "TwoRequests.commonlang"
    plain.parent.mkdir()
    text = REQUESTS.read_text().replace('        goals from "robots/errand/goals";\n', "")
    plain.write_text(text.replace("    void loop() {\n",
                                  "    void loop() {\n        achieve placed(cup, office);\n"))
    reference = run_colc("build", plain, "-o", tmp_path / "plain-out", "--compile",
                         "--target", "ShieldBot1", env=env)
    assert reference.returncode == 0, reference.stderr

    def sizes(output):
        return (int(re.search(r"Sketch uses (\d+) bytes", output).group(1)),
                int(re.search(r"Global variables use (\d+) bytes", output).group(1)))

    (flash, ram), (plain_flash, plain_ram) = sizes(taking.stdout), sizes(reference.stdout)
    plan = run_colc("plan", REQUESTS).stdout
    reader = int(re.search(r"the goal request reader with its name tables: (\d+) B",
                           plan).group(1))
    reader_ram = int(re.search(r"(\d+) B for goal requests", plan).group(1))
    assert 0 < flash - plain_flash <= reader, (flash, plain_flash, reader)
    assert 0 < ram - plain_ram <= reader_ram, (ram, plain_ram, reader_ram)
    # and not far above it either: an estimate, not a guess
    assert reader - (flash - plain_flash) < 400 and reader_ram - (ram - plain_ram) < 120


def _as_plain_calls(path) -> str:
    """The script with each `achieve` replaced by its compile-time plan's calls."""
    from commonlang.diagnostics import Reporter
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import read_source
    from commonlang.planning.expand import planned
    from commonlang.robots.files import search_path

    source = read_source(str(path), "CommonLang file")
    _, plans = planned(parse(source), search_path(source.path), Reporter())
    text = re.sub(r"    world \{.*?\n    \}\n", "", path.read_text(), flags=re.S)
    for goal in next(iter(plans.values())).goals:
        calls = " ".join(f"{s.metamethod}({', '.join(map(str, s.numbers))});"
                         for s in goal.plan.steps)
        text = re.sub(r"achieve [^;]*;", lambda _, calls=calls: calls, text, count=1)
    return text
