"""Fixtures of the micro:bit tests: the plug-in plugins/colc-microbit, pip-installed
once per session into a folder of its own (no network, no build isolation:
robot_library_testing.pip_install), and the environment of a colc process that
sees it. uflash is not needed: the plug-in writes the .hex itself (hex_image.py)."""

from __future__ import annotations

import shutil

import pytest
from microbit_testing import PLUGIN
from robot_library_testing import library_env, pip_install


@pytest.fixture(scope="session")
def microbit_site(tmp_path_factory):
    """The folder colc-microbit is pip-installed in (from a copy of its source, so
    that building it leaves nothing in the checkout)."""
    root = tmp_path_factory.mktemp("colc-microbit")
    source = shutil.copytree(PLUGIN, root / "src",
                             ignore=shutil.ignore_patterns("build", "*.egg-info",
                                                           "__pycache__"))
    return pip_install(source, root / "site")


@pytest.fixture(scope="session")
def microbit_env(microbit_site):
    """The environment of a colc process with the micro:bit plug-in installed."""
    return library_env(microbit_site)
