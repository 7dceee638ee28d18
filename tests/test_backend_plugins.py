"""A third-party back end as a real package: docs/plugins.md's colc-node (a
JavaScript back end, a Node.js target and a robot of it), read from the page,
pip-installed into a folder of its own (robot_library_testing.pip_install) and used
by colc's own commands through PYTHONPATH, with no change to colc.

The proof that a language written from the docs alone is a real target: CommonLang's
expression-semantics program (tests/fixtures/semantics) runs with the real `node`
and prints exactly what tests/test_semantics.py's specification says, line by line.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest
from colc_testing import FIXTURES, ROOT, run_colc
from robot_library_testing import library_env, pip_install
from test_semantics import EXPECTED

GUIDE = ROOT / "docs" / "plugins.md"
_FILE = re.compile(r"^`([\w./-]+)`[^\n]*(?:\n[^\n]+)*\n\n```[a-z]*\n(.*?)^```",
                   re.MULTILINE | re.DOTALL)
PAIR = "(NodeKind, NodeBot)"


def guide_package() -> dict:
    """{path: text} of the colc-node package shown in docs/plugins.md."""
    return {path: text for path, text in _FILE.findall(GUIDE.read_text())
            if path == "pyproject.toml" or path.startswith("colc_node/")}


def test_the_guides_package_imports_only_the_sdk():
    # what docs/plugins.md teaches a plug-in author to build on: commonlang.platform
    imports = [line.split()[1] for text in guide_package().values()
               for line in text.splitlines() if line.startswith(("from ", "import "))]
    colc = [module for module in imports if module.split(".")[0] == "commonlang"]
    assert colc and all(m == "commonlang.platform" or m.startswith("commonlang.platform.")
                        for m in colc), colc


@pytest.fixture(scope="module")
def node_site(tmp_path_factory):
    root = tmp_path_factory.mktemp("node-backend")
    source = root / "src" / "colc-node"
    files = guide_package()
    assert {"pyproject.toml", "colc_node/backend.py", "colc_node/node_js/target.toml",
            "colc_node/node_js/program.js.jinja", "colc_node/NodeKind.xml"} <= set(files)
    for path, text in files.items():
        (source / path).parent.mkdir(parents=True, exist_ok=True)
        (source / path).write_text(text)
    return pip_install(source, root / "site")


@pytest.fixture(scope="module")
def node():
    exe = shutil.which("node")
    if exe is None:
        pytest.fail("node (Node.js) is needed to run the JavaScript programs")
    return exe


def retargeted(tmp_path, source: Path, name=None) -> Path:
    """A copy of a script whose target pairs are replaced by (NodeKind, NodeBot)."""
    text = re.sub(r"targets \([^{]*\{", f"targets {PAIR} {{", source.read_text(), count=1)
    script = tmp_path / (name or source.name)
    script.write_text(text)
    return script


def test_colc_robots_lists_the_robot_of_the_new_target(node_site):
    listed = run_colc("robots", env=library_env(node_site))
    assert listed.returncode == 0, listed.stderr
    assert "NodeKind" in listed.stdout and "NodeBot" in listed.stdout
    assert "colc_node" in listed.stdout
    assert "node_js  back end javascript, deployer none, simulator none; from colc_node" \
        in listed.stdout


def test_the_semantics_program_runs_in_node_as_specified(node_site, node, tmp_path):
    script = retargeted(tmp_path, FIXTURES / "semantics" / "Semantics.commonlang")
    built = run_colc("build", script, "-o", tmp_path / "out", env=library_env(node_site))
    assert built.returncode == 0, built.stderr
    program = tmp_path / "out" / "NodeKind" / "SemanticsNodeBot.js"
    assert program.is_file()
    ran = subprocess.run([node, str(program)], capture_output=True, text=True, timeout=60)
    assert ran.returncode == 0, ran.stderr
    got = ran.stdout.splitlines()
    expected = [line for _, line in EXPECTED]
    mismatches = [(rule, want, have) for (rule, want), have in zip(EXPECTED, got)
                  if want != have]
    assert not mismatches and len(got) == len(expected), (mismatches, len(got))


def test_a_zero_divisor_faults_with_the_script_line(node_site, node, tmp_path):
    script = tmp_path / "Zero.commonlang"
    script.write_text(f"script Zero targets {PAIR} {{\n"
                      "    int zero = 0;\n"
                      "    void setup() {\n"
                      '        Log("before");\n'
                      "        int q = 7 / zero;\n"
                      '        Log("after " + q);\n'
                      "    }\n"
                      "    void loop() {\n"
                      "    }\n"
                      "}\n\n"
                      "metamethodscollection {\n"
                      "    meta void Log(string text);\n"
                      "}\n")
    built = run_colc("build", script, "-o", tmp_path / "out", env=library_env(node_site))
    assert built.returncode == 0, built.stderr
    ran = subprocess.run([node, str(tmp_path / "out" / "NodeKind" / "ZeroNodeBot.js")],
                         capture_output=True, text=True, timeout=60)
    assert (ran.returncode, ran.stdout) == (1, "before\n")
    assert ran.stderr == "Zero.commonlang:5: division by zero\n"


def test_colc_doc_documents_the_robot(node_site, tmp_path):
    done = run_colc("doc", "-o", tmp_path / "site", env=library_env(node_site))
    assert done.returncode == 0, done.stderr
    page = next((tmp_path / "site").rglob("*NodeKind*.html"))
    text = page.read_text()
    assert "node_js" in text and "Wait time milliseconds." in text


def test_flash_and_sim_say_the_target_has_no_deployer_or_simulator(node_site, tmp_path):
    script = retargeted(tmp_path, FIXTURES / "semantics" / "Semantics.commonlang")
    out = tmp_path / "out"
    flashed = run_colc("flash", script, "-o", out, env=library_env(node_site))
    assert flashed.returncode == 2
    assert "target 'node_js' of NodeBot names no deployer" in flashed.stderr
    assert not out.exists(), "nothing is written when the flash cannot happen"
    simulated = run_colc("sim", script, env=library_env(node_site))
    assert simulated.returncode == 1
    assert "cannot simulate (NodeKind, NodeBot): target 'node_js' names no simulator" \
        in simulated.stderr


def test_a_target_naming_a_back_end_nobody_installed(node_site, tmp_path):
    """A broken plug-in is a located error at the robot kind, never a traceback."""
    site = tmp_path / "site"
    shutil.copytree(node_site, site)
    target = site / "colc_node" / "node_js" / "target.toml"
    target.write_text(target.read_text().replace('backend = "javascript"',
                                                 'backend = "javascrypt"'))
    script = retargeted(tmp_path, FIXTURES / "semantics" / "Semantics.commonlang")
    built = run_colc("build", script, "-o", tmp_path / "out", env=library_env(site))
    assert built.returncode == 1
    assert "NodeKind.xml" in built.stderr
    assert "no colc.backends plug-in is called 'javascrypt' (installed: cpp, javascript, " \
        "python)" in built.stderr
    assert "Traceback" not in built.stderr
