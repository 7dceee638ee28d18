"""What lowering decides, checked in the generated text of both targets:
collision renaming, metamethods a target lacks, reachability, parentheses,
constants, native bodies re-indented."""

from __future__ import annotations

import py_compile

import pytest

from colc_testing import FIXTURES, ROOT
from commonlang.driver import compile_file

LOWERING = FIXTURES / "lowering"


def programs(path):
    result = compile_file(path)
    return {o.target.name if o.kind != "IndentKind" else "indent": o.text
            for o in result.outputs}, result.diagnostics


def body_of(text, start, end=None):
    begin = text.index(start)
    return text[begin: text.index(end, begin) if end else None]


@pytest.fixture(scope="module")
def collisions():
    return programs(LOWERING / "Collisions.commonlang")


def test_names_colliding_with_target_or_robot_are_renamed(collisions):
    outputs, _ = collisions
    cpp, py, indent = outputs["arduino"], outputs["python_ev3"], outputs["indent"]
    # an Arduino builtin, helpers of the kind
    assert "int32_t delay_ = 1;" in cpp and "bool pressed_ = false;" in cpp
    assert "int32_t driveFor_(int32_t print, int32_t bump) {" in cpp
    assert "int32_t lambda = driveFor_(delay_, sleep);" in cpp
    # Python: an imported name, a builtin, a keyword, a builtin used as a parameter
    assert "sleep_ = 2" in py and 'str_ = "s"' in py
    assert "lambda_ = driveFor(delay, sleep_)" in py
    assert "def driveFor(print_, bump):" in py
    # the native code of IndentKind defines 'ticks' and the helper 'bump'
    assert "ticks_ = 3" in indent and "def driveFor(print_, bump_):" in indent
    assert "str_ = str_ + str(lambda_)" in py


def test_shadowing_local_gets_its_own_name_in_python(collisions):
    outputs, _ = collisions
    body = body_of(outputs["python_ev3"], "def driveFor", "\n\n")
    assert "total_ = 2" in body and "print_ = total_" in body and "return _wrap(total + print_)" in body


def test_metamethod_a_target_lacks(collisions):
    outputs, diagnostics = collisions
    cpp_loop = body_of(outputs["arduino"], "void loop()", "\n}")
    assert "if (Touching() && 0 > 0) {" in cpp_loop      # expression -> default 0
    assert "Tick" not in cpp_loop                         # statement -> left out
    indent_loop = body_of(outputs["indent"], "def loop()", "\n\n")
    assert "if False and Tick(ticks_) > 0:\n        pass" in indent_loop
    assert "MoveForward" not in indent_loop
    warnings = [(d.line, d.col, d.message) for d in diagnostics]
    assert len(warnings) == 6
    assert (24, 9, "metamethod 'Tick' is not implemented by robot kind 'ArduinoShieldBot' "
                   "(target (ArduinoShieldBot, ShieldBot1)); the call is left out of that "
                   "program") in warnings
    assert (21, 13, "metamethod 'Touching' is not implemented by robot kind 'IndentKind' "
                    "(target (IndentKind, IndentBot)); the call evaluates to false there") \
        in warnings


def test_only_reachable_metamethods_and_helpers(collisions):
    outputs, _ = collisions
    indent = outputs["indent"]
    assert "def Tick(n):" in indent and "def bump(n):" in indent
    assert "Untouched" not in indent and "unused_helper" not in indent
    myscript, _ = programs(ROOT / "examples" / "MyScript.commonlang")
    assert "irDetect" not in myscript["arduino"] and "Seeing" not in myscript["arduino"]
    assert "driveFor" in myscript["arduino"]
    patrol, _ = programs(ROOT / "examples" / "Patrol.commonlang")
    assert "bool irDetect(uint8_t ledPin, uint8_t receiverPin) {" in patrol["arduino"]


def test_native_code_is_reindented_and_constants_are_named(collisions, tmp_path):
    outputs, _ = collisions
    indent = outputs["indent"]
    assert "\n# written far to the right in the XML\nticks = 0\n" in indent
    assert '\ndef Tick(n):\n    """Count one tick."""\n    if n > 100:\n        n = 100\n' \
           "    return bump(n)\n" in indent
    assert "\ndef setup():\n    global ticks\n    ticks = 1\n" in indent
    assert 'NAME = "say \\"hi\\"\\\\"' in indent
    assert "ENABLED = True" in indent and 'PORT = "out" + "A"' in indent
    program = tmp_path / "indent.py"
    program.write_text(indent)
    py_compile.compile(str(program), doraise=True)


def test_parentheses_are_minimal_and_keep_the_meaning():
    outputs, _ = programs(LOWERING / "Parens.commonlang")
    cpp = body_of(outputs["arduino"], "void loop()", "\n}")
    py = body_of(outputs["python_ev3"], "def loop()", "\n\n")
    for line in ["int32_t x = (a + b) * c - (a - b) + -c;", "x = a - (b - c);",
                 "x = a - b - c;", "x = colcDiv(-(a + b), c, 11) % 2;", "bool r = !(p && q) || q;",
                 "r = !p == q;", "r = a < b == p;", "r = !(p && q);", "r = !(p || q && r);",
                 'String s = String("n=") + a + b;', 's = String(a + b) + "=n";',
                 'r = s == "n=12";', "x = 60000;"]:
        assert f"    {line}\n" in cpp + "\n", line
    for line in ["x = _wrap((a + b) * c - (a - b) + -c)", "x = _wrap(a - (b - c))",
                 "x = _wrap(a - b - c)", "x = _c_mod(_c_div(_wrap(-(a + b)), c, 11), 2)",
                 "r = not (p and q) or q",
                 "r = (not p) == q", "r = (a < b) == p", "r = not (p and q)",
                 "r = not (p or q and r)", 's = "n=" + str(a) + str(b)',
                 's = str(_wrap(a + b)) + "=n"', 'r = s == "n=12"', "x = 60000"]:
        assert f"    {line}\n" in py + "\n", line
