"""The language server and the robot libraries: `meta` declarations completed from
the installed libraries inside metamethodscollection, and hover and go-to-definition
for metamethods a script calls before declaring them — for the shipped library and
for a third-party one pip-installed by the test."""

from __future__ import annotations

import os

import pytest
from colc_testing import SHIPPED_ROBOTS, foreign_robots
from robot_library_testing import library_env, rover_site

__all__ = ["rover_site"]          # the fixture, imported for the tests below

UNDECLARED = """\
script Demo targets (LegoMindstormsEV3, EV3_1) {
    void loop() {
        ReadSensors();
        MoveForward(100);
    }
}

metamethodscollection {
    meta void ReadSensors();
    meta
}
"""
# the same, complete: it parses, so hover and definition have its index
CALLING = UNDECLARED.replace("    meta\n", "")


def at(text, needle, nth=0, offset=0):
    """0-based (line, character) of the nth occurrence of needle (+ offset)."""
    index = -1
    for _ in range(nth + 1):
        index = text.index(needle, index + 1)
    index += offset
    line = text.count("\n", 0, index)
    return line, index - (text.rfind("\n", 0, index) + 1)


def xml_line(path, needle):
    """0-based line of the first line of a robot file that contains needle."""
    return next(i for i, line in enumerate(path.read_text().splitlines()) if needle in line)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("library-scripts")


def by_label(items):
    return {item.label: item for item in items}


def test_meta_in_the_collection_offers_the_library_declarations(lsp, folder):
    uri = (folder / "Collection.commonlang").as_uri()
    lsp.open(uri, UNDECLARED)
    line, char = at(UNDECLARED, "    meta\n", offset=8)
    items = by_label(lsp.completion(uri, line, char))
    forward = items["meta void MoveForward(int time);"]
    foreign, _ = foreign_robots()        # other installed libraries' kinds, if any

    def implementers(item):
        return [n for n in item.detail.removeprefix("implemented by ").split(", ")
                if n not in foreign]

    assert implementers(forward) == ["LegoMindstormsEV3", "ArduinoShieldBot",
                                     "ESP8266ShieldBot"]
    assert "**LegoMindstormsEV3** (commonlang.platforms.ev3dev.robots; targeted): Drive forward for " \
           "time milliseconds." in forward.documentation.value
    # the typed `meta` is replaced by the whole declaration
    edit = forward.text_edit
    assert edit.new_text == "meta void MoveForward(int time);"
    assert (edit.range.start.line, edit.range.start.character) == (line, 4)
    assert (edit.range.end.line, edit.range.end.character) == (line, char)
    assert forward.filter_text == edit.new_text
    # the targeted robot's metamethods sort first; one it lacks comes later
    assert items["meta int Distance();"].sort_text == "0Distance"
    assert items["meta void LightOn();"].sort_text == "1LightOn"
    assert implementers(items["meta void LightOn();"]) == ["ArduinoShieldBot",
                                                           "ESP8266ShieldBot"]
    # what is declared already is not offered again; keywords still are
    assert "meta void ReadSensors();" not in items
    assert {"meta", "int", "void"} <= set(items)
    lsp.close(uri)


def test_declarations_are_offered_while_the_text_does_not_parse(lsp, folder):
    uri = (folder / "Unclosed.commonlang").as_uri()
    text = "metamethodscollection {\n    meta void Tu"
    lsp.open(uri, text)
    items = by_label(lsp.completion(uri, 1, len("    meta void Tu")))
    turn = items["meta void TurnLeft(int degrees);"]
    assert (turn.text_edit.range.start.character, turn.text_edit.range.end.character) == \
        (4, len("    meta void Tu"))
    lsp.close(uri)


def test_no_declarations_outside_the_collection(lsp, folder):
    uri = (folder / "Outside.commonlang").as_uri()
    lsp.open(uri, UNDECLARED)
    labels = {item.label for item in lsp.completion(uri, *at(UNDECLARED, "MoveForward"))}
    assert not any(label.startswith("meta ") for label in labels)
    lsp.close(uri)


def test_hover_on_a_metamethod_not_declared_yet(lsp, folder):
    uri = (folder / "Hover.commonlang").as_uri()
    lsp.open(uri, CALLING)
    hover = lsp.hover(uri, *at(CALLING, "MoveForward", offset=2)).contents.value
    assert "meta void MoveForward(int time);" in hover
    assert "**ArduinoShieldBot** (commonlang.platforms.arduino.robots): Drive forward for time " \
           "milliseconds." in hover
    assert "Not declared in metamethodscollection yet" in hover
    nothing = CALLING.replace("MoveForward(100)", "Frobnicate(100)")
    lsp.change(uri, nothing)
    hover = lsp.hover(uri, *at(nothing, "Frobnicate")).contents.value
    assert "no robot library implements it" in hover
    lsp.close(uri)


def test_definition_of_a_metamethod_not_declared_yet_goes_to_the_robot_files(lsp, folder):
    uri = (folder / "Definition.commonlang").as_uri()
    lsp.open(uri, CALLING)
    found = lsp.definition(uri, *at(CALLING, "MoveForward"))
    foreign, _ = foreign_robots()        # other installed libraries' kinds, if any
    where = {loc.uri.rsplit("/", 1)[1]: loc.range.start.line for loc in found
             if loc.uri.rsplit("/", 1)[1].removesuffix(".xml") not in foreign}
    library = SHIPPED_ROBOTS
    assert where == {
        name: xml_line(library / name, '<metamethod name="MoveForward">')
        for name in ("LegoMindstormsEV3.xml", "ArduinoShieldBot.xml", "ESP8266ShieldBot.xml")}
    lsp.close(uri)


# ----- a third-party library ---------------------------------------------------------

@pytest.fixture(scope="module")
def library_lsp(lsp, rover_site, tmp_path_factory):
    """A second server whose environment has the demo rover library installed."""
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path_factory.mktemp("lsp-cache")),
               **library_env(rover_site))
    env.pop("COLC_PATH", None)
    session = type(lsp)(env, tmp_path_factory.mktemp("lsp-cwd"))
    yield session
    session.stop()


def test_an_installed_library_is_offered_hovered_and_found(library_lsp, rover_site, folder):
    text = UNDECLARED.replace("MoveForward(100);", "if (Bumped()) { }")
    uri = (folder / "Rover.commonlang").as_uri()
    library_lsp.open(uri, text)
    items = by_label(library_lsp.completion(uri, *at(text, "    meta\n", offset=8)))
    text = text.replace("    meta\n", "")
    assert [d.severity.name for d in library_lsp.change(uri, text)] == ["Error"]  # undeclared
    bumped = items["meta boolean Bumped();"]
    assert bumped.detail == "implemented by DemoRover"
    assert "**DemoRover** (colc_demo_rover): True while the bumper (front & sides) is " \
           "pressed." in bumped.documentation.value
    hover = library_lsp.hover(uri, *at(text, "Bumped"))
    assert hover is not None, "".join(library_lsp.stderr_lines)
    hover = hover.contents.value
    assert "meta boolean Bumped();" in hover
    (found,) = library_lsp.definition(uri, *at(text, "Bumped"))
    kind = rover_site / "colc_demo_rover" / "DemoRover.xml"
    assert found.uri == kind.as_uri()
    assert found.range.start.line == xml_line(kind, '<metamethod name="Bumped"')
    library_lsp.close(uri)
