"""Script ints kept in a byte on the Shield-Bot (commonlang/backends/cpp/narrow.py):
only a variable set to byte-sized constants alone and only compared, a counter
reset at a byte-sized limit (the team service's repeat count) or one counted once
equal to a constant (a run-once flag), which never pass 255; any other use keeps its 32 bits (in arithmetic a byte would meet the AVR's
16-bit int, and an int8_t prints as a character)."""

from __future__ import annotations

import pytest

from commonlang.driver import CompileOptions, compile_file

SCRIPT = """script Bytes targets (ArduinoShieldBot, ShieldBot1) {
    int state = 0;
    int sign = 0;
    int counted = 0;
    int scaled = 0;
    int shown = 0;
    int large = 0;
    int shadowed = 0;
    int tick = 0;
    int wide = 0;
    int high = 0;
    int once = 0;
    int reset = 0;
    int twice = 0;

    void bump() {
        reset = 7;
    }

    void loop() {
        if (once == 0) {
            Delay(1);
            once++;
        }
        if (reset == 0) {
            bump();
            reset++;
        }
        if (twice == 254) {
            twice++;
            twice++;
        }
        tick = tick + 1;
        boolean again = tick >= 10;
        if (again) {
            tick = 0;
        }
        wide = wide + 1;
        boolean over = wide >= 300;
        if (over) {
            wide = 0;
        }
        high = high + 1;
        boolean full = high >= 10;
        if (full) {
            high = 255;
        }
        state = 2;
        if (state == 1) {
            state = 0;
        }
        sign = -1;
        if (sign < 0) {
            sign = 1;
        }
        counted++;
        scaled = 3;
        Log("" + scaled * 100000);
        shown = 4;
        Log("shown " + shown);
        large = 300;
        if (large > 1) {
            large = 1;
        }
        shadowed = 1;
        if (shadowed == 1) {
            int shadowed = 5;
            Delay(shadowed);
        }
    }
}

metamethodscollection {
    meta void Log(string text);
    meta void Delay(int time);
}
"""


@pytest.fixture(scope="module")
def sketch(tmp_path_factory):
    script = tmp_path_factory.mktemp("bytes") / "Bytes.commonlang"
    script.write_text(SCRIPT, encoding="utf-8")
    (output,) = compile_file(script, CompileOptions()).outputs
    return output.text


@pytest.mark.parametrize(("name", "kind"), [
    ("state", "uint8_t"), ("sign", "int8_t"), ("counted", "int32_t"), ("scaled", "int32_t"),
    ("shown", "int32_t"), ("large", "int32_t"),
    # (the block's own `shadowed` is another variable, and an int32_t of its own)
    ("shadowed", "uint8_t"),
    # counted to 10 and reset: a byte; to 300, or reset to 255 (which counts on to
    # 256): 32 bits
    ("tick", "uint8_t"), ("wide", "int32_t"), ("high", "int32_t"),
    # counted once equal to a constant: a byte; not when a method called in between
    # may change it, nor when counted twice there
    ("once", "uint8_t"), ("reset", "int32_t"), ("twice", "int32_t")])
def test_only_a_compared_variable_of_byte_constants_is_a_byte(sketch, name, kind):
    (declared,) = [line for line in sketch.splitlines()
                   if line.endswith(f" {name} = 0;") and not line.startswith(" ")]
    assert declared == f"{kind} {name} = 0;"
    assert "int32_t shadowed_ = 5;" in sketch
