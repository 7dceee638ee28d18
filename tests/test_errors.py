"""Every check (docs/language.md#diagnostics) has a fixture in tests/errors/; the `// expect:`
lines at its end list every diagnostic the file must produce, with exact positions
(`line:col` in the script, or `File.xml:line` in a robot file) and its code
(`error[E0306]`, as colc prints it)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from commonlang.diagnostics import CompileError
from commonlang.driver import CompileOptions, compile_file

ERRORS = Path(__file__).parent / "errors"
FIXTURES = sorted(ERRORS.glob("*.commonlang"))
_EXPECT = re.compile(r"^// expect: (\S+?): ((?:error|warning)\[[EW]\d{4}\]): (.*)$")


def expectations(path):
    found = []
    for line in path.read_text().splitlines():
        match = _EXPECT.match(line)
        if match:
            found.append(match.groups())
    return found


def actual(path):
    try:
        result = compile_file(path, CompileOptions(config_paths=[ERRORS / "robots"]))
        diagnostics = result.diagnostics
    except CompileError as exc:
        diagnostics = exc.diagnostics
    out = []
    for d in diagnostics:
        if Path(d.file) == path:
            where = f"{d.line}:{d.col}"
        else:
            where = f"{os.path.basename(d.file)}:{d.line}"
        out.append((where, f"{d.severity.value}[{d.code}]", d.message))
    return out


@pytest.mark.parametrize("path", FIXTURES, ids=[p.stem for p in FIXTURES])
def test_fixture_reports_exactly_the_expected_diagnostics(path):
    expected = expectations(path)
    assert expected, f"{path.name} has no // expect: lines"
    got = actual(path)
    assert len(got) == len(expected), "\n".join(map(str, got))
    for (where, severity, message), (g_where, g_severity, g_message) in zip(expected, got):
        assert (g_where, g_severity) == (where, severity), g_message
        assert without_foreign_targets(g_message).startswith(message), (g_message, message)


def without_foreign_targets(message: str) -> str:
    """A message listing the known targets, as it reads with colc's own alone: the
    fixtures expect those, and another installed package (the Pi plug-in) adds its."""
    from commonlang import targets

    foreign = {name for name in targets.available()
               if not targets.load(name).package.startswith("commonlang.")}
    for name in sorted(foreign):
        message = message.replace(f", {name})", ")").replace(f", {name},", ",")
    return message


def test_all_errors_of_a_file_come_in_one_run():
    got = actual(ERRORS / "types.commonlang")
    assert len([g for g in got if g[1].startswith("error[")]) == 10


def test_suggestions_name_the_close_match():
    try:
        compile_file(ERRORS / "unknown_names.commonlang")
    except CompileError as exc:
        by_message = {d.message: d for d in exc.diagnostics}
    assert "did you mean 'count'?" in by_message["unknown variable 'cnt'"].notes
    assert "did you mean 'MoveForward'?" in by_message["unknown metamethod 'MoveFrward'"].notes


def test_assignment_in_a_condition_gets_a_note():
    try:
        compile_file(ERRORS / "syntax_assign_in_condition.commonlang")
    except CompileError as exc:
        (diagnostic,) = exc.diagnostics
    assert diagnostic.notes == ("'=' assigns a value; '==' compares",)


def test_a_file_without_its_metamethodscollection_is_told_what_it_lacks(tmp_path):
    script = "script Demo targets (ArduinoShieldBot, ShieldBot1) {\n    void loop() {\n" \
             "        Idle(1);\n    }\n}\n"
    only_scripts = tmp_path / "OnlyScripts.commonlang"
    only_scripts.write_text(script)
    with pytest.raises(CompileError) as caught:
        compile_file(only_scripts)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.message == "expected 'script' or 'metamethodscollection', found end of file"
    assert (diagnostic.line, diagnostic.col) == (6, 1)
    assert diagnostic.notes == ("a file ends with one 'metamethodscollection { meta ...; }' "
                                "block declaring the metamethods its scripts call",)
    # a collection that is there but unfinished is another mistake: no such note
    unfinished = tmp_path / "Unfinished.commonlang"
    unfinished.write_text(script + "\nmetamethodscollection {\n    meta void Idle(int t);\n")
    with pytest.raises(CompileError) as caught:
        compile_file(unfinished)
    assert all("block declaring" not in " ".join(d.notes) for d in caught.value.diagnostics)


def test_a_decimal_literal_says_what_to_write_instead():
    try:
        compile_file(ERRORS / "syntax_decimal_literal.commonlang")
    except CompileError as exc:
        (diagnostic,) = exc.diagnostics
    assert diagnostic.length == 3                    # '2.5' underlined whole
    assert diagnostic.notes == (
        "its numbers are whole (int): write the value in a smaller unit (1.5 s as "
        "1500 ms, 2.5 cm as 25 mm)",
        "or scale with whole numbers: (x * 5) / 2 is x times 2.5")


@pytest.mark.parametrize("text", ["x1.5", "a.b", "\"1.5\""])
def test_what_is_no_decimal_literal_keeps_its_own_message(tmp_path, text):
    script = tmp_path / "Dots.commonlang"
    script.write_text("script Dots targets (ArduinoShieldBot, ShieldBot1) {\n"
                      f"    void loop() {{\n        Log({text});\n    }}\n}}\n\n"
                      "metamethodscollection {\n    meta void Log(string text);\n}\n")
    try:
        result = compile_file(script, CompileOptions(config_paths=[ERRORS / "robots"]))
        messages = [d.message for d in result.diagnostics]
    except CompileError as exc:
        messages = [d.message for d in exc.diagnostics]
    assert not any("decimal" in m for m in messages), messages


def test_a_special_method_in_another_case_gets_did_you_mean():
    try:
        compile_file(ERRORS / "special_method_case.commonlang",
                     CompileOptions(config_paths=[ERRORS / "robots"]))
    except CompileError as exc:
        notes = {d.message.split("'")[1]: d.notes for d in exc.diagnostics}
    assert notes["Setup"] == ("did you mean 'setup'? names are case-sensitive, and only "
                              "'void setup()' is special: it runs once at start",)
    assert notes["lOOP"][0].startswith("did you mean 'loop'?")
