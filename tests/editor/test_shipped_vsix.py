"""The VS Code extension package shipped inside colc (commonlang/editor/commonlang.vsix,
built by tools/build_vsix.py with the real vsce): a well-formed VSIX that holds
exactly what `colc editor vscode` writes today, and `colc editor vscode --install`
hands it to VS Code's command line. Checked without VS Code: the package is an
Open Packaging Conventions zip, read here with zipfile and lxml; VS Code itself is
a stand-in script (it cannot be installed here)."""

from __future__ import annotations

import os
import sys
import zipfile
from pathlib import Path, PurePosixPath

import pytest
from colc_testing import run_colc
from lxml import etree

from commonlang import __version__
from commonlang.editor.vscode import VSCODE_ENGINE, extension_files
from commonlang.editor.vsix import VSIX_PATH

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

VSX = "{http://schemas.microsoft.com/developer/vsx-schema/2011}"
CONTENT_TYPES = "{http://schemas.openxmlformats.org/package/2006/content-types}"
# what vsce renames; src/ is bundled into dist/extension.js, the rest is for git and npm
RENAMED = {"README.md": "readme.md", "LICENSE": "LICENSE.txt"}
NOT_SHIPPED = ("src/", ".vscodeignore", ".gitignore", "package-lock.json")


@pytest.fixture(scope="module")
def vsix():
    assert VSIX_PATH.is_file(), "build it: python tools/build_vsix.py"
    with zipfile.ZipFile(VSIX_PATH) as package:
        yield package


def test_it_is_an_opc_package_every_file_of_which_has_a_content_type(vsix):
    names = vsix.namelist()
    assert "extension.vsixmanifest" in names and "[Content_Types].xml" in names
    types = etree.fromstring(vsix.read("[Content_Types].xml"))
    assert types.tag == f"{CONTENT_TYPES}Types"
    defaults = {d.get("Extension").lower().lstrip(".")
                for d in types.iter(f"{CONTENT_TYPES}Default")}
    for name in names:
        if name != "[Content_Types].xml" and not name.endswith("/"):
            suffix = PurePosixPath(name).suffix.lstrip(".").lower()
            assert suffix in defaults, f"{name}: no content type for .{suffix}"
    assert all(n.startswith("extension/") for n in names
               if n not in ("extension.vsixmanifest", "[Content_Types].xml"))


def test_its_manifest_names_this_colc_and_every_asset_is_inside(vsix):
    manifest = etree.fromstring(vsix.read("extension.vsixmanifest"))
    identity = manifest.find(f"{VSX}Metadata/{VSX}Identity")
    assert (identity.get("Id"), identity.get("Publisher"), identity.get("Version")) == \
        ("commonlang", "commonlang", __version__)
    engine = {p.get("Id"): p.get("Value") for p in manifest.iter(f"{VSX}Property")}
    assert engine["Microsoft.VisualStudio.Code.Engine"] == VSCODE_ENGINE
    assets = [a.get("Path") for a in manifest.iter(f"{VSX}Asset")]
    assert "extension/package.json" in assets
    assert all(path in vsix.namelist() for path in assets)


def test_it_holds_what_colc_editor_vscode_writes_today(vsix):
    """Stale after a change to the extension: rebuild with tools/build_vsix.py."""
    for rel, text in extension_files().items():
        if rel.startswith(NOT_SHIPPED):
            continue
        name = f"extension/{RENAMED.get(rel, rel)}"
        assert vsix.read(name).decode("utf-8") == text, \
            f"{name} differs from `colc editor vscode`: python tools/build_vsix.py"
    assert not any(n.startswith(("extension/node_modules/", "extension/src/"))
                   for n in vsix.namelist())


def test_its_bundle_holds_the_language_client_and_the_commands(vsix):
    bundle = vsix.read("extension/dist/extension.js").decode()
    assert "textDocument/semanticTokens" in bundle      # vscode-languageclient is inside
    assert 'require("vscode")' in bundle
    for command in ("commonlang.build", "commonlang.flash", "commonlang.simulate",
                    "commonlang.serialMonitor"):
        assert command in bundle


def test_the_wheel_declares_it_as_package_data():
    from colc_testing import ROOT

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "*.vsix" in config["tool"]["setuptools"]["package-data"]["commonlang.editor"]


def test_install_hands_it_to_vs_codes_command_line(tmp_path):
    # a stand-in for VS Code's `code` launcher: records what it is asked to do
    code = tmp_path / "bin" / "code"
    code.parent.mkdir()
    code.write_text(f'#!/bin/sh\necho "$@" > {tmp_path / "asked"}\n')
    code.chmod(0o755)
    path = f"{code.parent}{os.pathsep}{os.environ['PATH']}"
    done = run_colc("editor", "vscode", "--install", env={"PATH": path})
    assert done.returncode == 0, done.stderr
    asked = (tmp_path / "asked").read_text().split()
    assert asked[0] == "--install-extension" and Path(asked[1]) == VSIX_PATH.resolve()
    assert "installed the CommonLang extension" in done.stdout


def test_install_without_vs_code_says_where_the_package_is(tmp_path):
    done = run_colc("editor", "vscode", "--install", "--code", "no-such-code")
    assert done.returncode == 2
    assert "VS Code's command line (no-such-code) is not on PATH; install " \
           f"{VSIX_PATH}" in done.stderr
    assert "Traceback" not in done.stderr
