"""Shared test fixtures: paths, the installed `colc` command, an isolated cache."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.commonlang"))
FIXTURES = ROOT / "tests" / "fixtures"


@pytest.fixture(autouse=True)
def isolated_cache(tmp_path_factory, monkeypatch):
    """Each test session validates robot files itself (no validation cache from outside)."""
    cache = tmp_path_factory.getbasetemp() / "xdg-cache"
    monkeypatch.setenv("XDG_CACHE_HOME", str(cache))
    monkeypatch.delenv("COLC_PATH", raising=False)
    monkeypatch.setenv("NO_COLOR", "1")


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
