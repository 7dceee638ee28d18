"""A build never says done for a Python program the robot's Python would refuse
(docs/robots.md, "Native code is checked", E0418): each native body is parsed for the target's
oldest Python (3.5 on the EV3) before anything is written, and an error stands at
the body's line and column in the robot file — a Python 2 body kept from an original
robot file included. The generated program is parsed too (E0510, colc's own bug)."""

from __future__ import annotations

import shutil

import pytest
from colc_testing import EXAMPLES, SHIPPED_ROBOTS, run_colc

from commonlang.backends.python import compiles

MYSCRIPT = next(p for p in EXAMPLES if p.name == "MyScript.commonlang")
GOOD_BODY = "<body>drive(-DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT, turn_time(degrees))</body>"


def _library(tmp_path, body):
    """MyScript beside copies of the shipped robots, the EV3's TurnLeft body replaced."""
    folder = tmp_path / "script"
    folder.mkdir()
    shutil.copy(MYSCRIPT, folder)
    for name in ("LegoMindstormsEV3.xml", "EV3_1.xml", "ArduinoShieldBot.xml",
                 "ShieldBot1.xml"):
        shutil.copy(SHIPPED_ROBOTS / name, folder)
    kind = folder / "LegoMindstormsEV3.xml"
    xml = kind.read_text(encoding="utf-8")
    assert GOOD_BODY in xml
    kind.write_text(xml.replace(GOOD_BODY, body), encoding="utf-8")
    line = kind.read_text(encoding="utf-8")[:kind.read_text(encoding="utf-8").index(body)] \
        .count("\n") + 1
    return folder, line


# (body, its error's line in the body, Python's message, the text the caret is under)
@pytest.mark.parametrize("body, body_line, message, at", [
    ("<body>print 'turning', degrees</body>", 1,
     "Missing parentheses in call to 'print'. Did you mean print(...)?", "print"),
    ("<body>print(f'turning {degrees}')</body>", 1,
     "Format strings are only supported in Python 3.6 and greater", None),
    ("<body>\n      if degrees &gt; 0:\n        wait: int = degrees\n    </body>", 3,
     "Variable annotation syntax is only supported in Python 3.6 and greater", None),
])
def test_a_body_the_brick_cannot_compile_is_a_located_error_and_nothing_is_written(
        tmp_path, body, body_line, message, at):
    folder, line = _library(tmp_path, body)
    line += body_line - 1
    file_line = (folder / "LegoMindstormsEV3.xml").read_text(encoding="utf-8") \
        .split("\n")[line - 1]
    out = tmp_path / "build"
    out.mkdir()
    (out / "keep.txt").write_text("mine", encoding="utf-8")
    done = run_colc("build", folder / "MyScript.commonlang", "-o", out, cwd=folder)
    assert done.returncode == 1, done.stdout + done.stderr
    text = done.stderr
    column = file_line.index(at) + 1 if at else ""
    assert f"LegoMindstormsEV3.xml:{line}:{column}" in text, text
    assert f": error[E0418]: this native code does not compile for target 'python_ev3': " \
           f"{message}\n" in text, text
    assert file_line.strip() in text                       # the body's line is shown
    assert "Traceback" not in text
    assert "^" in text                          # the line is shown with a caret
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]


def test_the_same_body_in_python_3_builds(tmp_path):
    folder, _ = _library(tmp_path, "<body>print('turning', degrees)</body>")
    done = run_colc("build", folder / "MyScript.commonlang", "-o", tmp_path / "build",
                    cwd=folder)
    assert done.returncode == 0, done.stdout + done.stderr


def test_module_code_and_function_bodies_both_count_as_compiling():
    assert compiles.native_problem("return degrees * 2", (3, 5)) is None      # a body
    assert compiles.native_problem("from os import *\nX = 1", (3, 5)) is None  # a module
    assert compiles.native_problem("x = (", (3, 5))[2].startswith("'(' was never closed")


def test_a_generated_program_that_does_not_parse_is_reported_as_colc_s_bug():
    from commonlang.backends.python.backend import PythonBackend
    from commonlang.targets import load

    target, backend = load("python_ev3"), PythonBackend()
    program = "def f():\n    return 1\n\n\ndef g(:\n    pass\n"
    assert backend.program_problem(program, target) == (5, "invalid syntax")
    assert backend.program_problem("def f():\n    return 1\n", target) is None
    # a string holding the generator's group separator: a cut there is no error
    text = 'X = """a\n\n\ndef not_code(:\n"""\n\n\ndef f():\n    return X\n'
    assert backend.program_problem(text, target) is None
