"""gcc's and the linker's messages become colc diagnostics that point where `#line` says."""

from __future__ import annotations

import io

import pytest

from commonlang.cli.main import Console
from commonlang.diagnostics import CompileError, Severity
from commonlang.platforms.arduino import compile_sketch
from commonlang.platforms.arduino.firmware.gcc_messages import parse_gcc_output

ROBOT_XML = """\
<robotKind name="ShieldBot">
  <metamethod name="MoveForward">
    <arduino>
      driveFor(1700, 1300, time);
    </arduino>
  </metamethod>
  <code>wheelSpeed = undeclaredSpeed + 1;</code>
</robotKind>
"""


def broken_sketch(robot_xml):
    return f"""\
int wheelSpeed = 0;

void setup() {{
  pinMode(13, OUTPUT);
}}

void loop() {{
#line 7 "{robot_xml}"
  wheelSpeed = undeclaredSpeed + 1;
#line 11 "Broken.ino"
  digitalWrite(13, HIGH);
}}
"""


def test_error_after_line_directive_names_the_robot_file(make_sketch, tmp_path, core_cache):
    robot_xml = tmp_path / "robot.xml"
    robot_xml.write_text(ROBOT_XML)
    sketch = make_sketch("Broken", broken_sketch(robot_xml))
    with pytest.raises(CompileError) as caught:
        compile_sketch(sketch, cache_dir=core_cache)
    errors = [d for d in caught.value.diagnostics if d.severity is Severity.ERROR]
    assert len(errors) == 1
    error = errors[0]
    assert (error.file, error.line) == (str(robot_xml), 7)
    assert "'undeclaredSpeed' was not declared" in error.message
    # gcc's column counts the generated C++ line, not the XML line: not kept.
    assert error.col == 0
    assert "in function 'void loop()'" in error.notes


def test_cli_shows_the_robot_file_line(make_sketch, tmp_path, core_cache):
    robot_xml = tmp_path / "robot.xml"
    robot_xml.write_text(ROBOT_XML)
    sketch = make_sketch("Broken", broken_sketch(robot_xml))
    with pytest.raises(CompileError) as caught:
        compile_sketch(sketch, cache_dir=core_cache)
    err = io.StringIO()
    Console(out=io.StringIO(), err=err).diagnostics(caught.value.diagnostics)
    text = err.getvalue()
    assert f"{robot_xml}:7: error[E0802]: 'undeclaredSpeed' was not declared in this scope" in text
    assert "    7 |   <code>wheelSpeed = undeclaredSpeed + 1;</code>" in text


def test_relative_line_file_is_tied_to_the_sketch_folder(make_sketch, core_cache):
    # Generated sketches name themselves without a folder: #line 11 "Broken.ino".
    sketch = make_sketch("Broken", broken_sketch("robot.xml").replace(
        "digitalWrite(13, HIGH);", "digitalWrite(13, HIGH)"))
    with pytest.raises(CompileError) as caught:
        compile_sketch(sketch, cache_dir=core_cache)
    located = {(d.file, d.line) for d in caught.value.diagnostics
               if d.severity is Severity.ERROR}
    assert ("robot.xml", 7) in located                       # no such file: left alone
    assert any(file == str(sketch / "Broken.ino") and line in (11, 12)
               for file, line in located)


def test_undefined_function_at_link_time_points_at_the_script(make_sketch, tmp_path,
                                                              core_cache):
    script = tmp_path / "Patrol.commonlang"
    script.write_text("script Patrol {\n  void loop() {\n    Wander();\n  }\n}\n")
    sketch = make_sketch("Linker", f"""\
void Wander();
void setup() {{}}
void loop() {{
#line 3 "{script}"
  Wander();
}}
""")
    with pytest.raises(CompileError) as caught:
        compile_sketch(sketch, cache_dir=core_cache)
    errors = [d for d in caught.value.diagnostics if d.severity is Severity.ERROR]
    assert [(d.file, d.line, d.message) for d in errors] == [
        (str(script), 3, "undefined reference to 'Wander()'")]


GCC_OUTPUT = """\
In file included from /usr/share/arduino/hardware/arduino/avr/cores/arduino/Arduino.h:28:0,
                 from <command-line>:0:
/s/Big/Big.ino:1:28: error: size of array 'table' is too large
/s/robot.xml: In function 'void loop()':
/s/robot.xml:8:3: error: 'x' was not declared in this scope
/s/Bad/Bad.ino:2:6: note: declared here
/s/robot.xml:9:4: warning: unused variable 'y' [-Wunused-variable]
In file included from /s/X/X.ino:3:0:
/s/lib/Foo.h:2:10: fatal error: Bar.h: No such file or directory
compilation terminated.
/tmp/ccYiiFX6.ltrans0.ltrans.o: In function `main':
/s/P.commonlang:3: undefined reference to `helper(int)'
<artificial>:(.text.loop+0x2): undefined reference to `foo'
/usr/lib/gcc/avr/5.4.0/../../../avr/bin/ld: big.elf section `.text' will not fit in region `text'
collect2: error: ld returned 1 exit status
avr-g++: error: nothere.cpp: No such file or directory
"""


def test_parse_every_kind_of_line():
    got = [(d.severity.value, d.file, d.line, d.col, d.message, d.notes)
           for d in parse_gcc_output(GCC_OUTPUT)]
    assert got == [
        ("error", "/s/Big/Big.ino", 1, 28, "size of array 'table' is too large", ()),
        ("error", "/s/robot.xml", 8, 0, "'x' was not declared in this scope",
         ("in function 'void loop()'",)),
        ("note", "/s/Bad/Bad.ino", 2, 6, "declared here", ()),
        ("warning", "/s/robot.xml", 9, 0, "unused variable 'y' [-Wunused-variable]",
         ("in function 'void loop()'",)),
        ("error", "/s/lib/Foo.h", 2, 10, "Bar.h: No such file or directory",
         ("in file included from /s/X/X.ino:3",)),
        ("error", "/s/P.commonlang", 3, 0, "undefined reference to 'helper(int)'", ()),
        ("error", "", 0, 0, "undefined reference to 'foo'", ()),
        ("error", "", 0, 0, "ld: big.elf section '.text' will not fit in region 'text'", ()),
        ("error", "", 0, 0, "avr-g++: nothere.cpp: No such file or directory", ()),
    ]


def test_unknown_text_is_kept_as_a_note():
    diagnostics = parse_gcc_output("something gcc never said before\n")
    assert [(d.severity, d.message) for d in diagnostics] == [
        (Severity.NOTE, "something gcc never said before")]
