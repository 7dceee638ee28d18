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
