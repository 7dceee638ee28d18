"""A third-party robot library as a real package: its own pyproject.toml with a
`colc.robots` entry point and a package of robot files, pip-installed into a folder
of its own and put on the PYTHONPATH of the colc processes that should see it. The
library is the example of docs/robots.md, read from the page: what the guide shows
is what the tests install.

Installing with `pip install --target` (no deps, no build isolation, no index:
nothing is downloaded) gives the same dist-info and entry points as an install into
site-packages, but never outlives the test: the developer's environment is not
touched, even when a test dies, and parallel runs cannot see each other's libraries.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

GUIDE = Path(__file__).resolve().parent.parent / "docs" / "robots.md"
# In docs/robots.md a file of the example library is a paragraph that starts with
# "`path`" and the fenced block right after it.
_FILE = re.compile(r"^`([\w./-]+)`[^\n]*(?:\n[^\n]+)*\n\n```[a-z]*\n(.*?)^```",
                   re.MULTILINE | re.DOTALL)


def guide_files() -> dict:
    """{path: text} of the example robot library in docs/robots.md."""
    return {path: text for path, text in _FILE.findall(GUIDE.read_text())}


_GUIDE = guide_files()
PYPROJECT = _GUIDE["pyproject.toml"]
ROVER_KIND = _GUIDE["colc_demo_rover/DemoRover.xml"]
ROVER_CONFIGURATION = _GUIDE["colc_demo_rover/DemoRover1.xml"]
ROVER_SCRIPT = _GUIDE["Rover.commonlang"]
ROVER_INIT = _GUIDE["colc_demo_rover/__init__.py"]


def write_library(root: Path, distribution: str, package: str, files: dict) -> Path:
    """A source tree of a robot library: the guide's pyproject.toml, renamed to
    `distribution` and `package`, and package/{files}."""
    source = root / distribution
    (source / package).mkdir(parents=True)
    pyproject = PYPROJECT.replace("demo-rover = ", f"{package.replace('_', '-')} = ")
    pyproject = pyproject.replace("colc-demo-rover", distribution)
    (source / "pyproject.toml").write_text(pyproject.replace("colc_demo_rover", package))
    (source / package / "__init__.py").write_text(ROVER_INIT)
    for name, text in files.items():
        (source / package / name).write_text(text)
    return source


def pip_install(source: Path, target: Path):
    """pip install the library at `source` into the folder `target`."""
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                           "--no-build-isolation", "--no-index", "--target", str(target),
                           str(source.resolve())], capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stdout + done.stderr
    return target


def library_env(*sites) -> dict:
    """The environment of a colc process that sees the libraries installed in `sites`,
    besides whatever this environment's PYTHONPATH already shows it (a checkout
    under test, say)."""
    paths = [str(site) for site in sites] + [p for p in
                                             os.environ.get("PYTHONPATH", "").split(os.pathsep)
                                             if p]
    return {"PYTHONPATH": os.pathsep.join(paths)}


@pytest.fixture(scope="module")
def rover_site(tmp_path_factory):
    """The folder the third-party library colc-demo-rover is pip-installed in."""
    root = tmp_path_factory.mktemp("rover-library")
    source = write_library(root / "src", "colc-demo-rover", "colc_demo_rover",
                           {"DemoRover.xml": ROVER_KIND, "DemoRover1.xml": ROVER_CONFIGURATION})
    return pip_install(source, root / "site")
