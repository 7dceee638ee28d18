"""Diagnostics as data: every diagnostic colc can emit has a code with an explanation
(commonlang/explanations/CODE.md), `colc explain` prints each, and the examples of
each explanation are true: a wrong CommonLang example produces its code, a right one
compiles without it. Hints and quick fixes key on codes and fields, not on text."""

from __future__ import annotations

import ast
import re
from dataclasses import replace
from pathlib import Path

import pytest
from colc_testing import run_colc

from commonlang import diagnostic_codes
from commonlang.cli.main import main
from commonlang.diagnostics import CompileError, Diagnostic, Severity, render
from commonlang.driver import compile_file

ROOT = Path(__file__).resolve().parent.parent
# colc and the plug-ins it ships (plugins/): codes are one registry for both
SOURCES = [ROOT / "commonlang", ROOT / "plugins"]
_CODE_LITERAL = re.compile(r"""["']([EW]\d{4})["']""")


def codes_in_source() -> set:
    """Every code the source names: a string literal of exactly a code."""
    found = set()
    for folder in SOURCES:
        for path in folder.rglob("*.py"):
            found.update(_CODE_LITERAL.findall(path.read_text(encoding="utf-8")))
    return found


def _compile(tmp_path, text):
    path = tmp_path / "Demo.commonlang"
    path.write_text(text, encoding="utf-8")
    try:
        return compile_file(path).diagnostics
    except CompileError as exc:
        return exc.diagnostics


def _examples(kind, language="commonlang"):
    return [pytest.param(code, example, id=f"{code}-{index}")
            for code in diagnostic_codes.codes()
            for index, example in enumerate(diagnostic_codes.explanation(code).examples)
            if example.language == language and example.kind == kind and
            (language == "commonlang" or example.file)]


def _read_file(tmp_path, example):
    """The diagnostics of reading the example as the file it names: a robot file,
    or a scenario."""
    from commonlang.robots.files import read_robot_file
    from commonlang.sim.scenario import load_scenario

    path = tmp_path / example.file
    path.write_text(example.text, encoding="utf-8")
    try:
        (load_scenario if example.language == "toml" else read_robot_file)(path)
    except CompileError as exc:
        return exc.diagnostics
    return []


def test_every_code_the_compiler_emits_is_explained_and_every_explanation_is_used():
    emitted = codes_in_source()
    explained = set(diagnostic_codes.codes())
    assert len(emitted) > 100
    assert emitted - explained == set(), "codes without an explanation"
    assert explained - emitted == set(), "explanations of codes nothing emits"


def test_every_diagnostic_the_source_makes_is_given_a_code():
    """Every Diagnostic(...) and reporter.error/warning(...) of the package and of the
    shipped plug-ins passes a code (a note explains the message before it and needs
    none)."""
    missing = []
    sources = [*(ROOT / "commonlang").rglob("*.py"), *(ROOT / "plugins").rglob("*.py")]
    for path in sorted(p for p in sources if "build" not in p.parts):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.Call):
                continue
            func, keywords = node.func, {k.arg for k in node.keywords}
            if isinstance(func, ast.Name) and func.id == "Diagnostic":
                note = node.args and ast.unparse(node.args[0]) == "Severity.NOTE"
                if not note and "code" not in keywords and len(node.args) < 8:
                    missing.append(f"{path.relative_to(ROOT)}:{node.lineno}")
            elif isinstance(func, ast.Attribute) and func.attr in ("error", "warning") \
                    and "report" in ast.unparse(func.value):
                if "code" not in keywords and len(node.args) < 7:
                    missing.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert missing == []


@pytest.mark.parametrize("code", diagnostic_codes.codes())
def test_colc_explain_prints_each_explanation(code, capsys):
    assert main(["explain", code.lower()]) == 0
    out = capsys.readouterr().out
    found = diagnostic_codes.explanation(code)
    assert out.startswith(f"# {code}: {found.title}\n")
    assert found.title and len(found.title) < 80
    assert found.examples or "For example:" in out, f"{code} has no example"


@pytest.mark.parametrize("code, example", _examples("wrong"))
def test_a_wrong_example_produces_its_code(code, example, tmp_path):
    got = _compile(tmp_path, example.text)
    assert code in [d.code for d in got], [f"{d.code}: {d.message}" for d in got]


@pytest.mark.parametrize("code, example", _examples("right"))
def test_a_right_example_compiles_without_it(code, example, tmp_path):
    got = _compile(tmp_path, example.text)
    assert [d for d in got if d.severity is Severity.ERROR or d.code == code] == []


@pytest.mark.parametrize("code, example", _examples("wrong", "xml") + _examples("wrong", "toml"))
def test_a_wrong_file_produces_its_code(code, example, tmp_path):
    got = _read_file(tmp_path, example)
    assert code in [d.code for d in got], [f"{d.code}: {d.message}" for d in got]


@pytest.mark.parametrize("code, example", _examples("right", "xml") + _examples("right", "toml"))
def test_a_right_file_reads_without_error(code, example, tmp_path):
    assert _read_file(tmp_path, example) == []


def test_the_file_codes_have_files_that_are_checked():
    checked = {code for code in diagnostic_codes.codes()
               for e in diagnostic_codes.explanation(code).examples if e.file}
    assert checked == {"E0404", "E0407", "E0408", "E0411", "E0412", "E0413", "E0414",
                       "E0701", "E0702"}


def test_the_language_codes_have_examples_that_are_checked():
    """Syntax, names and types: nearly every code's examples run through the compiler
    (only those needing a program thousands of operators deep do not)."""
    language = [c for c in diagnostic_codes.codes() if c[1:3] in ("01", "02", "03")]
    unchecked = [c for c in language
                 if {e.kind for e in diagnostic_codes.explanation(c).examples
                     if e.language == "commonlang"} != {"wrong", "right"}]
    assert unchecked == ["E0112", "E0113", "E0321"]


def test_colc_explain_lists_the_codes_and_refuses_an_unknown_one():
    listed = run_colc("explain")
    assert listed.returncode == 0
    lines = listed.stdout.splitlines()
    assert len(lines) == len(diagnostic_codes.codes())
    assert "E0201  unknown variable" in lines
    unknown = run_colc("explain", "E0299")
    assert unknown.returncode == 2
    assert "colc: error: no diagnostic code 'E0299'; did you mean" in unknown.stderr
    assert "Traceback" not in unknown.stderr
    garbage = run_colc("explain", "cnt")
    assert garbage.returncode == 2 and "no diagnostic code 'CNT'" in garbage.stderr


def test_a_code_prints_as_rustc_does():
    diag = Diagnostic(Severity.ERROR, "unknown variable 'cnt'", "x.commonlang", 4, 9, 3,
                      code="E0201")
    assert render(diag, ["", "", "", "        cnt = 3;"]).split("\n")[0] == \
        "x.commonlang:4:9: error[E0201]: unknown variable 'cnt'"
    assert render(replace(diag, code="")).startswith("x.commonlang:4:9: error: ")
    assert "error[E0201]:" in render(diag, colour=True)


def test_fields_carry_what_the_message_says(tmp_path):
    text = diagnostic_codes.explanation("E0201").examples[0].text
    (diag,) = [d for d in _compile(tmp_path, text) if d.code == "E0201"]
    assert (diag.get("name"), diag.get("suggestions")) == ("cnt", ("count",))
    text = diagnostic_codes.explanation("E0309").examples[0].text
    (diag,) = [d for d in _compile(tmp_path, text) if d.code == "E0309"]
    assert (diag.get("expected"), diag.get("actual"), diag.get("index")) == \
        ("int", "string", 1)
    assert diag.get("nothing", "default") == "default"


def test_hints_key_on_the_code_not_the_text(tmp_path):
    from commonlang.robots.hints import with_declaration_hints

    text = diagnostic_codes.explanation("E0202").examples[0].text
    path = tmp_path / "Demo.commonlang"
    path.write_text(text)
    with pytest.raises(CompileError) as caught:
        compile_file(path)
    (real,) = [d for d in caught.value.diagnostics if d.code == "E0202"]
    assert real.notes == ("declare it in metamethodscollection: meta void "
                          "MoveForward(int time); (implemented by ArduinoShieldBot)",)
    from commonlang.driver import check_source
    from commonlang.frontend.source import read_source

    front = check_source(read_source(str(path)))
    vague = replace(real, message="no such metamethod (reworded)",
                    notes=("declare it in metamethodscollection: meta void MoveForward(...);",))
    (hinted,) = with_declaration_hints([vague], front.robots, front.folders)
    assert hinted.notes == real.notes
    # and a message that merely reads like one is left alone
    lookalike = replace(vague, code="E0203")
    assert with_declaration_hints([lookalike], front.robots, front.folders) == [lookalike]


def test_quick_fixes_key_on_the_code_and_fields(tmp_path):
    from commonlang.editor.analysis import analyse
    from commonlang.editor.quick_fixes import fixes

    text = diagnostic_codes.explanation("E0201").examples[0].text
    analysis = analyse(str(tmp_path / "Demo.commonlang"), text)
    (diag,) = [d for d in analysis.diagnostics if d.code == "E0201"]
    reworded = replace(analysis, diagnostics=[replace(diag, message="?", notes=())])
    (fix,) = fixes(reworded, (diag.line, diag.col), (diag.line, diag.col))
    assert fix.title == "Change to 'count'" and fix.edits[0].text == "count"
    no_fields = replace(analysis, diagnostics=[replace(diag, fields=())])
    assert fixes(no_fields, (diag.line, diag.col), (diag.line, diag.col)) == []


def test_the_language_reference_names_registered_codes():
    """docs/language.md's table of diagnostics gives each kind its codes, and the
    page's own error examples show the codes colc prints (test_language_doc.py)."""
    page = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
    table = page[page.index("| category | when | example message | codes |"):]
    rows = [line for line in table.split("\n\n")[0].split("\n")[2:]]
    named = {code for row in rows for code in re.findall(r"[EW]\d{4}", row.split("|")[-2])}
    assert len(rows) > 30 and all(re.search(r"[EW]\d{4} \|$", row) for row in rows)
    assert named - set(diagnostic_codes.codes()) == set()
    assert {"E0101", "E0201", "E0315", "W0401"} <= named


def test_a_robot_name_no_file_has_gets_a_fix_from_its_fields(tmp_path):
    """robots/hints.py adds the suggestion as a field as well as a note, so the editor
    offers the fix for a misspelt configuration as for a misspelt variable."""
    from commonlang.editor.analysis import analyse
    from commonlang.editor.quick_fixes import fixes

    text = diagnostic_codes.explanation("E0402").examples[0].text
    analysis = analyse(str(tmp_path / "Demo.commonlang"), text)
    (diag,) = [d for d in analysis.diagnostics if d.code == "E0402"]
    assert diag.get("suggestions") == ("ShieldBot1",)
    (fix,) = fixes(analysis, (diag.line, diag.col), (diag.line, diag.col))
    assert fix.title == "Change to 'ShieldBot1'"
    assert (fix.edits[0].col, fix.edits[0].end_col) == (diag.col, diag.col + len("ShieldBot9"))
