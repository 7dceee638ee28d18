"""One build of colc's distributions for every test of this folder: `python -m build`
(sdist and wheel) from a copy of the checkout, as a release would make them. The
fresh virtual environments install this wheel; building it once keeps CI short."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest
from colc_testing import ROOT

# what the distributions are built from; tests/ and bench/ are not part of them
_LEFT_OUT = ("tests/", "bench/", "studio/web/")


def _sources():
    listed = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-co", "--exclude-standard"],
                            capture_output=True, text=True, check=True).stdout.splitlines()
    return [name for name in listed if not name.startswith(_LEFT_OUT)]


@pytest.fixture(scope="session")
def distributions(tmp_path_factory):
    """(sdist, wheel) paths."""
    source = tmp_path_factory.mktemp("colc-source")
    for name in _sources():
        if (ROOT / name).is_file():
            (source / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, source / name)
    dist = tmp_path_factory.mktemp("dist")
    # no isolation: the build backend of this environment, nothing downloaded
    built = subprocess.run([sys.executable, "-m", "build", "--no-isolation", "--outdir",
                            str(dist), str(source)], capture_output=True, text=True,
                           timeout=600)
    assert built.returncode == 0, built.stdout[-3000:] + built.stderr[-3000:]
    (sdist,) = dist.glob("colc-*.tar.gz")
    (wheel,) = dist.glob("colc-*.whl")
    return sdist, wheel
