"""`colc fmt`: formatting keeps every program's meaning and comments, and is stable.

Every example and test script is formatted; the result formats to itself, and it
compiles to the very same programs, byte for byte, for every target pair."""

from __future__ import annotations

import os
import shutil

import pytest
from colc_testing import ROOT, run_colc

from commonlang.diagnostics import CompileError
from commonlang.driver import CompileOptions, compile_file
from commonlang.frontend.formatter import FormatError, format_text
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile

SCRIPTS = sorted(p for p in ROOT.glob("**/*.commonlang")
                 if ".git" not in p.parts and "node_modules" not in p.parts)


def programs(path, config_paths):
    try:
        result = compile_file(path, CompileOptions(config_paths=config_paths))
    except CompileError as exc:
        # messages name the folders searched, and diagnostics come in the order of
        # their files' paths: both differ between the copy and the original; the
        # places (file name, line, column, severity) must not
        return "errors", sorted((os.path.basename(d.file), d.line, d.col, d.severity.value)
                                for d in exc.diagnostics)
    return "ok", {o.path: o.text for o in result.outputs}


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_formatting_is_stable_and_keeps_the_programs(path, tmp_path):
    text = path.read_text(encoding="utf-8")
    try:
        formatted = format_text(text, str(path))
    except FormatError:
        # an error fixture: the formatter refuses exactly the files that do not parse
        with pytest.raises(CompileError):
            parse(SourceFile(str(path), text))
        return
    assert format_text(formatted, str(path)) == formatted
    comments = [line.strip() for line in text.split("\n") if "//" in line or "/*" in line]
    for comment in comments:
        start = comment.find("//") if "//" in comment else comment.find("/*")
        assert comment[start:] in formatted
    copy = tmp_path / path.name
    copy.write_text(formatted, encoding="utf-8")
    assert programs(copy, [str(path.parent)]) == programs(path, [])


def test_a_messy_script_reads_like_the_language_reference():
    messy = ("script A targets (ArduinoShieldBot,ShieldBot1){int n=0;// counts\n"
             "void loop(){if(n>=-3&&!Touching()){n+=1;}else{MoveForward(n*2);}\n"
             "for(int i=0;i<2;i++){n--;}}}\n"
             "metamethodscollection{meta boolean Touching();meta void MoveForward(int t);}")
    assert format_text(messy) == """\
script A targets (ArduinoShieldBot, ShieldBot1) {
    int n = 0; // counts
    void loop() {
        if (n >= -3 && !Touching()) {
            n += 1;
        } else {
            MoveForward(n * 2);
        }
        for (int i = 0; i < 2; i++) {
            n--;
        }
    }
}
metamethodscollection {
    meta boolean Touching();
    meta void MoveForward(int t);
}
"""


def test_colc_fmt_check_and_rewrite(tmp_path):
    ok = tmp_path / "Ok.commonlang"
    shutil.copy(ROOT / "examples" / "MyScript.commonlang", ok)
    messy = tmp_path / "Messy.commonlang"
    messy.write_text(ok.read_text().replace("    void loop() {", "  void loop(){ // main"))
    done = run_colc("fmt", "--check", ok, messy)
    assert done.returncode == 1
    assert f"would reformat {messy}" in done.stdout and str(ok) not in done.stdout
    assert "// main" in messy.read_text() and "  void loop(){" in messy.read_text()
    done = run_colc("fmt", ok, messy)
    assert done.returncode == 0, done.stderr
    assert "    void loop() { // main" in messy.read_text()
    assert run_colc("fmt", "--check", ok, messy).returncode == 0


def test_colc_fmt_leaves_a_broken_file_alone(tmp_path):
    broken = tmp_path / "Broken.commonlang"
    broken.write_text("script X {\n")
    good = tmp_path / "Good.commonlang"
    good.write_text((ROOT / "examples" / "MyScript.commonlang").read_text().replace(
        "    void loop() {", "void loop() {"))
    before = good.read_text()
    done = run_colc("fmt", good, broken)
    assert done.returncode == 1
    assert "Broken.commonlang:1:10: error[E0101]: expected 'targets'" in done.stderr
    assert "no file was changed" in done.stderr
    assert good.read_text() == before and broken.read_text() == "script X {\n"


def test_an_else_statement_without_its_semicolon_gets_one_and_the_next_line_stays():
    # the first implementation's `else Idle(2)` (docs/language.md#statements): the next
    # statement is not read as a continuation of it
    text = """script E targets (ArduinoShieldBot, ShieldBot1) {
    int pick(int x) {
        if (x > 2) {
            return 1;
        } else return x
    }
    void loop() {
        if (Touching()) {
            Idle(1);
        } else Idle(pick(2)) // why
        Idle(3);
        if (Touching()) { Idle(1); } else Idle(2);
    }
}
metamethodscollection {
    meta boolean Touching();
    meta void Idle(int time);
}
"""
    formatted = format_text(text)
    assert "        } else return x;\n    }\n" in formatted
    assert "        } else Idle(pick(2)); // why\n        Idle(3);\n" in formatted
    assert "        } else Idle(2);\n    }\n" in formatted
    assert format_text(formatted) == formatted
