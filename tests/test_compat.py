"""Scripts written for the first (Xtext) CommonLang implementation compile unchanged:
`!&&` / `!||`, `else if` chains, negative literals, several scripts in one file,
`void loop ()` spacing, no comments, no globals; and the forms of the original
grammar a colc script would not need (single quotes, the escapes of
docs/language.md#string-literals, `else` with one statement, empty list elements, no
loop()), read as docs/language.md#original-forms says and run for real."""

from __future__ import annotations

import importlib.util
import io
import re
import shutil
import subprocess
from contextlib import redirect_stdout

import pytest
from colc_testing import FIXTURES, ROOT

from commonlang.diagnostics import CompileError, Severity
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


# ----- the forms of the original grammar colc reads as docs/language.md#original-forms says

ORIGINAL_FORMS = FIXTURES / "compat" / "OriginalForms.commonlang"
SAME_BEHAVIOUR_FORMS = ROOT / "tests" / "same_behaviour" / "compat_forms.commonlang"
HOST_ARDUINO = FIXTURES / "host_arduino"

# docs/language.md#original-forms: each comma that separates nothing is ignored with a warning; a
# script without loop() compiles with a warning. (line, col, message) in
# OriginalForms.commonlang, worked out from the file by hand.
ORIGINAL_FORMS_WARNINGS = [
    (9, 23, "empty argument in the argument list of 'TurnRight': the extra ',' is ignored"),
    (13, 28, "empty argument in the argument list of 'MoveForward': the extra ',' is ignored"),
    (15, 31, "empty argument in the argument list of 'report': the extra ',' is ignored"),
    (27, 26, "empty parameter in the parameter list of 'report': the extra ',' is ignored"),
    (39, 8, "script 'Standby' has no 'void loop()' method: after its setup the robot idles"),
    (40, 16, "empty parameter in the parameter list of 'blink': the extra ',' is ignored"),
    (106, 28, "empty parameter in the parameter list of 'Idle': the extra ',' is ignored"),
    (106, 29, "empty parameter in the parameter list of 'Idle': the extra ',' is ignored"),
]


def test_original_forms_build_for_every_target_with_one_warning_each():
    result = compile_file(ORIGINAL_FORMS)
    assert sorted(o.path for o in result.outputs) == [
        "ArduinoShieldBot/EverythingShieldBot1/EverythingShieldBot1.ino",
        "ArduinoShieldBot/OriginalFormsShieldBot1/OriginalFormsShieldBot1.ino",
        "ArduinoShieldBot/StandbyShieldBot1/StandbyShieldBot1.ino",
        "LegoMindstormsEV3/EverythingEV3_1.py",
        "LegoMindstormsEV3/OriginalFormsEV3_1.py",
        "LegoMindstormsEV3/StandbyEV3_1.py"]
    got = [(d.line, d.col, d.message) for d in result.diagnostics]
    assert got == ORIGINAL_FORMS_WARNINGS
    assert all(d.severity is Severity.WARNING and d.file == str(ORIGINAL_FORMS)
               for d in result.diagnostics)


def test_the_warnings_show_what_the_list_is_read_as():
    notes = {(d.line, d.col): d.notes for d in compile_file(ORIGINAL_FORMS).diagnostics}
    assert notes[(15, 31)] == ("the call is read as report(i, 10)",)
    assert notes[(106, 28)] == ("the declaration is read as meta void Idle(int time)",)


def test_strict_makes_the_compat_warnings_errors():
    with pytest.raises(CompileError) as raised:
        compile_file(ORIGINAL_FORMS, CompileOptions(strict=True))
    errors = [d for d in raised.value.diagnostics if d.severity is Severity.ERROR]
    assert len(errors) == len(ORIGINAL_FORMS_WARNINGS)


def test_single_quotes_and_escapes_are_spelled_right_in_both_languages():
    only = CompileOptions(only="OriginalForms")
    outputs = {o.path: o.text for o in compile_file(ORIGINAL_FORMS, only).outputs}
    cpp = outputs["ArduinoShieldBot/OriginalFormsShieldBot1/OriginalFormsShieldBot1.ino"]
    py = outputs["LegoMindstormsEV3/OriginalFormsEV3_1.py"]
    for text in (cpp, py):
        assert '("single quotes, \\"double\\" ones inside")' in text
        assert '("escapes: \' \\" \\\\ \\t \\r\\n \\b \\f \u00e9t\u00e9 \U0001F916")' in text


def test_else_with_one_statement_is_that_statement_in_braces():
    outputs = {o.target.name: o.text
               for o in compile_file(ORIGINAL_FORMS, CompileOptions(only="OriginalForms")).outputs}
    cpp, py = outputs["arduino"], outputs["python_ev3"]
    assert "    } else {\n        while (TouchingLeft()) {\n            TurnRight(45);" in cpp
    assert "    } else {\n        for (int32_t i = 0; i < 2; i++) {" in cpp
    assert "    } else {\n        Idle(1);\n    }" in cpp
    assert "    } else {\n        return value;\n    }" in cpp
    assert "    else:\n        while TouchingLeft():\n            TurnRight(45)" in py
    assert "    else:\n        Idle(1)\n" in py
    assert "    elif SeeingBoth():\n        Delay(6)\n    else:\n        Delay(7)\n" in py


def test_a_script_without_loop_idles_after_setup():
    only = CompileOptions(only="Standby")
    outputs = {o.target.name: o.text for o in compile_file(ORIGINAL_FORMS, only).outputs}
    assert re.search(r"void loop\(\) \{\n    //[^\n]*idles[^\n]*\n\}", outputs["arduino"])
    # the EV3 program sleeps rather than spin: the brick's processor stays free
    assert re.search(r"def loop\(\):\n(    #[^\n]*\n)+    import time\n    time.sleep\(0.1\)\n",
                     outputs["python_ev3"])


# What the same-behaviour script compat_forms.commonlang logs (docs/language.md#original-forms,
# worked out by hand), run here on the PC: its Python program imported, its
# sketch built with the host g++ against the Arduino stand-in. (tests/sim runs it
# on the EV3 and the Shield-Bot simulators.)
FORMS_LINES = [
    "it's \"quoted\"", "it's \"quoted\" too", "cr\r bs\b ff\f tab\t",
    "\u00e9t\u00e9 \U0001F916 \u2028 A", "while 3", "while 2", "while 1", "for 0",
    "for 1", "else call", "then", "4 and 5", "-1 0 1"]


@pytest.fixture(scope="module")
def forms_programs(tmp_path_factory):
    """compat_forms.commonlang for the test robots of tests/fixtures/semantics."""
    folder = tmp_path_factory.mktemp("compat-forms")
    text = SAME_BEHAVIOUR_FORMS.read_text(encoding="utf-8")
    pairs = "(LegoMindstormsEV3, EV3_1), (ArduinoShieldBot, ShieldBot1)"
    assert pairs in text
    script = folder / "CompatForms.commonlang"
    script.write_text(text.replace(pairs, "(PyKind, PyBot), (HostKind, HostBot)"),
                      encoding="utf-8")
    result = compile_file(script, CompileOptions(config_paths=[FIXTURES / "semantics"]))
    return folder, {o.target.name: o for o in result.outputs}


def test_the_python_program_logs_what_the_reference_says(forms_programs):
    folder, outputs = forms_programs
    path = folder / "compat_forms_program.py"
    path.write_text(outputs["python_ev3"].text, encoding="utf-8")
    spec = importlib.util.spec_from_file_location("compat_forms_program", path)
    module = importlib.util.module_from_spec(spec)
    printed = io.StringIO()
    with redirect_stdout(printed):
        spec.loader.exec_module(module)
        module.setup()
        module.loop()                     # idles: prints nothing
    assert printed.getvalue().split("\n") == FORMS_LINES + [""]


def test_the_sketch_logs_what_the_reference_says(forms_programs):
    folder, outputs = forms_programs
    compiler = shutil.which("g++")
    assert compiler, "g++ is not installed"
    ino = folder / "CompatForms.ino"
    ino.write_text(outputs["arduino"].text, encoding="utf-8")
    exe = folder / "compat-forms-host"
    build = subprocess.run(
        [compiler, "-std=gnu++11", "-O1", f"-I{HOST_ARDUINO}", "-x", "c++",
         "-include", "Arduino.h", str(ino), "-x", "none", str(HOST_ARDUINO / "main.cpp"),
         "-o", str(exe)], check=False, capture_output=True, text=True, timeout=120)
    assert build.returncode == 0, f"the sketch does not compile with g++:\n{build.stderr}"
    run = subprocess.run([str(exe)], check=False, capture_output=True, timeout=30)
    assert run.returncode == 0, run.stderr
    # setup() and then loop() once, which idles; println ends each line with CR LF
    assert run.stdout.decode("utf-8").split("\r\n") == FORMS_LINES + [""]


def test_a_declaration_after_else_belongs_to_the_else(tmp_path):
    script = tmp_path / "ElseDeclares.commonlang"
    script.write_text("""script ElseDeclares targets (ArduinoShieldBot, ShieldBot1) {
    void loop() {
        if (Touching()) {
            Idle(1);
        } else int wait = 5;
        Idle(wait);
    }
}

metamethodscollection {
    meta boolean Touching();
    meta void Idle(int time);
}
""", encoding="utf-8")
    with pytest.raises(CompileError) as raised:
        compile_file(script)
    got = [(d.line, d.col, d.message) for d in raised.value.diagnostics]
    assert got == [(6, 14, "unknown variable 'wait'")]


# ----- the corpus in the original syntax uses every rule ------------------------------

CORPUS = [SCRIPT, ORIGINAL_FORMS]
# rules of grammar/commonlang.tx for what colc adds (docs/language.md): never in the
# original syntax
EXTENSION_RULES = {"GlobalVariable",
                   # goals and tasks (docs/language.md, "Goals and tasks")
                   "World", "WorldObjects", "InitialFact", "Fact", "AchieveStatement",
                   "ObserveStatement", "AchieveExpression",
                   # goals at run time (docs/language.md#goals-at-run-time)
                   "GoalTopic"}


def _corpus_models():
    from commonlang.frontend.parser import metamodel

    return [metamodel().model_from_file(str(path)) for path in CORPUS]


def _objects(models):
    from textx import get_children

    return [o for model in models for o in get_children(lambda _: True, model)]


def test_the_original_syntax_corpus_uses_every_rule_of_the_grammar():
    from commonlang.frontend.parser import metamodel

    objects = _objects(_corpus_models())
    rules = {cls.__name__ for cls in metamodel() if getattr(cls, "_tx_type", "") == "common"}
    used = {type(o).__name__ for o in objects}
    assert rules - EXTENSION_RULES - used == set()
    assert used & EXTENSION_RULES == set()


def test_the_original_syntax_corpus_uses_every_operator_type_and_form():
    from commonlang.editor.vocabulary import ASSIGNMENT_OPERATORS, INCREMENT_OPERATORS
    from commonlang.frontend.expressions import BINARY_PRECEDENCE, UNARY_OPERATORS

    objects = _objects(_corpus_models())

    def values(rule, attribute):
        return {getattr(o, attribute) for o in objects if type(o).__name__ == rule}

    assert set(BINARY_PRECEDENCE) <= values("BinaryOperator", "symbol")
    assert set(UNARY_OPERATORS) <= values("UnaryOperation", "operator")
    assert set(ASSIGNMENT_OPERATORS) <= values("NameStatement", "assignment")
    assert set(INCREMENT_OPERATORS) <= values("NameStatement", "increment")
    assert values("Method", "type") >= {"void", "int", "boolean", "string"}
    assert values("MetamethodDeclaration", "type") >= {"void", "boolean"}
    assert values("VariableDeclaration", "type") | values("Parameter", "type") >= \
        {"int", "boolean", "string"}
    literals = values("Literal", "value")
    assert {text[0] for text in literals if text[0] in "'\""} == {"'", '"'}
    for escape in ("\\'", '\\"', "\\\\", "\\n", "\\t", "\\r", "\\b", "\\f", "\\u"):
        assert any(escape in text for text in literals), escape
    otherwise = {type(o.otherwise).__name__ for o in objects
                 if type(o).__name__ == "IfStatement" and o.otherwise is not None}
    # the first implementation's `else return value` and `else value++` have no ';'
    # (its grammar: 'else' ex=Expression); the corpus has `else Idle(1);` too
    assert otherwise == {"IfStatement", "Block", "WhileStatement", "ForStatement",
                         "NameStatement", "BareReturn"}
    text = "".join(path.read_text(encoding="utf-8") for path in CORPUS)
    assert "//" not in text and "/*" not in text     # comments are an extension
    assert "void setup()" not in text                # and so is setup()
