"""Compiling real sketches with the real avr-gcc and Arduino core, for every board."""

from __future__ import annotations

import re
import subprocess

import pytest
from firmware_testing import BLINK

from commonlang.diagnostics import CompileError
from commonlang.platforms.arduino import board_names, compile_sketch

BOARDS = board_names()
HANDWRITTEN = ["WhiskerAvoid", "WhiskerCounter", "WhiskerHelper"]

SERIAL_SKETCH = """\
String greeting = "hello";

void setup() {
  Serial.begin(9600);
  pinMode(8, OUTPUT);
}

void loop() {
  Serial.println(greeting + " " + millis());
  tone(8, 440, 100);
  delay(500);
}
"""


def avr_size_c(elf, mcu):
    """(program, data) bytes as avr-size -C (the AVR-specific summary) reports them."""
    out = subprocess.run(["avr-size", f"--mcu={mcu}", "-C", str(elf)], capture_output=True,
                         text=True, check=True).stdout
    program = int(re.search(r"Program:\s+(\d+) bytes", out).group(1))
    data = int(re.search(r"Data:\s+(\d+) bytes", out).group(1))
    return program, data


@pytest.mark.parametrize("board", BOARDS)
@pytest.mark.parametrize("name", HANDWRITTEN)
def test_handwritten_sketches_build_for_every_board(name, board, handwritten, core_cache):
    folder = handwritten(name)
    result = compile_sketch(folder, board=board, cache_dir=core_cache)
    assert result.elf == folder / f"{name}.ino.elf" and result.elf.is_file()
    assert result.hex == folder / f"{name}.ino.hex" and result.hex.is_file()
    assert (result.flash_used, result.ram_used) == avr_size_c(result.elf, result.board.mcu)
    # A servo loop and pin I/O, nothing more: a kilobyte or two, a few bytes of RAM.
    assert 800 < result.flash_used < 4000
    assert result.ram_used < 64
    assert [line for line in folder.iterdir() if line.name.startswith(".")] == []


def test_report_is_arduino_cli_wording_with_avr_size_numbers(make_sketch, core_cache):
    result = compile_sketch(make_sketch("Greeter", SERIAL_SKETCH), cache_dir=core_cache)
    program, data = avr_size_c(result.elf, "atmega328p")
    assert result.report() == (
        f"Sketch uses {program} bytes ({program * 100 // 32256}%) of program storage space. "
        f"Maximum is 32256 bytes.\n"
        f"Global variables use {data} bytes ({data * 100 // 2048}%) of dynamic memory, "
        f"leaving {2048 - data} bytes for local variables. Maximum is 2048 bytes.")
    # Serial + String pull in the buffers: the numbers are really this sketch's.
    assert data > 150 and program > 3000


def elf_architecture(elf):
    out = subprocess.run(["avr-objdump", "-f", str(elf)], capture_output=True, text=True,
                         check=True).stdout
    return re.search(r"architecture: (\S+?),", out).group(1)


def test_boards_get_their_own_limits_and_mcu(make_sketch, tmp_path, core_cache):
    results = {board: compile_sketch(make_sketch("Blink", BLINK, parent=tmp_path / board),
                                     board, cache_dir=core_cache)
               for board in ("uno", "nano", "mega2560")}
    uno, nano, mega = results["uno"], results["nano"], results["mega2560"]
    assert (uno.flash_max, nano.flash_max, mega.flash_max) == (32256, 30720, 253952)
    assert (uno.ram_max, nano.ram_max, mega.ram_max) == (2048, 2048, 8192)
    # The ATmega328P is an avr5 core, the ATmega2560 an avr6 one.
    assert elf_architecture(uno.elf) == elf_architecture(nano.elf) == "avr:5"
    assert elf_architecture(mega.elf) == "avr:6"
    # The Nano's variant (eightanaloginputs) differs, its code for pin 13 does not.
    assert nano.flash_used == uno.flash_used and mega.flash_used > uno.flash_used


def test_library_from_given_folder_and_from_the_core(make_sketch, tmp_path, core_cache):
    libs = tmp_path / "libs"
    make_sketch("Counter", "", parent=libs, files={})
    (libs / "Counter" / "Counter.ino").unlink()
    (libs / "Counter" / "library.properties").write_text("name=Counter\nversion=1.0\n")
    src = libs / "Counter" / "src"
    src.mkdir()
    (src / "Counter.h").write_text("#pragma once\n#include <EEPROM.h>\nint counterNext();\n")
    (src / "Counter.cpp").write_text(
        '#include "Counter.h"\nint counterNext() { static int n; EEPROM.write(0, n);'
        ' return ++n; }\n')
    legacy = libs / "Legacy"
    legacy.mkdir()
    (legacy / "Legacy.h").write_text("int legacyValue();\n")
    (legacy / "Legacy.cpp").write_text('#include "Legacy.h"\nint legacyValue() { return 7; }\n')
    sketch = make_sketch("UsesLibs", "#include <Counter.h>\n#include <Legacy.h>\n"
                         "void setup() { pinMode(13, OUTPUT); }\n"
                         "void loop() { digitalWrite(13, counterNext() > legacyValue()); }\n")
    result = compile_sketch(sketch, libraries=[libs], cache_dir=core_cache)
    # EEPROM comes from the core's bundled libraries, pulled in by Counter.h.
    assert set(result.libraries) == {"Counter", "Legacy", "EEPROM"}
    assert result.hex.is_file()


def test_missing_library_header_is_a_diagnostic_at_the_include(make_sketch, core_cache):
    sketch = make_sketch("NoLib", "#include <NoSuchLibrary.h>\nvoid setup() {}\nvoid loop() {}\n")
    with pytest.raises(CompileError) as caught:
        compile_sketch(sketch, cache_dir=core_cache)
    diag = caught.value.diagnostics[0]
    assert (diag.file, diag.line) == (str(sketch / "NoLib.ino"), 1)
    assert "NoSuchLibrary.h: No such file" in diag.message
    assert any("--libraries" in note for note in diag.notes)


def test_failed_compile_keeps_the_previous_firmware(make_sketch, core_cache):
    folder = make_sketch("Keep", BLINK)
    first = compile_sketch(folder, cache_dir=core_cache)
    good = first.hex.read_bytes()
    (folder / "Keep.ino").write_text(BLINK + "void broken( {\n")
    with pytest.raises(CompileError):
        compile_sketch(folder, cache_dir=core_cache)
    assert first.hex.read_bytes() == good
    assert sorted(p.name for p in folder.iterdir()) == ["Keep.ino", "Keep.ino.elf",
                                                        "Keep.ino.hex"]


def test_extra_ino_and_cpp_files_are_part_of_the_sketch(make_sketch, core_cache):
    folder = make_sketch(
        "Multi", "int helper();\nvoid setup() { pinMode(helper(), OUTPUT); }\n",
        files={"b_loop.ino": "void loop() { digitalWrite(13, twice(1)); }\n",
               "math.cpp": "int twice(int x) { return 2 * x; }\n",
               # Named like avr-libc's math.h: it must not hide that one.
               "math.h": "int twice(int x);\n",
               "src/helper.cpp": "int helper() { return 13; }\n"})
    (folder / "Multi.ino").write_text('#include "math.h"\n' + (folder / "Multi.ino").read_text())
    result = compile_sketch(folder, cache_dir=core_cache)
    assert result.hex.is_file()
    # An error in the second .ino is reported against that file.
    (folder / "b_loop.ino").write_text("void loop() { undefined_call(); }\n")
    with pytest.raises(CompileError) as caught:
        compile_sketch(folder, cache_dir=core_cache)
    errors = [d for d in caught.value.diagnostics if d.severity.value == "error"]
    assert (errors[0].file, errors[0].line) == (str(folder / "b_loop.ino"), 1)


def test_not_a_sketch_folder(tmp_path):
    (tmp_path / "Thing").mkdir()
    with pytest.raises(CompileError) as caught:
        compile_sketch(tmp_path / "Thing")
    assert "has no Thing.ino" in caught.value.diagnostics[0].message
