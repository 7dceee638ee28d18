"""Where the Raspberry Pi plug-in and the test folders are (a module of its own:
every test folder has a conftest, so `from conftest import` would be ambiguous)."""

from pathlib import Path

TESTS = Path(__file__).resolve().parent.parent
ROOT = TESTS.parent
PLUGIN = ROOT / "plugins" / "colc-raspberrypi"
