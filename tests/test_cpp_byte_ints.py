"""Script ints kept in a byte on the Shield-Bot (commonlang/backends/cpp/narrow.py):
only a variable set to byte-sized constants alone and only compared; any other use
keeps its 32 bits (in arithmetic a byte would meet the AVR's 16-bit int, and an
int8_t prints as a character)."""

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

    void loop() {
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
    ("shadowed", "uint8_t")])
def test_only_a_compared_variable_of_byte_constants_is_a_byte(sketch, name, kind):
    (declared,) = [line for line in sketch.splitlines()
                   if line.endswith(f" {name} = 0;") and not line.startswith(" ")]
    assert declared == f"{kind} {name} = 0;"
    assert "int32_t shadowed_ = 5;" in sketch
