"""Generated programs are real programs: Python passes py_compile, ruff and vermin
(Python 3.5, the EV3 brick's interpreter); every Arduino sketch compiles with
avr-gcc against Debian's Arduino core (a failing compile fails the test)."""

from __future__ import annotations

import py_compile
import shutil
import subprocess
import sys

import pytest

from colc_testing import EXAMPLES, FIXTURES
from commonlang.driver import build

SOURCES = EXAMPLES + [FIXTURES / "lowering" / "Collisions.commonlang",
                      FIXTURES / "lowering" / "Parens.commonlang",
                      FIXTURES / "compat" / "OriginalForms.commonlang"]


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("generated")
    results = {}
    for source in SOURCES:
        results[source.stem] = [out / source.stem / o.path
                                for o in build(source, out / source.stem).outputs]
    return results


def python_programs(built):
    return [p for paths in built.values() for p in paths if p.suffix == ".py"]


def sketches(built):
    return [p for paths in built.values() for p in paths if p.suffix == ".ino"]


def test_python_compiles(built):
    for program in python_programs(built):
        py_compile.compile(str(program), doraise=True)


def test_python_is_lint_clean(built):
    # F841 (a local assigned but never read) is the script author's choice, kept
    # faithfully; everything else would be the generator's fault.
    programs = [str(p) for p in python_programs(built)]
    result = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "--isolated",
                             "--select", "E,F,W", "--ignore", "F841", "--line-length", "120",
                             *programs],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_python_runs_on_python_3_5(built):
    programs = [str(p) for p in python_programs(built)]
    vermin = shutil.which("vermin")
    assert vermin, "vermin is a test dependency (pip install '.[test]')"
    result = subprocess.run([vermin, "--no-tips", "--violations",
                             "-t=3.5-", *programs], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_every_sketch_compiles_with_the_real_arduino_core(built, tmp_path):
    from commonlang.platforms.arduino import compile_sketch

    found = sketches(built)
    assert len(found) >= len(SOURCES)
    for sketch in found:
        firmware = compile_sketch(sketch.parent, cache_dir=tmp_path / "core-cache")
        assert firmware.flash_used > 500, sketch
        assert firmware.flash_used < firmware.flash_max
