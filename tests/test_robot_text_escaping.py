"""Robot-file text that reaches generated code is escaped for its place: a metamethod's
<doc> becomes a Python docstring (EV3, Pi) and a C++ line comment (Shield-Bot), and no
text can end either early. The attack the issue names: a <doc> holding three quotes
ran its text as code when the EV3 program ran; one ending in a backslash made the C++
comment swallow the function after it."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys

import pytest
from colc_testing import EXAMPLES, SHIPPED_ROBOTS, run_colc
from hypothesis import given, settings
from hypothesis import strategies as st

from commonlang.backends.generate import docstring, hash_comment, line_comment

HOSTILE = ['ends """; import os; print("INJECTED"); """', "ends in a backslash \\",
           'ends in a quote "', "a tab\tand a bell \a", "\\\\\\", '"""', "'''", "\\N{x}"]
MYSCRIPT = next(p for p in EXAMPLES if p.name == "MyScript.commonlang")


@settings(max_examples=300, derandomize=True, database=None, deadline=None)
@given(st.text(alphabet=st.characters(exclude_characters="\n\r"), max_size=200))
def test_a_docstring_holds_any_text_and_nothing_else(text):
    written = docstring(text, depth=1)
    tree = ast.parse(f"def f():\n{written}\n")          # it compiles, as one docstring
    function = tree.body[0]
    assert len(function.body) == 1
    # its value is the text (textwrap only turns runs of whitespace into line breaks)
    assert ast.get_docstring(function, clean=False).split() == text.split()


@settings(max_examples=300, derandomize=True, database=None, deadline=None)
@given(st.text(max_size=200))
def test_a_hash_comment_holds_any_text_and_nothing_else(text):
    # the micro:bit's program puts each metamethod's <doc> in a `#` comment
    tree = ast.parse(f"def f():\n    # {hash_comment(text)}\n    return 1\n")
    assert len(tree.body) == 1 and len(tree.body[0].body) == 1


@pytest.mark.parametrize("text", HOSTILE)
def test_a_line_comment_leaves_the_next_line_code(text, tmp_path):
    gxx = shutil.which("g++")
    if gxx is None:
        pytest.fail("g++ is needed (tests/install-toolchain.sh)")
    source = tmp_path / "sketch.cpp"
    source.write_text(f"// {line_comment(text)}\nint f() {{ return 1; }}\n"
                      "int main() { return f() - 1; }\n", encoding="utf-8")
    done = subprocess.run([gxx, "-fsyntax-only", "-Werror", "-Wno-comment", str(source)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr


@pytest.mark.parametrize("text", HOSTILE[:3])
def test_a_hostile_doc_builds_into_programs_that_print_nothing_extra(text, tmp_path):
    folder = tmp_path / "script"
    folder.mkdir()
    shutil.copy(MYSCRIPT, folder)
    for name in ("LegoMindstormsEV3.xml", "EV3_1.xml", "ArduinoShieldBot.xml",
                 "ShieldBot1.xml"):
        shutil.copy(SHIPPED_ROBOTS / name, folder)
    for kind in ("LegoMindstormsEV3.xml", "ArduinoShieldBot.xml"):
        path = folder / kind
        xml = path.read_text(encoding="utf-8")
        start = xml.index("<doc>", xml.index('<metamethod name="MoveForward"')) + len("<doc>")
        escaped = text.replace("&", "&amp;").replace("<", "&lt;")
        path.write_text(xml[:start] + escaped + " " + xml[start:], encoding="utf-8")
    done = run_colc("build", folder / MYSCRIPT.name, "-o", tmp_path / "out")
    assert done.returncode == 0, done.stderr
    program = tmp_path / "out" / "LegoMindstormsEV3" / "MyScriptEV3_1.py"
    tree = ast.parse(program.read_text(encoding="utf-8"))
    move = next(n for n in ast.walk(tree)
                if isinstance(n, ast.FunctionDef) and n.name == "MoveForward")
    assert ast.get_docstring(move, clean=False).split()[:len(text.split())] == text.split()
    # nothing of the text is a statement of the program: import the module
    # without running main() and see that it prints nothing
    imported = subprocess.run(
        [sys.executable, "-c", "import runpy, sys; sys.modules['ev3dev2'] = None; "
         f"runpy.run_path({str(program)!r}, run_name='not_main')"],
        capture_output=True, text=True, timeout=60)
    assert "INJECTED" not in imported.stdout + imported.stderr
    sketch = tmp_path / "out" / "ArduinoShieldBot" / "MyScriptShieldBot1" / \
        "MyScriptShieldBot1.ino"
    comment = next(line for line in sketch.read_text(encoding="utf-8").splitlines()
                   if line.startswith("// ") and text.split()[0] in line)
    assert not comment.rstrip().endswith("\\")
