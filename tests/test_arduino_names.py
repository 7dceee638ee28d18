"""The names a sketch sees (commonlang/platforms/arduino/targets/arduino/core_names.txt): current with the installed
toolchain, read correctly from headers, and kept away from user identifiers."""

from __future__ import annotations

import importlib.util


from colc_testing import ROOT
from commonlang import targets
from commonlang.driver import compile_file

_spec = importlib.util.spec_from_file_location("arduino_names", ROOT / "tools" / "arduino_names.py")
arduino_names = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(arduino_names)


def test_the_committed_lists_are_what_the_toolchain_says():
    # (needs avr-g++ and the Arduino core, as every firmware test: a missing one fails)
    for path, text in arduino_names.current_texts().items():
        assert path.read_text() == text, \
            f"{path.name} is out of date: run python tools/arduino_names.py"


def test_file_scope_names_are_declarations_not_parameters_or_members():
    text = '''
    extern "C" { int scanf(const char *format, ...); typedef int fpos_t; }
    namespace detail { long helper(long value); }
    class Print { public: int write(unsigned char byte); int count; };
    enum LookaheadMode { SKIP_ALL, SKIP_NONE = 1 };
    template <typename T> T clampTo(T low, T high) { int inside = 0; return low; }
    extern volatile unsigned long timer0_millis;
    int (*handler)(int code);
    '''
    names = arduino_names.file_scope_names(text)
    assert {"scanf", "fpos_t", "helper", "Print", "LookaheadMode", "SKIP_ALL", "SKIP_NONE",
            "clampTo", "timer0_millis"} <= names
    assert not names & {"format", "value", "write", "byte", "count", "T", "low", "inside",
                        "code"}


def test_macros_and_symbols_are_read_by_name():
    defines = "#define cli() __asm__ (\"cli\")\n#define PI 3.14\n#define EMPTY\n"
    assert arduino_names.macro_names(defines) == {"cli", "PI", "EMPTY"}
    assert arduino_names.macro_names(defines, with_parameters=False) == {"PI", "EMPTY"}
    nm = ("00000000 T timer0_millis\n00000000 W serialEventRun()\n00000000 U free\n"
          "00000000 T String::concat(char)\n00000000 T makeWord(unsigned int)\n"
          "00000000 T operator new(unsigned int)\n")
    assert arduino_names.symbol_names(nm) == {"timer0_millis", "serialEventRun", "makeWord"}


def test_the_arduino_target_reserves_what_the_sketch_sees():
    reserved = targets.load("arduino").reserved
    # one of each source, and the names the differential tester found clashing
    assert {"scanf", "isdigit", "makeWord", "timer0_millis", "cli", "pgm_read_byte",
            "loop_until_bit_is_set", "clockCyclesPerMicrosecond", "eeprom_write_byte",
            "memcpy_P", "ptrdiff_t", "serialEvent", "colcDiv", "class"} <= reserved
    assert "sleep" not in reserved     # not an avr-libc name (tests/test_lowering.py)
    keywords = targets.load("arduino").keywords
    assert {"NULL", "HIGH", "PORTB", "class"} <= keywords
    assert not keywords & {"degrees", "cli", "delay"}      # macros with parameters, functions


def test_a_user_method_named_like_libc_is_renamed_and_called(tmp_path):
    # `scanf("1")` would pick libc's scanf(const char *, ...) over a user
    # String scanf(String): an exact match beats a conversion
    script = tmp_path / "Clash.commonlang"
    script.write_text(
        "script Clash targets (ArduinoShieldBot, ShieldBot1) {\n"
        "    int timer0_millis = 0;\n"
        "    string scanf(string a) { return a + \"!\"; }\n"
        "    void setup() { Log(scanf(\"1\") + timer0_millis); }\n"
        "    void loop() { }\n"
        "}\n"
        "metamethodscollection {\n    meta void Log(string text);\n}\n")
    cpp = next(o.text for o in compile_file(script).outputs if o.target.name == "arduino")
    assert "String scanf_(String a) {" in cpp and "scanf_(" in cpp.split("void setup()")[1]
    assert "int32_t timer0_millis_ = 0;" in cpp
