"""The wheel must carry every part of colc: a non-editable `pip install .` is what
users (and CI) run."""

from __future__ import annotations

import sys
from pathlib import Path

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

    for name, sample in [("grammar", "commonlang.tx"), ("schema", "robot.xsd")]:
        assert (data_dir(name) / sample).is_file(), name


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text().split("```")[1].strip().splitlines()
    assert len(readme) == 2 and readme[0].startswith("pip install . && colc build examples/")
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert ci.replace(" -q", "") == readme[1]


def test_the_shipped_robot_libraries_register_through_their_entry_points():
    from commonlang.robots.libraries import installed_libraries

    libraries, problems = installed_libraries()
    shipped = {lib.name: lib for lib in libraries if lib.distribution.startswith("colc ")}
    assert problems == () and sorted(shipped) == ["arduino", "ev3dev"]
    for name, library in shipped.items():
        assert library.package == f"commonlang.platforms.{name}.robots"
        # the package's own folder: the checkout's in an editable install, else the
        # installed copy's
        import commonlang.platforms

        installed = Path(commonlang.platforms.__file__).resolve().parent / name / "robots"
        assert library.folder == installed
        assert (installed / "__init__.py").is_file() and list(installed.glob("*.xml"))


def test_a_non_editable_install_finds_its_robot_library_and_doc_templates(tmp_path):
    """Build the wheel from a copy of the sources, install it into a folder of its
    own, and run colc from there. setuptools builds in .setuptools-build/ (setup.cfg):
    never in build/, the folder colc writes robot programs to by default."""
    import os
    import shutil
    import subprocess
    import zipfile

    source = tmp_path / "src"
    source.mkdir()
    for name in ("pyproject.toml", "setup.cfg", "README.md", "LICENSE",
                 "LICENSE-THIRD-PARTY.md"):
        shutil.copy(ROOT / name, source)
    # (docs/ and examples/ are installed inside the package: colc docs, colc new)
    for name in ("commonlang", "grammar", "schema", "docs", "examples"):
        shutil.copytree(ROOT / name, source / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check"]
    built = subprocess.run(pip + ["wheel", "-q", "--no-deps", "--no-build-isolation",
                                  "--no-index", "-w", str(tmp_path / "dist"), str(source)],
                           capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stdout + built.stderr
    assert not (source / "build").exists() and (source / ".setuptools-build").is_dir()
    (wheel,) = (tmp_path / "dist").glob("colc-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"commonlang/platforms/ev3dev/robots/__init__.py",
            "commonlang/platforms/ev3dev/robots/EV3_1.xml",
            "commonlang/platforms/arduino/targets/arduino/target.toml",
            "commonlang/platforms/arduino/targets/arduino/core_names.txt",
            "commonlang/platforms/ev3dev/targets/python_ev3/program.py.jinja",
            "commonlang/platforms/arduino/simavr/avr_harness.c",
            "commonlang/robots/doc_templates/kind.html.jinja",
            # the studio's page, so `colc studio` works offline from the wheel
            "commonlang/studio/static/index.html", "commonlang/studio/static/studio.js",
            "commonlang/studio/static/studio.css",
            "commonlang/studio/static/media/sprites.png",
            # what `colc explain` prints
            "commonlang/explanations/E0201.md",
            # colc sweep's report
            "commonlang/sweep/report.html.jinja",
            # the VS Code extension's JavaScript, copied into its folder
            "commonlang/editor/extension_src/extension.js",
            # PEP 561: a plug-in's type checker reads the SDK's types
            "commonlang/py.typed"} <= names
    site = tmp_path / "site"
    installed = subprocess.run(pip + ["install", "-q", "--no-deps", "--no-index", "--target",
                                      str(site), str(wheel)],
                               capture_output=True, text=True, timeout=300)
    assert installed.returncode == 0, installed.stdout + installed.stderr
    env = dict(os.environ, PYTHONPATH=str(site))
    listed = subprocess.run([sys.executable, "-m", "commonlang", "robots"], cwd=tmp_path,
                            env=env, capture_output=True, text=True, timeout=120)
    assert listed.returncode == 0, listed.stderr
    assert "commonlang.platforms.ev3dev.robots  (colc " in listed.stdout
    assert f"{site}/commonlang/platforms/ev3dev/robots)" in listed.stdout
    documented = subprocess.run([sys.executable, "-m", "commonlang", "doc", "-o", "site-doc"],
                                cwd=tmp_path, env=env, capture_output=True, text=True,
                                timeout=120)
    assert documented.returncode == 0, documented.stderr
    assert (tmp_path / "site-doc" / "kind-LegoMindstormsEV3.html").is_file()
    explained = subprocess.run([sys.executable, "-m", "commonlang", "explain", "E0201"],
                               cwd=tmp_path, env=env, capture_output=True, text=True,
                               timeout=120)
    assert explained.returncode == 0, explained.stderr
    assert explained.stdout.startswith("# E0201: unknown variable\n")
    # the extension's folder from the wheel: its JavaScript read from the package data
    extension = subprocess.run([sys.executable, "-m", "commonlang", "editor", "vscode", "-o",
                                "vscode"], cwd=tmp_path, env=env, capture_output=True,
                               text=True, timeout=120)
    assert extension.returncode == 0, extension.stderr
    shipped = ROOT / "commonlang" / "editor" / "extension_src" / "extension.js"
    assert (tmp_path / "vscode" / "src" / "extension.js").read_bytes() == shipped.read_bytes()
