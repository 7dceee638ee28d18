"""The command line helps with what was meant: "did you mean" for a mistyped
command, robot kind, target or board; progress on the Arduino core's cold compile
and the firmware's paths; `colc new` for a starter project."""

from __future__ import annotations

import re
import shutil

from colc_testing import ROOT, run_colc

from commonlang.sim.scenario import load_scenario

EXAMPLE = ROOT / "examples" / "MyScript.commonlang"


def test_a_mistyped_command(tmp_path):
    done = run_colc("biuld", EXAMPLE, cwd=tmp_path)
    assert done.returncode == 2
    assert "colc: error: unknown command 'biuld'; did you mean 'build'?" in done.stderr
    done = run_colc("zzz", cwd=tmp_path)
    assert done.returncode == 2 and "(commands: " in done.stderr and "build" in done.stderr


def test_a_mistyped_robot_kind_target_and_board(tmp_path):
    script = tmp_path / "Typo.commonlang"
    script.write_text(EXAMPLE.read_text().replace("(ArduinoShieldBot,", "(ArduinoShildBot,"))
    done = run_colc("check", script, cwd=tmp_path)
    assert "robot kind 'ArduinoShildBot' not found" in done.stderr
    assert "note: did you mean 'ArduinoShieldBot'?" in done.stderr
    done = run_colc("check", EXAMPLE, "--target", "ShieldBot2", cwd=tmp_path)
    assert "no target pair names 'ShieldBot2'" in done.stderr
    assert "did you mean 'ShieldBot1'?" in done.stderr
    done = run_colc("build", EXAMPLE, "--compile", "--board", "unno", "-o", tmp_path / "o",
                    cwd=tmp_path)
    assert "unknown board 'unno'" in done.stderr and "did you mean 'uno'?" in done.stderr


def test_a_cold_core_compile_shows_progress_and_the_firmware_paths(tmp_path):
    shutil.copy(EXAMPLE, tmp_path)
    done = run_colc("build", "MyScript.commonlang", "--compile", "-o", "out", cwd=tmp_path,
                    env={"XDG_CACHE_HOME": str(tmp_path / "cache")}, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "colc: building the Arduino core for uno (once; it is cached)\n" in done.stdout
    assert re.search(r"colc: building the Arduino core for uno \(once; it is cached\): "
                     r"(\d+)/\1 files", done.stdout)
    assert "colc: linking MyScriptShieldBot1.ino.elf" in done.stdout
    sketch = "out/ArduinoShieldBot/MyScriptShieldBot1/MyScriptShieldBot1.ino"
    assert f"colc: wrote {sketch}.hex" in done.stdout
    assert f"colc: wrote {sketch}.elf" in done.stdout
    assert (tmp_path / f"{sketch}.hex").is_file()
    # warm: the core comes from the cache, nothing says it is built
    again = run_colc("build", "MyScript.commonlang", "--compile", "-o", "out", cwd=tmp_path,
                     env={"XDG_CACHE_HOME": str(tmp_path / "cache")}, timeout=600)
    assert "building the Arduino core" not in again.stdout + again.stderr


def test_colc_new_writes_a_project_that_checks_and_simulates(tmp_path):
    done = run_colc("new", "Rover", "--robots",
                    "ArduinoShieldBot:ShieldBot1,LegoMindstormsEV3:EV3_1", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    folder = tmp_path / "Rover"
    script = (folder / "Rover.commonlang").read_text()
    assert "script Rover targets (ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1)" \
        in script
    assert "    meta void MoveForward(int time);" in script
    assert "colc sim Rover.commonlang" in (folder / "README.md").read_text()
    checked = run_colc("check", "Rover.commonlang", cwd=folder)
    assert checked.returncode == 0, checked.stderr
    assert "ok (2 targets)" in checked.stdout and "warning" not in checked.stderr
    scenario = load_scenario(folder / "scenario.toml")
    assert "bumper" in scenario.inputs[""]
    # formatted as colc fmt would have it
    assert run_colc("fmt", "--check", "Rover.commonlang", cwd=folder).returncode == 0
    again = run_colc("new", "Rover", cwd=tmp_path)
    assert again.returncode == 2 and "exists already" in again.stderr


def test_colc_new_refuses_names_and_robots_it_cannot_use(tmp_path):
    done = run_colc("new", "rover", cwd=tmp_path)
    assert done.returncode == 2 and "e.g. 'Rover'" in done.stderr
    done = run_colc("new", "Rover", "--robots", "ArduinoShieldBot:EV3_1", cwd=tmp_path)
    assert "is for robot kind 'LegoMindstormsEV3'" in done.stderr
    done = run_colc("new", "Rover", "--robots", "LegoMindstormEV3:EV3_1", cwd=tmp_path)
    assert "did you mean 'LegoMindstormsEV3'?" in done.stderr
    assert not (tmp_path / "Rover").exists()
