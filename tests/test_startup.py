"""Start-up: a command loads only what it needs, and the entry-point scan kept in
colc's cache folder is used only while the installed distributions are the same."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest
from colc_testing import ROOT

HEAVY = ("jinja2", "textx", "lxml")

_LOADED = f"""
import sys
from commonlang.cli.main import main
status = main(sys.argv[1:])
heavy = sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r}))
print("LOADED", *heavy)
"""


def loaded(*argv, env=None):
    """The heavy packages a colc command imports (in a fresh interpreter)."""
    done = subprocess.run([sys.executable, "-c", _LOADED, *map(str, argv)], check=False,
                          capture_output=True, text=True, env=env, timeout=120)
    line = next(x for x in done.stdout.splitlines() if x.startswith("LOADED"))
    return set(line.split()[1:])


def test_version_loads_no_compiler_package():
    assert loaded("--version") == set()


def test_build_loads_no_textx_and_jinja_only_to_render(tmp_path):
    assert loaded("build", ROOT / "examples" / "MyScript.commonlang", "-o", tmp_path) == \
        {"jinja2", "lxml"}


def test_the_language_servers_checks_load_no_template_engine():
    """What the language server runs on every edit renders no template."""
    done = subprocess.run([sys.executable, "-c", f"""
import sys
from commonlang.editor.analysis import analyse
text = open({str(ROOT / "examples" / "MyScript.commonlang")!r}).read()
assert analyse({str(ROOT / "examples" / "MyScript.commonlang")!r}, text).parsed
print(sorted({{m.split('.')[0] for m in sys.modules}} & {{"jinja2", "textx"}}))
"""], check=True, capture_output=True, text=True, timeout=120)
    assert done.stdout.strip() == "[]"


# ----- the entry-point cache ---------------------------------------------------------

COMMAND = '''
def register(sub):
    sub.add_parser("hello").set_defaults(func=lambda args, console: print({text!r}))
'''


def _install(site, version):
    info = site / f"hello_colc-{version}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: hello-colc\n"
                                   f"Version: {version}\n")
    (info / "entry_points.txt").write_text("[colc.commands]\nhello = hello_colc\n")
    return info


@pytest.fixture
def site(tmp_path):
    folder = tmp_path / "site"
    folder.mkdir()
    (folder / "hello_colc.py").write_text(COMMAND.format(text="hello from a plug-in"))
    (folder / "hello_cached.py").write_text(COMMAND.format(text="hello from the cache"))
    return folder


def _colc(site, cache, *argv):
    colc = shutil.which("colc")
    if colc is None:
        pytest.fail("the colc command is not installed (pip install .)")
    env = dict(os.environ, PYTHONPATH=str(site), XDG_CACHE_HOME=str(cache))
    return subprocess.run([colc, *argv], check=False, capture_output=True, text=True,
                          env=env, cwd=site, timeout=120)


def test_the_entry_point_cache_is_used_until_a_distribution_changes(site, tmp_path):
    cache = tmp_path / "cache"
    info = _install(site, "1.0")
    done = _colc(site, cache, "hello")
    assert (done.returncode, done.stdout) == (0, "hello from a plug-in\n"), done.stderr
    [kept] = (cache / "colc").glob("entry-points-*.json")
    data = json.loads(kept.read_text())
    [scan] = data["scans"]
    commands = scan["groups"]["colc.commands"]
    assert ["hello", "hello_colc", "hello-colc 1.0"] in commands
    # the cache is what the next start reads: pointed elsewhere, it is obeyed
    for entry in commands:
        if entry[0] == "hello":
            entry[1] = "hello_cached"
    kept.write_text(json.dumps(data))
    assert _colc(site, cache, "hello").stdout == "hello from the cache\n"
    # uninstalled (its module left behind): the cache is stale and not used
    shutil.rmtree(info)
    done = _colc(site, cache, "hello")
    assert done.returncode == 2 and "unknown command 'hello'" in done.stderr
    # installed again, another version: found again
    _install(site, "2.0")
    done = _colc(site, cache, "hello")
    assert (done.returncode, done.stdout) == (0, "hello from a plug-in\n"), done.stderr
    scans = json.loads(kept.read_text())["scans"]
    assert ["hello", "hello_colc", "hello-colc 2.0"] in scans[0]["groups"]["colc.commands"]
    # (the stale scans are kept beside it, never used: their keys are another's)
    assert len(scans) == 3


@pytest.mark.parametrize("content", ["", "{", "[]", '{"scans": 1}', '{"scans": [1]}',
                                     '{"scans": [{"key": null, "groups": {}}]}'])
def test_an_unreadable_cache_is_not_used(site, tmp_path, content):
    cache = tmp_path / "cache"
    _install(site, "1.0")
    (cache / "colc").mkdir(parents=True)
    _colc(site, cache, "hello")             # (the file it would use, written once)
    [kept] = (cache / "colc").glob("entry-points-*.json")
    kept.write_text(content)
    done = _colc(site, cache, "hello")
    assert (done.returncode, done.stdout) == (0, "hello from a plug-in\n"), done.stderr


def test_the_key_changes_with_what_is_installed(tmp_path, monkeypatch):
    from commonlang import plugins

    monkeypatch.syspath_prepend(str(tmp_path))
    before = plugins.installation_key()
    info = _install(tmp_path, "1.0")
    installed = plugins.installation_key()
    assert installed != before
    (info / "entry_points.txt").write_text("[colc.commands]\nother = hello_colc\n")
    os.utime(info / "entry_points.txt", ns=(1, 1))
    assert plugins.installation_key() not in (before, installed)
    shutil.rmtree(info)
    assert plugins.installation_key() == before
