"""The page's bundle shipped in commonlang/studio/static is what studio/web builds:
`npm ci` (the versions package-lock.json pins) and `npm run build`, here into a
scratch folder, must give the committed files byte for byte. After a change to
studio/web, run `cd studio/web && npm ci && npm run build` and commit the result."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from colc_testing import ROOT

WEB = ROOT / "studio" / "web"
STATIC = ROOT / "commonlang" / "studio" / "static"


def files(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_the_committed_bundle_is_what_the_sources_build(tmp_path):
    npm, node = shutil.which("npm"), shutil.which("node")
    if npm is None or node is None:
        pytest.fail("building the studio's page needs node and npm (node 20)")
    web = tmp_path / "web"
    shutil.copytree(WEB, web, ignore=shutil.ignore_patterns("node_modules"))
    installed = subprocess.run([npm, "ci", "--no-audit", "--no-fund", "--ignore-scripts"],
                               cwd=web, capture_output=True, text=True, timeout=600)
    assert installed.returncode == 0, installed.stdout + installed.stderr
    # esbuild's own binary comes in a registry package; its install script only
    # checks it, so it runs here explicitly
    checked = subprocess.run([node, "node_modules/esbuild/install.js"], cwd=web,
                             capture_output=True, text=True, timeout=120)
    assert checked.returncode == 0, checked.stderr
    out = tmp_path / "static"
    built = subprocess.run([node, "build.mjs", str(out)], cwd=web, capture_output=True,
                           text=True, timeout=300)
    assert built.returncode == 0, built.stdout + built.stderr
    fresh, committed = files(out), files(STATIC)
    assert sorted(fresh) == sorted(committed)
    stale = [name for name in fresh if fresh[name] != committed[name]]
    assert stale == [], (f"commonlang/studio/static is out of date ({stale}): run "
                         "`cd studio/web && npm ci && npm run build` and commit it")


def test_the_page_names_only_its_own_assets():
    """Offline: the page loads nothing from another host."""
    page = (STATIC / "index.html").read_text(encoding="utf-8")
    assert "http://" not in page and "https://" not in page and "//" not in page
    bundle = (STATIC / "studio.js").read_text(encoding="utf-8")
    assert "blockly-demo.appspot.com/static/media" not in bundle or \
        'media:"static/media/"' in bundle
