"""The language server with the Pi plug-in installed: `meta` declarations from the
RaspberryPi kind, hover and go-to-definition into the plug-in's robot file."""

from __future__ import annotations

import importlib.util
import os

import pytest
from pi_testing import TESTS

_spec = importlib.util.spec_from_file_location("editor_fixtures", TESTS / "editor" / "conftest.py")
editor_fixtures = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(editor_fixtures)

SCRIPT = """\
script Ranger targets (RaspberryPi, ExampleRaspberryPiRobot) {
    void loop() {
        ReadSensors();
        if (Distance() < 30) { TurnLeft(90); }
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
def pi_lsp(pi_env, tmp_path_factory):
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path_factory.mktemp("lsp-cache")), **pi_env)
    env.pop("COLC_PATH", None)
    session = editor_fixtures.LspSession(env, tmp_path_factory.mktemp("lsp-cwd"))
    yield session
    session.stop()


def test_the_pi_metamethods_are_offered_hovered_and_found(pi_lsp, pi_site, tmp_path):
    uri = (tmp_path / "Ranger.commonlang").as_uri()
    pi_lsp.open(uri, SCRIPT)
    items = {item.label: item for item in pi_lsp.completion(uri, *at(SCRIPT, "    meta\n", 8))}
    distance = items["meta int Distance();"]
    assert "RaspberryPi" in distance.detail
    assert "**RaspberryPi** (colc_raspberrypi.robots; targeted): Distance in centimetres" \
        in distance.documentation.value
    assert items["meta void MoveForward(int time);"].sort_text == "0MoveForward"
    text = SCRIPT.replace("    meta\n", "")
    pi_lsp.change(uri, text)
    hover = pi_lsp.hover(uri, *at(text, "Distance", 2))
    assert hover is not None, "".join(pi_lsp.stderr_lines)
    assert "meta int Distance();" in hover.contents.value
    assert "Not declared in metamethodscollection yet" in hover.contents.value
    found = pi_lsp.definition(uri, *at(text, "Distance"))
    kind = pi_site / "colc_raspberrypi" / "robots" / "RaspberryPi.xml"
    lines = kind.read_text().splitlines()
    assert kind.as_uri() in {loc.uri for loc in found}
    line = next(loc.range.start.line for loc in found if loc.uri == kind.as_uri())
    assert '<metamethod name="Distance"' in lines[line]
    pi_lsp.close(uri)
