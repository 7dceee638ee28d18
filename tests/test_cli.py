"""The colc command as a user runs it: through the installed console script."""

from __future__ import annotations

import os
import shutil

from colc_testing import EXAMPLES, ROOT, run_colc, SHIPPED_ROBOTS

MYSCRIPT = ROOT / "examples" / "MyScript.commonlang"
ERRORS = ROOT / "tests" / "errors"


def test_version_and_help():
    from commonlang import __version__

    result = run_colc("--version")
    assert result.returncode == 0
    assert result.stdout.strip() == f"colc {__version__}"
    helped = run_colc("--help")
    assert helped.returncode == 0
    for command in ("build", "check"):
        assert command in helped.stdout


def test_build_writes_every_target_pair(tmp_path):
    result = run_colc("build", MYSCRIPT, "-o", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    ino = tmp_path / "out/ArduinoShieldBot/MyScriptShieldBot1/MyScriptShieldBot1.ino"
    py = tmp_path / "out/LegoMindstormsEV3/MyScriptEV3_1.py"
    assert ino.is_file() and py.is_file()
    assert os.access(py, os.X_OK), "EV3 programs are started from the brick's file browser"
    assert ino.read_text().startswith("// generated from MyScript.commonlang by colc")
    assert f"colc: wrote {ino}" in result.stdout.splitlines()
    assert f"colc: wrote {py}" in result.stdout.splitlines()


def test_default_output_folder_is_build_in_cwd(tmp_path):
    shutil.copy(MYSCRIPT, tmp_path / "MyScript.commonlang")
    result = run_colc("build", "MyScript.commonlang", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "build/LegoMindstormsEV3/MyScriptEV3_1.py").is_file()


def test_check_reports_errors_with_caret_and_exit_1(tmp_path):
    result = run_colc("check", ERRORS / "unknown_names.commonlang")
    assert result.returncode == 1
    lines = result.stderr.splitlines()
    first = lines.index(next(x for x in lines if "unknown variable 'cnt'" in x))
    assert lines[first].endswith(
        "unknown_names.commonlang:4:9: error[E0201]: unknown variable 'cnt'")
    assert lines[first + 1] == "    4 |         cnt = 3;"
    assert lines[first + 2] == "      |         ^~~"
    assert "Traceback" not in result.stderr
    assert result.stdout == ""


def test_check_writes_nothing(tmp_path):
    shutil.copy(MYSCRIPT, tmp_path / "MyScript.commonlang")
    result = run_colc("check", "MyScript.commonlang", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "ok (2 targets)" in result.stdout
    assert not (tmp_path / "build").exists()


def test_wrong_usage_exits_2():
    assert run_colc().returncode == 2
    assert run_colc("build").returncode == 2
    assert run_colc("frobnicate").returncode == 2
    assert run_colc("build", MYSCRIPT, "--no-such-flag").returncode == 2


def test_missing_and_unreadable_input(tmp_path):
    missing = run_colc("build", tmp_path / "nope.commonlang")
    assert missing.returncode == 1
    assert "no such CommonLang file" in missing.stderr
    bad = tmp_path / "Latin1.commonlang"
    bad.write_bytes(b"script A targets (B, C) {\n  // caf\xe9\n}\n")
    result = run_colc("build", bad, "-o", tmp_path / "out")
    assert result.returncode == 1
    assert f"{bad}:2:9: error[E0005]: CommonLang file is not valid UTF-8 (byte 0xe9)" \
        in result.stderr
    assert "Traceback" not in result.stderr
    assert run_colc("check", tmp_path).returncode == 1


def test_errors_write_nothing_and_keep_existing_files(tmp_path):
    out = tmp_path / "out"
    assert run_colc("build", MYSCRIPT, "-o", out).returncode == 0
    py = out / "LegoMindstormsEV3/MyScriptEV3_1.py"
    before = py.read_text()
    broken = tmp_path / "MyScript.commonlang"
    broken.write_text(MYSCRIPT.read_text().replace("MoveForward(100);", "MoveForward(speed);"))
    result = run_colc("build", broken, "-o", out)
    assert result.returncode == 1
    assert "nothing was written" in result.stderr
    assert py.read_text() == before
    assert sorted(p.name for p in out.rglob("*")) == sorted(
        ["ArduinoShieldBot", "LegoMindstormsEV3", "MyScriptShieldBot1",
         "MyScriptShieldBot1.ino", "MyScriptEV3_1.py"])


def test_unwritable_output_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = run_colc("build", MYSCRIPT, "-o", blocker)
    assert result.returncode == 1
    assert "exists and is not a folder" in result.stderr
    assert blocker.read_text() == "not a folder"
    locked = tmp_path / "locked"
    locked.mkdir()
    (locked / "LegoMindstormsEV3").write_text("a file where a folder must go")
    result = run_colc("build", MYSCRIPT, "-o", locked)
    assert result.returncode == 1
    assert "cannot write output" in result.stderr
    assert "Traceback" not in result.stderr
    # nothing half-written: no stray temporary files either
    assert sorted(p.name for p in locked.rglob("*")) == ["LegoMindstormsEV3"]


def test_strict_turns_missing_metamethod_warnings_into_errors(tmp_path):
    bump = ROOT / "examples" / "BumpCounter.commonlang"
    relaxed = run_colc("build", bump, "-o", tmp_path / "a")
    assert relaxed.returncode == 0
    assert relaxed.stderr.count("warning[W0401]: metamethod 'LightO") == 2
    strict = run_colc("build", bump, "-o", tmp_path / "b", "--strict")
    assert strict.returncode == 1
    assert strict.stderr.count("error[W0401]: metamethod 'LightO") == 2
    assert not (tmp_path / "b").exists()


def test_verbose_names_the_robot_files_used(tmp_path):
    result = run_colc("build", MYSCRIPT, "-o", tmp_path / "out", "-v")
    assert result.returncode == 0
    assert "robot kind 'ArduinoShieldBot': " in result.stderr
    assert "commonlang/platforms/arduino/robots/ShieldBot1.xml" in result.stderr


def test_target_option_builds_one_pair(tmp_path):
    result = run_colc("build", MYSCRIPT, "-o", tmp_path / "out", "--target", "ShieldBot1")
    assert result.returncode == 0
    assert not (tmp_path / "out/LegoMindstormsEV3").exists()
    unknown = run_colc("build", MYSCRIPT, "-o", tmp_path / "out", "--target", "Nope")
    assert unknown.returncode == 1
    assert "no target pair names 'Nope'" in unknown.stderr


def test_robot_file_lookup_order(tmp_path):
    """script folder, then --config-path, then COLC_PATH, then the shipped library."""
    library = SHIPPED_ROBOTS / "ShieldBot1.xml"

    def variant(folder, pin):
        folder.mkdir(exist_ok=True)
        text = library.read_text().replace(
            '<assign name="LED_PIN">8</assign>', f'<assign name="LED_PIN">{pin}</assign>')
        (folder / "ShieldBot1.xml").write_text(text)

    script = tmp_path / "s" / "MyScript.commonlang"
    script.parent.mkdir()
    shutil.copy(MYSCRIPT, script)

    def led_pin(*extra, env=None):
        out = tmp_path / "out"
        shutil.rmtree(out, ignore_errors=True)
        result = run_colc("build", script, "-o", out, "--target", "ShieldBot1", *extra, env=env)
        assert result.returncode == 0, result.stderr
        text = (out / "ArduinoShieldBot/MyScriptShieldBot1/MyScriptShieldBot1.ino").read_text()
        return next(line for line in text.splitlines() if " LED_PIN =" in line)

    assert led_pin().endswith("= 8;")
    variant(tmp_path / "envdir", 13)
    assert led_pin(env={"COLC_PATH": str(tmp_path / "envdir")}).endswith("= 13;")
    variant(tmp_path / "cfg", 12)
    assert led_pin("--config-path", tmp_path / "cfg",
                   env={"COLC_PATH": str(tmp_path / "envdir")}).endswith("= 12;")
    variant(script.parent, 11)
    assert led_pin("--config-path", tmp_path / "cfg").endswith("= 11;")


def test_textx_entry_points(tmp_path):
    textx = shutil.which("textx")
    assert textx, "textX's command is installed with textX"
    import subprocess

    checked = subprocess.run([textx, "check", str(MYSCRIPT)], capture_output=True, text=True)
    assert checked.returncode == 0 and "OK" in checked.stdout + checked.stderr
    bad = subprocess.run([textx, "check", str(ERRORS / "types.commonlang")],
                         capture_output=True, text=True)
    assert bad.returncode != 0
    assert "cannot assign a string to 'n'" in bad.stdout + bad.stderr
    generated = subprocess.run([textx, "generate", str(MYSCRIPT), "--target", "python_ev3",
                                "-o", str(tmp_path)], capture_output=True, text=True)
    assert generated.returncode == 0, generated.stderr
    assert (tmp_path / "LegoMindstormsEV3/MyScriptEV3_1.py").is_file()
    assert not (tmp_path / "ArduinoShieldBot").exists()
    every = subprocess.run([textx, "generate", str(MYSCRIPT), "--target", "colc",
                            "-o", str(tmp_path / "all")], capture_output=True, text=True)
    assert every.returncode == 0, every.stderr
    assert {p.name for p in (tmp_path / "all").rglob("MyScript*.*")} == \
        {"MyScriptEV3_1.py", "MyScriptShieldBot1.ino"}


def test_every_example_builds(tmp_path):
    for example in EXAMPLES:
        result = run_colc("build", example, "-o", tmp_path / example.stem)
        assert result.returncode == 0, result.stderr


def test_build_parameters_from_the_command_line(tmp_path):
    messages = ROOT / "examples" / "Messages.commonlang"
    ok = run_colc("build", messages, "-o", tmp_path / "a", "-D", "MQTT_HOST=10.1.2.3",
                  "-D", "MQTT_PORT=8883")
    assert ok.returncode == 0, ok.stderr
    program = (tmp_path / "a/LegoMindstormsEV3/FollowerEV3_1.py").read_text()
    assert 'MQTT_HOST = os.environ.get("COLC_MQTT_HOST", "10.1.2.3")' in program
    assert 'MQTT_PORT = int(os.environ.get("COLC_MQTT_PORT", "8883"))' in program
    unknown = run_colc("build", messages, "-o", tmp_path / "b", "-D", "MQTT_HOTS=x")
    assert unknown.returncode == 1
    assert "-D MQTT_HOTS: no robot kind of this script has a parameter 'MQTT_HOTS'" \
        in unknown.stderr
    bad_type = run_colc("build", messages, "-o", tmp_path / "c", "-D", "MQTT_PORT=abc")
    assert bad_type.returncode == 1
    assert "-D MQTT_PORT=abc: expected an integer, not 'abc'" in bad_type.stderr
    malformed = run_colc("build", messages, "-o", tmp_path / "d", "-D", "MQTT_HOST")
    assert malformed.returncode == 2
    assert "takes NAME=VALUE" in malformed.stderr
    assert not any((tmp_path / name).exists() for name in "bcd")
