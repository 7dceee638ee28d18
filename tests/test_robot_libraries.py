"""Robot libraries as plug-ins: a third-party library, made here as a package with
its own pyproject.toml and `colc.robots` entry point and pip-installed, works in
`colc build`, `colc sim`, `colc robots` and `colc doc` with no change to colc; two
libraries defining one name are an error naming both; the doc site is checked for
content, for links that resolve, and its search box is run in node."""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import pytest
from colc_testing import ROOT, foreign_robots, run_colc
from robot_library_testing import (ROVER_KIND, ROVER_SCRIPT, library_env, pip_install,
                                   rover_site, write_library)

__all__ = ["rover_site"]          # the fixture, imported for the tests below

WHISKER = ROOT / "examples" / "scenarios" / "whisker.toml"
MYSCRIPT = ROOT / "examples" / "MyScript.commonlang"


@pytest.fixture
def rover_script(tmp_path):
    path = tmp_path / "scripts" / "Rover.commonlang"
    path.parent.mkdir()
    path.write_text(ROVER_SCRIPT)
    return path


@pytest.fixture(scope="module")
def other_rover_site(tmp_path_factory):
    """A second library that defines DemoRover too."""
    root = tmp_path_factory.mktemp("other-rover-library")
    source = write_library(root / "src", "colc-other-rover", "colc_other_rover",
                           {"DemoRover.xml": ROVER_KIND.replace("Demo rover", "Other rover")})
    return pip_install(source, root / "site")


# ----- build and sim ---------------------------------------------------------------

def test_build_uses_the_installed_library(rover_site, rover_script, tmp_path):
    out = tmp_path / "out"
    done = run_colc("build", rover_script, "-o", out, "-v", env=library_env(rover_site))
    assert done.returncode == 0, done.stderr
    assert f"robot kind 'DemoRover': {rover_site}/colc_demo_rover/DemoRover.xml" in done.stderr
    program = (out / "DemoRover" / "RoverDemoRover1.py").read_text()
    assert 'RIGHT_MOTOR_PORT = "outD"' in program
    assert "rover_drive(ROVER_SPEED, ROVER_SPEED, time)" in program


def test_without_the_library_the_robot_is_not_found(rover_script, tmp_path):
    done = run_colc("build", rover_script, "-o", tmp_path / "out")
    assert done.returncode == 1
    assert "error[E0401]: robot kind 'DemoRover' not found (no DemoRover.xml in" in done.stderr
    # (other installed libraries, the Pi plug-in's, may be listed beside colc's own)
    libraries = done.stderr.split("the installed robot libraries (")[1].split(")")[0]
    assert {"commonlang.platforms.arduino.robots",
            "commonlang.platforms.ev3dev.robots"} <= set(libraries.split(", "))
    assert "pip install the robot library that has it" in done.stderr


def test_sim_runs_the_installed_robot(rover_site, rover_script):
    done = run_colc("sim", rover_script, "--scenario", WHISKER, "--duration", "2s",
                    env=library_env(rover_site))
    assert done.returncode == 0, done.stderr
    lines = [line.strip() for line in done.stdout.splitlines()]
    assert lines[0].startswith("colc sim: DemoRover1 (DemoRover): 2.000 s simulated")
    bump = next(i for i, line in enumerate(lines) if line.endswith("input bump true (in2 TOUCH)"))
    # (each line: the time and its unit, then the event)
    after = [line.split(" ms ", 1)[1] for line in lines[bump + 1:] if " meta " in f" {line}"]
    assert after[:3] == ['meta Bumped', 'meta Log "bump"', "meta TurnLeft 90"]
    assert "meta MoveForward 200" in lines[2]


# ----- colc robots -----------------------------------------------------------------

def test_robots_lists_every_installed_kind_and_configuration(rover_site):
    done = run_colc("robots", env=library_env(rover_site))
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert re.search(r"^  colc_demo_rover  \(colc-demo-rover 1\.0; .*colc_demo_rover\)$", out,
                     re.MULTILINE)
    assert re.search(r"^  commonlang\.platforms\.arduino\.robots  \(colc [0-9.]+; ", out,
                     re.MULTILINE)
    assert "robot kind DemoRover  (target python_ev3; from colc_demo_rover)" in out
    assert "robot kind ArduinoShieldBot  (target arduino, board uno; from " \
           "commonlang.platforms.arduino.robots)" in out
    kind = out.split("robot kind DemoRover ")[1].split("\n\n")[0]
    assert re.search(r"^    boolean Bumped\(\) +True while the bumper \(front & sides\) is "
                     r"pressed\.$", kind, re.MULTILINE)
    assert "    void MoveForward(int time)  Roll forward for time milliseconds." in kind
    assert "    ROVER_NAME (string, default rover)  What the rover calls itself" in kind
    assert "  configurations: DemoRover1" in kind
    assert "robot configuration DemoRover1  (of DemoRover; from colc_demo_rover)" in out
    assert "BUMPER_PORT = in2" in out
    # and nothing of it without the install
    assert "DemoRover" not in run_colc("robots").stdout


def test_robots_script_gives_the_capability_matrix(rover_site, rover_script):
    done = run_colc("robots", "--script", rover_script, env=library_env(rover_site))
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    _, foreign = foreign_robots()        # other installed libraries' columns, if any
    assert lines[0] == "Rover.commonlang: 4 of 4 declared metamethods called; " \
                       f"{4 + len(foreign)} robot configurations"
    header = lines[2].split()
    kept = [i for i, name in enumerate(header) if name not in foreign]
    assert [header[i] for i in kept] == ["metamethod", "DemoRover1", "EV3_1", "ShieldBot1",
                                         "ShieldBotWiFi1"]
    rows = {line.rsplit(")", 1)[0] + ")": [line.rsplit(")", 1)[1].split()[i - 1]
                                           for i in kept[1:]] for line in lines[3:7]}
    assert rows["boolean Bumped()"] == ["yes", "-", "-", "-"]
    assert rows["void MoveForward(int time)"] == ["yes", "yes", "yes", "yes"]
    assert "DemoRover1 (DemoRover, from colc_demo_rover, targeted by the script): runs all " \
           "of it" in lines
    # (a verdict longer than the line width goes on over indented lines)
    verdicts = "\n".join(lines).replace("\n    ", " ")
    assert "EV3_1 (LegoMindstormsEV3, from commonlang.platforms.ev3dev.robots): runs it " \
           "without Bumped (gives false)" in verdicts.splitlines()


def test_robots_script_names_a_signature_a_robot_cannot_take(rover_site, rover_script):
    text = ROVER_SCRIPT.replace("meta void TurnLeft(int degrees);",
                                "meta void TurnLeft(int degrees, int speed);")
    text = text.replace("TurnLeft(90)", "TurnLeft(90, 5)")
    text = text.replace("meta void Log(string text);\n",
                        "meta void Log(string text);\n    meta void Beep();\n")
    rover_script.write_text(text)
    done = run_colc("robots", "--script", rover_script, env=library_env(rover_site))
    assert done.returncode == 0, done.stderr
    assert "void Beep()  (not called)" in done.stdout
    row = next(line for line in done.stdout.splitlines() if line.startswith("void TurnLeft"))
    assert row.split()[-4:] == ["differs"] * 4
    assert "DemoRover1 (DemoRover, from colc_demo_rover, targeted by the script): cannot run " \
           "it: implements 'void TurnLeft(int)' where the script declares 'void TurnLeft(int, " \
           "int)'" in " ".join(done.stdout.split())


def test_robots_script_with_errors_is_an_input_error(tmp_path):
    broken = tmp_path / "Broken.commonlang"
    broken.write_text(MYSCRIPT.read_text().replace("ReadSensors();", "ReadSensorz();", 1))
    done = run_colc("robots", "--script", broken)
    assert done.returncode == 1
    assert "error[E0202]: unknown metamethod 'ReadSensorz'" in done.stderr
    assert run_colc("robots", "--script", tmp_path / "missing.commonlang").returncode == 1


# ----- two libraries, one name -----------------------------------------------------

def test_a_name_two_installed_libraries_define_is_an_error_naming_both(
        rover_site, other_rover_site, rover_script, tmp_path):
    env = library_env(rover_site, other_rover_site)
    done = run_colc("build", rover_script, "-o", tmp_path / "out", env=env)
    assert done.returncode == 1
    first = f"colc_demo_rover of colc-demo-rover 1.0 ({rover_site}/colc_demo_rover/DemoRover.xml)"
    second = f"colc_other_rover of colc-other-rover 1.0 " \
             f"({other_rover_site}/colc_other_rover/DemoRover.xml)"
    assert f"Rover.commonlang:1:23: error[E0403]: robot kind 'DemoRover' is defined by " \
           f"more than one installed robot library: {first} and {second}" in done.stderr
    assert "pip uninstall one of them (colc-demo-rover, colc-other-rover)" in done.stderr
    assert not (tmp_path / "out").exists()
    # the configuration is defined once: only the kind is reported
    assert "DemoRover1'" not in done.stderr
    listed = run_colc("robots", env=env)
    assert listed.returncode == 1
    assert f"error[E0403]: robot kind 'DemoRover' is defined by more than one installed robot " \
           f"library: {first} and {second}" in listed.stderr
    doc = run_colc("doc", "-o", tmp_path / "site", env=env)
    assert doc.returncode == 1 and not (tmp_path / "site").exists()
    # a file next to the script is chosen on purpose: no error
    shutil.copy(rover_site / "colc_demo_rover" / "DemoRover.xml", rover_script.parent)
    done = run_colc("build", rover_script, "-o", tmp_path / "out", env=env)
    assert done.returncode == 0, done.stderr


def test_an_entry_point_naming_no_package_is_a_warning(tmp_path):
    source = write_library(tmp_path / "src", "colc-hollow", "colc_hollow", {})
    # the entry point names a package the distribution does not have
    pyproject = source / "pyproject.toml"
    pyproject.write_text(pyproject.read_text().replace('colc-hollow = "colc_hollow"',
                                                       'colc-hollow = "colc_gone"'))
    site = pip_install(source, tmp_path / "site")
    done = run_colc("robots", env=library_env(site))
    assert done.returncode == 0
    assert "warning[W0402]: robot library entry point 'colc-hollow = colc_gone' of " \
           "colc-hollow 1.0: package 'colc_gone' is not installed" in done.stderr
    assert run_colc("check", MYSCRIPT, env=library_env(site)).returncode == 0


# ----- colc doc --------------------------------------------------------------------

@pytest.fixture(scope="module")
def site(rover_site, tmp_path_factory):
    folder = tmp_path_factory.mktemp("doc") / "site"
    done = run_colc("doc", "-o", folder, env=library_env(rover_site))
    assert done.returncode == 0, done.stderr
    kinds, configurations = foreign_robots()
    assert done.stdout.startswith(f"colc: wrote {10 + len(kinds) + len(configurations)} "
                                  "pages to ")
    return folder


def test_doc_writes_a_page_per_kind_and_configuration(site):
    kinds, configurations = foreign_robots()
    others = {f"kind-{n}.html" for n in kinds} | {f"configuration-{n}.html"
                                                  for n in configurations}
    names = sorted(p.name for p in site.iterdir() if p.name not in others)
    assert names == ["configuration-DemoRover1.html", "configuration-EV3_1.html",
                     "configuration-ShieldBot1.html", "configuration-ShieldBotWiFi1.html",
                     "index.html", "kind-ArduinoShieldBot.html", "kind-DemoRover.html",
                     "kind-ESP8266ShieldBot.html", "kind-LegoMindstormsEV3.html",
                     "metamethods.html"]
    index = (site / "index.html").read_text()
    assert '<a href="kind-DemoRover.html">DemoRover</a>' in index
    assert "<code>colc_demo_rover</code>" in index and "colc-demo-rover 1.0" in index


def test_doc_kind_page_has_signatures_docs_bodies_parameters_escaped(site):
    page = (site / "kind-DemoRover.html").read_text()
    assert '<section class="metamethod" id="meta-Bumped">' in page
    assert "<code>meta boolean Bumped();</code>" in page
    # autoescape: the doc's & and the helper's < are text
    assert "<p>True while the bumper (front &amp; sides) is pressed.</p>" in page
    assert "    while monotonic() &lt; end:\n" in page
    assert "monotonic() < end" not in page and "front & sides" not in page
    assert "<pre><code>global _touch\nif _touch is None:\n" in page
    assert "<pre><code>rover_drive(ROVER_SPEED, ROVER_SPEED, time)</code></pre>" in page
    assert '<tr id="param-ROVER_NAME"><td><code>ROVER_NAME</code></td><td>string</td>' in page
    assert '<a href="configuration-DemoRover1.html">DemoRover1</a>' in page


def test_doc_configuration_page_has_ports_and_calibration(site):
    page = (site / "configuration-DemoRover1.html").read_text()
    ports = page.split("<h2>Ports</h2>")[1].split("</table>")[0]
    assert re.findall(r'id="assign-(\w+)"', ports) == ["LEFT_MOTOR_PORT", "RIGHT_MOTOR_PORT",
                                                        "BUMPER_PORT"]
    assert "<td><code>in2</code></td>" in ports
    calibration = page.split("<h2>Calibration and settings</h2>")[1].split("</table>")[0]
    assert re.findall(r'id="assign-(\w+)"', calibration) == ["ROVER_SPEED", "MS_PER_DEGREE"]
    pins = (site / "configuration-ShieldBot1.html").read_text().split("<h2>Pins</h2>")[1]
    assert 'id="assign-LEFT_WHISKER_PIN"' in pins.split("</table>")[0]


def test_doc_metamethod_table_says_which_robot_implements_what(site):
    from lxml import html

    tree = html.fromstring((site / "metamethods.html").read_text())
    foreign, foreign_configurations = foreign_robots()   # other installed libraries'
    every_kind = [a.text for a in tree.xpath("//tr[1]/th/a[not(@class)]")]
    kinds = [k for k in every_kind if k not in foreign]
    assert kinds == ["ArduinoShieldBot", "DemoRover", "ESP8266ShieldBot", "LegoMindstormsEV3"]
    # under each kind, its configurations
    assert [a.text for a in tree.xpath("//tr[1]/th/a[@class]")
            if a.text not in foreign_configurations] == [
        "ShieldBot1", "DemoRover1", "ShieldBotWiFi1", "EV3_1"]
    kept = [0] + [i + 1 for i, k in enumerate(every_kind) if k not in foreign]

    def row(name):
        cells = tree.xpath(f'//tr[@id="meta-{name}"]/td')
        texts = [cell.text_content().strip() for cell in cells]
        return [texts[i] for i in kept if i < len(texts)]

    assert row("Bumped") == ["boolean Bumped()", "–", "yes", "–", "–"]
    assert row("LightOn") == ["void LightOn()", "yes", "–", "yes", "–"]
    assert row("MoveForward")[1:] == ["yes"] * 4


def test_doc_links_resolve_within_the_site(site):
    from lxml import html

    ids = {page.name: set(html.fromstring(page.read_text()).xpath("//@id"))
           for page in site.glob("*.html")}
    checked = 0
    for page in site.glob("*.html"):
        for href in html.fromstring(page.read_text()).xpath("//a/@href"):
            target, _, anchor = href.partition("#")
            target = target or page.name
            assert target in ids, f"{page.name}: {href}"
            assert not anchor or anchor in ids[target], f"{page.name}: {href}"
            checked += 1
    assert checked > 150


# A DOM just big enough for the search script: elements by id, createElement,
# textContent (setting it clears the children), input events.
SEARCH_HARNESS = r"""
const fs = require("fs");
const [script, query] = JSON.parse(fs.readFileSync(0, "utf8"));
class Node {
  constructor(tag) { this.tag = tag; this.children = []; this._text = ""; this.listeners = {};
                     this.value = ""; }
  get textContent() { return this._text + this.children.map(c => c.textContent).join(""); }
  set textContent(text) { this._text = text; this.children = []; }
  appendChild(child) { this.children.push(child); }
  addEventListener(type, f) { this.listeners[type] = f; }
}
const page = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
const elements = {"search": new Node("input"), "search-results": new Node("ul"),
                  "search-index": new Node("script")};
elements["search-index"].textContent = page.index;
global.document = {getElementById: id => elements[id], createElement: tag => new Node(tag),
                   createTextNode: text => { const n = new Node("#text"); n.textContent = text;
                                             return n; }};
global.window = {location: {search: ""}};
eval(script);
elements.search.value = query;
elements.search.listeners.input();
console.log(JSON.stringify(elements["search-results"].children.map(
  item => ({href: item.children.length ? item.children[0].href : null,
           text: item.textContent}))));
"""


def test_doc_search_box_finds_metamethods_and_robots(site, tmp_path):
    node = shutil.which("node")
    if node is None:
        pytest.fail("node is needed to run the doc site's search script")
    page = (site / "kind-DemoRover.html").read_text()
    index = re.search(r'<script type="application/json" id="search-index">(.*?)</script>',
                      page, re.DOTALL).group(1)
    script = re.search(r"<script>\n(.*?)</script>", page, re.DOTALL).group(1)
    data = tmp_path / "page.json"
    data.write_text(json.dumps({"index": index}))
    harness = tmp_path / "harness.js"
    harness.write_text(SEARCH_HARNESS)

    def search(query):
        done = subprocess.run([node, str(harness), str(data)], input=json.dumps([script, query]),
                              capture_output=True, text=True, timeout=30)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    hits = search("bumper PRESSED")
    assert {"href": "kind-DemoRover.html#meta-Bumped",
            "text": "boolean Bumped() — DemoRover: True while the bumper (front & sides) is "
                    "pressed."} in hits
    assert all("bumper" in hit["text"].lower() for hit in hits)
    assert [hit["href"] for hit in search("in2 DemoRover1")] == [
        "configuration-DemoRover1.html", "configuration-DemoRover1.html#assign-BUMPER_PORT"]
    assert search("no such thing at all") == [
        {"href": None, "text": "nothing found for \u201cno such thing at all\u201d"}]
    assert search("   ") == []


def test_doc_output_must_be_a_folder(tmp_path):
    (tmp_path / "file").write_text("x")
    done = run_colc("doc", "-o", tmp_path / "file")
    assert done.returncode == 2 and "exists and is not a folder" in done.stderr
