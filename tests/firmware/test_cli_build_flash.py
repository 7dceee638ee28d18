"""`colc build --compile` and `colc flash` through the installed colc, with the real
avr-gcc, Arduino core and avrdude (against the fake bootloader of fake_stk500.py,
the stand-in for a board on a serial port) and stand-in ssh/scp for the EV3."""

from __future__ import annotations

import re
import sys
from pathlib import Path

from firmware_testing import read_hex
from fake_stk500 import FakeBootloader

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from colc_testing import run_colc  # noqa: E402

MYSCRIPT = ROOT / "examples" / "MyScript.commonlang"
BROKEN = ROOT / "tests" / "fixtures" / "broken_robot" / "Broken.commonlang"


def test_build_compile_reports_size_like_arduino_cli(tmp_path, core_cache):
    result = run_colc("build", MYSCRIPT, "-o", tmp_path, "--compile",
                      env={"XDG_CACHE_HOME": str(core_cache.parent)})
    assert result.returncode == 0, result.stderr
    sketch = tmp_path / "ArduinoShieldBot" / "MyScriptShieldBot1"
    assert (sketch / "MyScriptShieldBot1.ino.hex").is_file()
    flash = re.search(r"Sketch uses (\d+) bytes \((\d+)%\) of program storage space\. "
                      r"Maximum is 32256 bytes\.", result.stdout)
    ram = re.search(r"Global variables use (\d+) bytes \(\d+%\) of dynamic memory, leaving "
                    r"(\d+) bytes for local variables\. Maximum is 2048 bytes\.", result.stdout)
    assert flash and ram, result.stdout
    assert int(ram.group(1)) + int(ram.group(2)) == 2048
    # the compiled sketch maps each translated statement back to the script
    ino = (sketch / "MyScriptShieldBot1.ino").read_text()
    assert f'#line 5 "{MYSCRIPT}"' in ino


def test_compile_error_in_a_native_body_points_at_the_robot_file(tmp_path):
    result = run_colc("build", BROKEN, "-o", tmp_path, "--compile")
    assert result.returncode == 1
    xml = BROKEN.parent / "BrokenBodyKind.xml"
    assert f"{xml}:9: error[E0802]: 'undeclaredThing' was not declared in this scope" \
        in result.stderr
    assert "undeclaredThing(time);" in result.stderr          # the XML line is shown
    assert "Traceback" not in result.stderr


def test_flash_uploads_the_image_through_avrdude(tmp_path):
    with FakeBootloader() as fake:
        result = run_colc("flash", MYSCRIPT, "--target", "ShieldBot1", "-o", tmp_path,
                          "--port", fake.address)
    assert result.returncode == 0, result.stderr
    hex_file = tmp_path / "ArduinoShieldBot/MyScriptShieldBot1/MyScriptShieldBot1.ino.hex"
    image = read_hex(hex_file)
    assert bytes(fake.flash[:len(image)]) == image
    assert f"flashed MyScriptShieldBot1.ino.hex to {fake.address}" in result.stdout


def test_flash_needs_a_target_when_there_are_several(tmp_path):
    result = run_colc("flash", MYSCRIPT, "-o", tmp_path)
    assert result.returncode == 2
    assert "--target" in result.stderr and "ShieldBot1" in result.stderr


def test_flash_with_no_board_answering_fails_cleanly(tmp_path):
    with FakeBootloader(silent=True) as fake:
        result = run_colc("flash", MYSCRIPT, "--target", "ShieldBot1", "-o", tmp_path,
                          "--port", fake.address, timeout=120)
    assert result.returncode == 1
    assert "error:" in result.stderr and "Traceback" not in result.stderr
    # what was built stays
    assert (tmp_path / "ArduinoShieldBot/MyScriptShieldBot1/MyScriptShieldBot1.ino.hex").exists()


def test_flash_an_ev3_copies_the_program(tmp_path, stand_in_ssh):
    stand_in_ssh()
    result = run_colc("flash", MYSCRIPT, "--target", "EV3_1", "-o", tmp_path,
                      "--host", "ev3dev.local")
    assert result.returncode == 0, result.stderr
    copies = stand_in_ssh.calls("scp")
    assert len(copies) == 1
    assert str(tmp_path / "LegoMindstormsEV3" / "MyScriptEV3_1.py") in copies[0]
    assert any("robot@ev3dev.local:" in arg for arg in copies[0])
    missing = run_colc("flash", MYSCRIPT, "--target", "EV3_1", "-o", tmp_path)
    assert missing.returncode == 2 and "--host" in missing.stderr


def test_flash_picks_one_script_of_several_by_script_and_configuration(tmp_path, stand_in_ssh):
    stand_in_ssh()
    messages = ROOT / "examples" / "Messages.commonlang"
    both = run_colc("flash", messages, "--target", "EV3_1", "-o", tmp_path, "--host", "brick",
                    "-D", "MQTT_HOST=10.0.0.2")
    assert both.returncode == 2
    assert "choose one of Coordinator/EV3_1, Follower/EV3_1" in both.stderr
    none = run_colc("flash", messages, "-o", tmp_path)
    assert none.returncode == 2
    assert "one of: Coordinator/EV3_1, Follower/EV3_1, ShieldBot1" in none.stderr
    one = run_colc("flash", messages, "--target", "Follower/EV3_1", "-o", tmp_path,
                   "--host", "brick", "-D", "MQTT_HOST=10.0.0.2")
    assert one.returncode == 0, one.stderr
    assert str(tmp_path / "LegoMindstormsEV3" / "FollowerEV3_1.py") in stand_in_ssh.calls("scp")[0]
