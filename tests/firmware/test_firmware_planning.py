"""Goals and tasks on the Arduino: the Delivery example's sketch, with its plans and
its on-board replanning search, builds with the real avr-gcc and Arduino core, and
what the compiler estimates for the search plus the globals avr-size counts fits
the Uno's RAM."""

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
    # the compile-time plan is ordinary metamethod calls in the sketch
    assert "on_plan = GoTo(0, 1);" in ino and "PickUp(4, 1);" in ino
    assert "bool colc_search(int32_t goal, int32_t depth)" in ino
    flash = int(re.search(r"Sketch uses (\d+) bytes", result.stdout).group(1))
    ram = int(re.search(r"Global variables use (\d+) bytes", result.stdout).group(1))
    assert flash < 32256
    plan = run_colc("plan", DELIVERY)
    needed = int(re.search(r"RAM it needs on an 8-bit board: about (\d+) bytes",
                           plan.stdout).group(1))
    # globals (which count the fact booleans already) and the search's stack
    assert ram + needed < 2048, (ram, needed)
