"""Helpers the tests share: repository paths and running the installed `colc`."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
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


def run_cache(tmp_path_factory) -> Path:
    """The XDG cache of this test run (tests/conftest.py's isolated_cache). The
    processes of one `pytest -n` run share it: what colc caches (a built Arduino
    core, the simavr harness, validated files, compiled templates) is written to a
    temporary name and renamed, so a process sees a whole entry or none."""
    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent          # the run's folder; each worker's is popen-gwN in it
    return base / "xdg-cache"


def colc_command():
    """The colc console script of the interpreter running the tests (a venv's own),
    else the first on PATH: a PATH that finds another installation's colc first
    (a pyenv shim, say) would test that one instead."""
    beside = Path(sys.executable).parent / "colc"
    if beside.is_file():
        return str(beside)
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


def foreign_robots() -> tuple[set, set]:
    """(kind names, configuration names) of the installed robot libraries that are
    neither colc's own nor the tests' (a plug-in installed beside colc, such as the
    Raspberry Pi's). Tests that list robots expect colc's and allow these besides, so
    the suite passes whatever else is installed."""
    from commonlang.robots.catalog import read_catalog
    from commonlang.robots.files import search_path

    catalog = read_catalog(search_path(None, environ={}))

    def foreign(entry):
        library = entry.library
        return library is not None and not library.shipped

    return ({name for name, e in catalog.kinds.items() if foreign(e)},
            {name for name, e in catalog.configurations.items() if foreign(e)})
