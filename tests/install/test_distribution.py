"""The distributions are ready for the package index: `twine check` passes, the wheel
holds the licences, the documentation, the examples and the packaged VS Code
extension, its metadata names the author, classifiers and project URLs, and the
README's links are absolute, on the repository the project declares."""

from __future__ import annotations

import email
import re
import subprocess
import sys
import zipfile

from colc_testing import ROOT

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def _metadata(wheel):
    with zipfile.ZipFile(wheel) as package:
        name = next(n for n in package.namelist() if n.endswith(".dist-info/METADATA"))
        return email.message_from_bytes(package.read(name))


def test_twine_check_passes(distributions):
    checked = subprocess.run([sys.executable, "-m", "twine", "check", "--strict",
                              *map(str, distributions)], capture_output=True, text=True,
                             timeout=120)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert checked.stdout.count("PASSED") == 2


def test_the_wheel_holds_licences_docs_examples_and_the_vsix(distributions):
    _, wheel = distributions
    names = set(zipfile.ZipFile(wheel).namelist())
    licences = {n.rsplit("/", 1)[-1] for n in names if ".dist-info/" in n}
    assert {"LICENSE", "LICENSE-THIRD-PARTY.md"} <= licences
    for page in ("getting-started.md", "troubleshooting.md", "cli.md", "simulator.md"):
        assert f"commonlang/docs/{page}" in names
    assert "commonlang/docs/pictures/ShieldBot1-wiring.svg" in names
    for example in (ROOT / "examples").rglob("*"):
        if example.is_file():
            assert f"commonlang/examples/{example.relative_to(ROOT / 'examples').as_posix()}" \
                in names
    assert "commonlang/editor/commonlang.vsix" in names


def test_the_sdist_holds_the_licences(distributions):
    import tarfile

    sdist, _ = distributions
    with tarfile.open(sdist) as archive:
        names = {name.split("/", 1)[1] for name in archive.getnames() if "/" in name}
    assert {"LICENSE", "LICENSE-THIRD-PARTY.md", "README.md", "pyproject.toml"} <= names


def test_the_metadata_has_what_the_index_shows(distributions):
    meta = _metadata(distributions[1])
    assert meta["Author"] == "the colc authors"
    assert meta["License"] == "MIT"
    classifiers = meta.get_all("Classifier")
    assert "License :: OSI Approved :: MIT License" in classifiers
    assert any(c.startswith("Programming Language :: Python :: 3.1") for c in classifiers)
    urls = dict(u.split(", ", 1) for u in meta.get_all("Project-URL"))
    assert urls["Repository"] == PROJECT["urls"]["Repository"]
    assert meta.get_content_type() == "text/plain" and \
        meta["Description-Content-Type"] == "text/markdown"
    extras = set(meta.get_all("Provides-Extra"))
    assert {"sim", "studio", "all"} <= extras


def test_the_readme_links_are_absolute_on_the_declared_repository():
    base = PROJECT["urls"]["Repository"] + "/blob/main/"
    text = (ROOT / "README.md").read_text()
    links = re.findall(r"\]\(([^)\s]+)\)", text)
    assert links, "the README links the documentation"
    for target in links:
        assert re.match(r"https?://", target), f"relative link {target}: breaks on the index"
        if target.startswith(base):
            assert (ROOT / target[len(base):].split("#")[0]).exists(), target


def test_all_is_every_extra_a_user_may_want():
    extras = PROJECT["optional-dependencies"]
    wanted = {r for name, requirements in extras.items()
              if name not in ("test", "fuzz", "all") for r in requirements}
    assert set(extras["all"]) == wanted


def test_the_sim_extra_simulates_every_shipped_robot():
    """Each simulator of colc's own targets has its Python library in the extra."""
    from commonlang.platform.extras import DISTRIBUTIONS

    sim = " ".join(PROJECT["optional-dependencies"]["sim"])
    assert DISTRIBUTIONS["ev3dev2"] in sim and "matplotlib" in sim
