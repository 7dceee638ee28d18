"""Scripts written for the first (Xtext) CommonLang implementation compile unchanged:
`!&&` / `!||`, `else if` chains, negative literals, several scripts in one file,
`void loop ()` spacing, no comments, no globals."""

from __future__ import annotations

from colc_testing import FIXTURES
from commonlang.driver import CompileOptions, compile_file

SCRIPT = FIXTURES / "compat" / "FirstGeneration.commonlang"


def test_first_generation_script_builds_for_every_target_pair():
    result = compile_file(SCRIPT)
    assert result.diagnostics == []
    assert sorted(o.path for o in result.outputs) == [
        "ArduinoShieldBot/FirstGenerationShieldBot1/FirstGenerationShieldBot1.ino",
        "ArduinoShieldBot/SecondScriptShieldBot1/SecondScriptShieldBot1.ino",
        "LegoMindstormsEV3/FirstGenerationEV3_1.py"]


def test_nand_nor_else_if_and_negative_literals_keep_their_meaning():
    outputs = {o.target.name: o.text for o in compile_file(SCRIPT, CompileOptions(only="FirstGeneration")).outputs}
    cpp, py = outputs["arduino"], outputs["python_ev3"]
    assert "    if (!(TouchingLeft() && TouchingRight())) {\n        MoveForward(100);" in cpp
    assert "    } else if (!(SeeingLeft() || SeeingRight())) {\n        TurnLeft(90);" in cpp
    assert "    } else {\n        Idle(100);\n    }" in cpp
    assert "    if not (TouchingLeft() and TouchingRight()):\n        MoveForward(100)" in py
    assert "    elif not (SeeingLeft() or SeeingRight()):\n        TurnLeft(90)" in py
    assert "    elif Touching():\n        MoveBackward(500)" in py
