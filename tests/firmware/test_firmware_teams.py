"""Teams on the Arduino: the Shield-Bot's part of the Relay team plan, with its
hand-over message, builds with the real avr-gcc and Arduino core."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from colc_testing import run_colc  # noqa: E402

RELAY = ROOT / "examples" / "Relay.commonlang"


def test_the_shieldbots_part_of_the_relay_builds(tmp_path, core_cache):
    result = run_colc("build", RELAY, "-o", tmp_path, "--compile",
                      env={"XDG_CACHE_HOME": str(core_cache.parent)}, timeout=300)
    assert result.returncode == 0, result.stderr
    sketch = tmp_path / "ArduinoShieldBot" / "Relay_ShieldBot1ShieldBot1"
    assert (sketch / "Relay_ShieldBot1ShieldBot1.ino.hex").is_file()
    ino = (sketch / "Relay_ShieldBot1ShieldBot1.ino").read_text()
    assert '"colc/relay/shieldbot1"' in ino and '"g1handover1#"' in ino
