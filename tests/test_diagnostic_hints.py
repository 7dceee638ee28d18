"""Diagnostics that point where a person looks and say what to write, through the
real `colc check`: warnings stay while there are errors, a wrong argument is
underlined whole, an unknown metamethod gets the declaration the robot files
implement, a mistyped name gets "did you mean", and the syntax errors of an
unclosed comment, a half-typed name and a missing '}' are put at their cause."""

from __future__ import annotations

from colc_testing import run_colc

HEAD = "script Demo targets (LegoMindstormsEV3, EV3_1), (ArduinoShieldBot, ShieldBot1) {\n"
TAIL = """}

metamethodscollection {
    meta void TurnLeft(int degrees);
    meta void MoveForward(int time);
    meta void LightOn();
}
"""


def check(tmp_path, body):
    path = tmp_path / "Demo.commonlang"
    path.write_text(HEAD + body + TAIL)
    done = run_colc("check", path.name, cwd=tmp_path)
    return done.returncode, done.stderr


def test_warnings_are_kept_while_there_are_errors(tmp_path):
    code, err = check(tmp_path, """    void loop() {
        LightOn();
        broken();
    }
    void broken() {
        int x = "no";
    }
""")
    assert code == 1
    assert "Demo.commonlang:3:9: warning[W0401]: metamethod 'LightOn' is not implemented by " \
           "robot kind 'LegoMindstormsEV3'" in err
    assert "Demo.commonlang:7:17: error[E0306]: the initial value of 'x' must be an int" in err
    assert "colc: 1 error and 1 warning" in err


def test_a_wrong_argument_is_underlined_whole(tmp_path):
    code, err = check(tmp_path, '    void loop() {\n        MoveForward("fast");\n    }\n')
    assert code == 1
    assert "Demo.commonlang:3:21: error[E0309]: argument 1 of metamethod 'MoveForward' must be " \
           "an int, not string" in err
    assert '      |                     ^~~~~~\n' in err


def test_an_unknown_metamethod_gets_its_real_declaration(tmp_path):
    code, err = check(tmp_path, "    void loop() {\n        TurnRight(90);\n        Fly();\n    }\n")
    assert code == 1
    assert "note: declare it in metamethodscollection: meta void TurnRight(int degrees); " \
           "(implemented by LegoMindstormsEV3, ArduinoShieldBot)" in err
    assert "meta void Fly(...); (no robot kind found implements it)" in err


def test_did_you_mean_across_the_case_of_a_name(tmp_path):
    code, err = check(tmp_path, "    void loop() {\n        turnLeft(90);\n    }\n")
    assert code == 1
    assert "Demo.commonlang:3:9: error[E0203]: unknown method 'turnLeft'" in err
    assert "note: did you mean 'TurnLeft'?" in err


def test_an_unclosed_block_comment(tmp_path):
    code, err = check(tmp_path, "    void loop() {\n        /* not closed\n        TurnLeft(90);\n"
                                "    }\n")
    assert code == 1
    assert "Demo.commonlang:3:9: error[E0102]: comment is not closed: this '/*' has no '*/'" in err


def test_a_half_typed_name_is_reported_where_it_is(tmp_path):
    code, err = check(tmp_path, "    void loop() {\n        TurnLeft(90);\n        Tur\n    }\n")
    assert code == 1
    assert "Demo.commonlang:4:9: error[E0104]: 'Tur' is not a statement" in err
    assert "      |         ^~~\n" in err


def test_a_missing_brace_is_reported_at_the_block_left_open(tmp_path):
    code, err = check(tmp_path, "    void loop() {\n        if (true) {\n            TurnLeft(90);\n"
                                "    }\n")
    assert code == 1
    assert "Demo.commonlang:3:19: error[E0105]: this block is not closed: a '}' is missing" in err
    assert "the '}' at line 5 is indented like another block" in err
    assert "metamethodscollection" not in err.split("\n")[0]
