"""The wheel must carry every part of colc: a non-editable `pip install .` is what
users (and CI) run."""

from __future__ import annotations

import sys

from colc_testing import ROOT

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def test_every_python_package_is_listed_in_pyproject():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    listed = set(config["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts)
             for p in (ROOT / "commonlang").rglob("__init__.py")
             if "__pycache__" not in p.parts}
    assert found - listed == set(), "add these to [tool.setuptools] packages"


def test_the_installed_package_finds_its_data():
    from commonlang.resources import data_dir

    for name, sample in [("grammar", "commonlang.tx"), ("schema", "robot.xsd"),
                         ("metamethods", "ArduinoShieldBot.xml"),
                         ("targets", "arduino/target.toml")]:
        assert (data_dir(name) / sample).is_file(), name


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text().split("```")[1].strip().splitlines()
    assert len(readme) == 2 and readme[0].startswith("pip install . && colc build examples/")
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert ci.replace(" -q", "") == readme[1]
