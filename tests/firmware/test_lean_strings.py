"""No Arduino String unless the script stores strings (commonlang/backends/cpp/
printable.py): a metamethod whose body only prints its string parameter takes the
pieces of a concatenation and prints them in turn, so a sketch that only logs
numbers next to text links no malloc and no String class. The printed bytes are the
same (tests/test_semantics.py runs every concatenation of
docs/language.md#types-in-expressions through this path on the host, the Uno in simavr and Python).
"""

from __future__ import annotations

import re
import subprocess

from colc_testing import EXAMPLES, run_colc

from commonlang.backends.cpp.backend import CppBackend
from commonlang.backends.cpp.printable import printable_parameters
from commonlang.robots.model import NativeCode


class Impl:
    def __init__(self, name, params, body):
        self.name, self.params = name, params
        self.body = NativeCode(body, "Kind.xml", 1)


def test_a_parameter_that_is_only_printed_is_printable():
    found = printable_parameters([
        Impl("Log", [("string", "text")], "serialStart();\nSerial.println(text);"),
        Impl("Say", [("int", "n"), ("string", "text")],
             "Serial.print(n);\nSerial.print( text );  // text, again\nSerial.println(text);"),
    ], CppBackend.not_code)
    assert found == {"Log": frozenset({0}), "Say": frozenset({1})}


def test_any_other_use_keeps_the_string():
    found = printable_parameters([
        Impl("Keep", [("string", "text")], "last = text;\nSerial.println(text);"),
        Impl("Size", [("string", "text")], "Serial.println(text.length());"),
        Impl("Twice", [("string", "text")], "Serial.println(text + text);"),
        Impl("Unused", [("string", "text")], "Serial.println(\"text\");"),
    ], CppBackend.not_code)
    assert found == {}


def _symbols(elf):
    """The symbols the image defines (a weak reference it does not resolve, such as
    the serial ring's to __malloc_heap_end, links nothing)."""
    done = subprocess.run(["avr-nm", "-C", "--defined-only", str(elf)], capture_output=True,
                          text=True, check=True)
    return done.stdout


def test_bump_counter_links_no_heap_and_no_string(tmp_path):
    (example,) = [e for e in EXAMPLES if e.stem == "BumpCounter"]
    built = run_colc("build", example, "--compile", "--target", "ShieldBot1", "-o", tmp_path,
                     timeout=300)
    assert built.returncode == 0, built.stderr
    (elf,) = tmp_path.rglob("*.elf")
    symbols = _symbols(elf)
    # the pieces are printed as they are: the F() text straight from flash
    assert "SerialRing::print(__FlashStringHelper const*)" in symbols
    for absent in ("malloc", "realloc", "String::"):
        assert absent not in symbols, f"{absent} is linked"


def test_relays_team_program_links_no_heap_and_no_string(tmp_path):
    """The Shield-Bot's part of a team sends and asks for computed hand-over texts
    ("g1handover1#" + round): each it sends is passed as its pieces and written into
    the bridge's line as they are (ColcMade, one send for all: no text is made), the
    queue keeps a received one as its form and round (the forms' table, which also
    holds the prefixes it sends), and each it asks for is passed as its form and
    round (ColcForm)."""
    (example,) = [e for e in EXAMPLES if e.stem == "Relay"]
    built = run_colc("build", example, "--compile", "--target", "ShieldBot1", "-o", tmp_path,
                     timeout=300)
    assert built.returncode == 0, built.stderr
    (elf,) = tmp_path.rglob("*.elf")
    symbols = _symbols(elf)
    assert " colcForms_ReceivedMessage_message\n" in symbols
    assert "bridgeTakeForm(unsigned char, long)" in symbols
    assert "bridgeSendMade<" in symbols
    assert "colcTextMake<" not in symbols
    for absent in ("malloc", "realloc", "String::"):
        assert absent not in symbols, f"{absent} is linked"


def test_a_script_that_stores_a_string_still_gets_one(tmp_path):
    script = tmp_path / "Keep.commonlang"
    script.write_text("script Keep targets (ArduinoShieldBot, ShieldBot1) {\n"
                      "    string last = \"\";\n"
                      "    void loop() {\n"
                      "        last = \"seen \" + 3;\n"
                      "        Log(last);\n"
                      "    }\n"
                      "}\n\n"
                      "metamethodscollection {\n"
                      "    meta void Log(string text);\n"
                      "}\n")
    built = run_colc("build", script, "--compile", "-o", tmp_path / "out", timeout=300)
    assert built.returncode == 0, built.stderr
    (elf,) = (tmp_path / "out").rglob("*.elf")
    assert "String::" in _symbols(elf)


def test_script_names_like_the_print_helpers_do_not_clash_with_them(tmp_path):
    """colcJoin/colcPrint/colcPrintln are the template's (commonlang/platforms/arduino/targets/arduino/target.toml
    reserves them): a script's variable or method of that name is renamed, and the
    sketch still compiles and prints through them."""
    script = tmp_path / "Clash.commonlang"
    script.write_text("script Clash targets (ArduinoShieldBot, ShieldBot1) {\n"
                      "    int colcPrint = 3;\n"
                      "    int colcJoin(int x) { return x + 1; }\n"
                      "    int colcPrintln() { return 7; }\n"
                      "    void loop() {\n"
                      "        Log(\"n \" + colcJoin(colcPrint));\n"
                      "        Log(\"m \" + colcPrintln());\n"
                      "    }\n"
                      "}\n\n"
                      "metamethodscollection {\n"
                      "    meta void Log(string text);\n"
                      "}\n")
    built = run_colc("build", script, "--compile", "-o", tmp_path / "out", timeout=300)
    assert built.returncode == 0, built.stderr
    (sketch,) = (tmp_path / "out").rglob("*.ino")
    text = sketch.read_text()
    assert "Log(colcJoin(F(\"n \"), colcJoin_(colcPrint_)));" in text
    assert "Log(colcJoin(F(\"m \"), colcPrintln_()));" in text


def test_a_sent_text_that_starts_or_ends_with_its_int_goes_as_its_pieces(tmp_path):
    """texts.made_parts: an int with no literal before it is passed an empty one
    (F(""), which the send writes as nothing), one with none after it a null
    pointer; the sketch compiles and makes no text (tests/sim/test_bridge_forms.py
    runs the pieces in the fleet)."""
    script = tmp_path / "Ends.commonlang"
    script.write_text("script Ends targets (ArduinoShieldBot, ShieldBot1) {\n"
                      "    int n = 7;\n"
                      "    void loop() {\n"
                      "        StartConnection();\n"
                      "        Publish(\"t\", n + \"x\");\n"
                      "        Publish(\"t\", \"y\" + n);\n"
                      "        Delay(20);\n"
                      "    }\n"
                      "}\n\n"
                      "metamethodscollection {\n"
                      "    meta void StartConnection();\n"
                      "    meta void Publish(string topic, string message);\n"
                      "    meta void Delay(int time);\n"
                      "}\n")
    built = run_colc("build", script, "--compile", "-o", tmp_path / "out", timeout=300)
    assert built.returncode == 0, built.stderr
    (sketch,) = (tmp_path / "out").rglob("*.ino")
    text = sketch.read_text(encoding="utf-8")
    # (the script's n is renamed: `n` means something to the core)
    assert re.search(r'colcMade\(F\(""\), n_*, F\("x"\)\)', text)
    assert re.search(r'colcMade\(F\("y"\), n_*, 0\)', text)
    assert "ColcText<" not in text
    (elf,) = (tmp_path / "out").rglob("*.elf")
    assert "bridgeSendMade<" in _symbols(elf)
