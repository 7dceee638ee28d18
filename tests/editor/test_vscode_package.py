"""The VS Code extension kept in editors/vscode/ is what `colc editor vscode`
writes (its snippets offering colc's own robots, whatever else is installed), and it packages into a .vsix from a clean copy with `npm ci` and `vsce
package` alone: the bundle (esbuild, run by vsce's prepublish step) holds
vscode-languageclient, so the package carries no node_modules.

Regenerate the folder with `COLC_REGENERATE=1 python -m pytest
tests/editor/test_vscode_package.py` (then `npm install` there if package.json's
versions changed, to update package-lock.json)."""

from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
from colc_testing import ROOT

from commonlang.editor.vscode import extension_files

FOLDER = ROOT / "editors" / "vscode"


def test_the_kept_folder_is_what_colc_writes():
    files = extension_files(shipped_only=True)
    if os.environ.get("COLC_REGENERATE"):
        for rel, text in files.items():
            (FOLDER / rel).parent.mkdir(parents=True, exist_ok=True)
            (FOLDER / rel).write_text(text, encoding="utf-8")
    for rel, text in files.items():
        assert (FOLDER / rel).read_text(encoding="utf-8") == text, \
            f"editors/vscode/{rel} is stale: regenerate it (see this module's docstring)"
    assert (FOLDER / "package-lock.json").is_file()


def _npm(*args, cwd):
    npm = shutil.which("npm")
    if npm is None:
        pytest.fail("npm is needed to package the VS Code extension")
    done = subprocess.run([npm, *args], cwd=cwd, capture_output=True, text=True,
                          timeout=600, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    return done


def test_a_clean_copy_packages_with_npm_ci_and_vsce(tmp_path):
    copy = tmp_path / "vscode"
    shutil.copytree(FOLDER, copy, ignore=shutil.ignore_patterns(
        "node_modules", "dist", "*.vsix"))
    _npm("ci", "--no-audit", "--no-fund", cwd=copy)
    _npm("exec", "--", "vsce", "package", "--allow-missing-repository", "-o",
         str(tmp_path / "commonlang.vsix"), cwd=copy)
    names = set(zipfile.ZipFile(tmp_path / "commonlang.vsix").namelist())
    assert {"extension/package.json", "extension/dist/extension.js",
            "extension/syntaxes/commonlang.tmLanguage.json",
            "extension/snippets/commonlang.json"} <= names
    assert not any(n.startswith(("extension/node_modules/", "extension/src/")) for n in names)
    bundle = zipfile.ZipFile(tmp_path / "commonlang.vsix").read(
        "extension/dist/extension.js").decode()
    # the language client is inside; only `vscode` itself is left to VS Code
    assert "textDocument/semanticTokens" in bundle
    assert 'require("vscode")' in bundle
    # the package shipped inside colc was built from these same sources
    from commonlang.editor.vsix import VSIX_PATH

    shipped = zipfile.ZipFile(VSIX_PATH).read("extension/dist/extension.js").decode()
    assert shipped == bundle, "commonlang/editor/commonlang.vsix is stale: " \
                              "python tools/build_vsix.py"
    keep = os.environ.get("COLC_VSIX_DIR")      # CI keeps the package it built
    if keep:
        Path(keep).mkdir(parents=True, exist_ok=True)
        shutil.copy(tmp_path / "commonlang.vsix", Path(keep) / "commonlang.vsix")
