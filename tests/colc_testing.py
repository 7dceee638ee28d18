"""Helpers the tests share: repository paths and running the installed `colc`."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.commonlang"))
FIXTURES = ROOT / "tests" / "fixtures"
# the shipped platforms' robot libraries (each platform's robots/ package)
ROBOT_FOLDERS = (ROOT / "commonlang" / "platforms" / "arduino" / "robots",
                 ROOT / "commonlang" / "platforms" / "ev3dev" / "robots")


class _ShippedRobots:
    """`SHIPPED_ROBOTS / "ShieldBot1.xml"`: a shipped robot file, whichever platform
    has it."""

    def __truediv__(self, name) -> Path:
        for folder in ROBOT_FOLDERS:
            if (folder / name).is_file():
                return folder / name
        raise FileNotFoundError(f"no shipped robot file {name}")

    def glob(self, pattern):
        return sorted(p for folder in ROBOT_FOLDERS for p in folder.glob(pattern))


SHIPPED_ROBOTS = _ShippedRobots()


def colc_command():
    exe = shutil.which("colc")
    if exe is None:
        pytest.fail("the colc command is not installed (pip install .)")
    return exe


def run_colc(*args, cwd=None, env=None, timeout=60):
    """Run the installed colc console script; returns CompletedProcess (text)."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run([colc_command(), *map(str, args)], cwd=cwd, env=full_env,
                          capture_output=True, text=True, timeout=timeout)
