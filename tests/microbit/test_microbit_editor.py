"""The language server with the micro:bit plug-in installed: the Maqueen's
metamethods are offered as `meta` declarations and found in the plug-in's robot
file (the studio and `colc new` read the same installed libraries)."""

from __future__ import annotations

import importlib.util
import os

import pytest
from microbit_testing import TESTS

_spec = importlib.util.spec_from_file_location("editor_fixtures", TESTS / "editor" / "conftest.py")
editor_fixtures = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(editor_fixtures)

SCRIPT = """\
script Liner targets (MicrobitMaqueen, Maqueen1) {
    void loop() {
        ReadSensors();
        if (OnLine()) { TurnLeft(10); }
    }
}

metamethodscollection {
    meta void ReadSensors();
    meta void TurnLeft(int degrees);
    meta
}
"""


def at(text, needle, offset=0):
    index = text.index(needle) + offset
    return text.count("\n", 0, index), index - (text.rfind("\n", 0, index) + 1)


@pytest.fixture(scope="module")
def microbit_lsp(microbit_env, tmp_path_factory):
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path_factory.mktemp("lsp-cache")),
               **microbit_env)
    env.pop("COLC_PATH", None)
    session = editor_fixtures.LspSession(env, tmp_path_factory.mktemp("lsp-cwd"))
    yield session
    session.stop()


def test_the_maqueens_metamethods_are_offered_and_found(microbit_lsp, microbit_site,
                                                        tmp_path):
    uri = (tmp_path / "Liner.commonlang").as_uri()
    microbit_lsp.open(uri, SCRIPT)
    items = {item.label: item for item in microbit_lsp.completion(uri,
                                                                   *at(SCRIPT, "    meta\n", 8))}
    on_line = items["meta boolean OnLine();"]
    assert "MicrobitMaqueen" in on_line.detail
    assert "RadioSend" in " ".join(items)
    text = SCRIPT.replace("    meta\n", "")
    microbit_lsp.change(uri, text)
    found = microbit_lsp.definition(uri, *at(text, "OnLine"))
    kind = microbit_site / "colc_microbit" / "robots" / "MicrobitMaqueen.xml"
    assert kind.as_uri() in {loc.uri for loc in found}
    line = next(loc.range.start.line for loc in found if loc.uri == kind.as_uri())
    assert '<metamethod name="OnLine"' in kind.read_text().splitlines()[line]
    microbit_lsp.close(uri)


def test_the_studio_palette_has_the_maqueen(microbit_env, tmp_path):
    # the studio's palette, in a process that sees the plug-in
    import json
    import subprocess
    import sys

    code = ("import json, sys, pathlib\nfrom commonlang.studio.palette import palette\n"
            "print(json.dumps(palette(pathlib.Path(sys.argv[1]))))\n")
    (tmp_path / "Liner.commonlang").write_text(SCRIPT.replace("    meta\n", ""))
    done = subprocess.run([sys.executable, "-c", code, str(tmp_path / "Liner.commonlang")],
                          capture_output=True, text=True, env=dict(os.environ, **microbit_env))
    assert done.returncode == 0, done.stderr
    found = json.loads(done.stdout)
    assert found["configurations"]["Maqueen1"] == "MicrobitMaqueen"
    assert {"OnLine", "RadioSend", "GoTo"} <= set(found["kinds"]["MicrobitMaqueen"])
    on_line = next(m for m in found["metamethods"] if m["name"] == "OnLine")
    assert on_line["kinds"] == ["MicrobitMaqueen"] and on_line["returns"] == "boolean"
