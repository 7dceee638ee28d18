"""Fixtures of the Raspberry Pi tests: the plug-in plugins/colc-raspberrypi,
pip-installed once per session into a folder of its own (no network, no build
isolation: robot_library_testing.pip_install), and the environment of a colc
process that sees it. gpiozero itself comes from colc's `test` extra."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from pi_testing import PLUGIN
from robot_library_testing import library_env, pip_install


@pytest.fixture(scope="session")
def pi_site(tmp_path_factory):
    """The folder colc-raspberrypi is pip-installed in. The source is copied first,
    so that building it leaves nothing (build/, *.egg-info) in the checkout."""
    root = tmp_path_factory.mktemp("colc-raspberrypi")
    source = Path(shutil.copytree(PLUGIN, root / "src",
                                  ignore=shutil.ignore_patterns("build", "*.egg-info",
                                                                "__pycache__")))
    return pip_install(source, root / "site")


@pytest.fixture(scope="session")
def pi_env(pi_site):
    """The environment of a colc process with the Pi plug-in installed."""
    return library_env(pi_site)
