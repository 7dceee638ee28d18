"""A string literal of a quarter of a megabyte builds, and means what it says in
every back end (bench/bench_compiler.py measures the 2 MiB one's time and memory)."""

from __future__ import annotations

import ast
import re

from colc_testing import ROOT, run_colc

SIZE = 256 * 1024


def _script(literal_source):
    text = (ROOT / "examples" / "MyScript.commonlang").read_text()
    text = text.replace("metamethodscollection {",
                        "metamethodscollection {\n    meta void Log(string text);", 1)
    return text.replace("ReadSensors();", f'ReadSensors();\n        Log("{literal_source}");', 1)


def _built(tmp_path, literal_source):
    path = tmp_path / "Huge.commonlang"
    path.write_text(_script(literal_source))
    done = run_colc("build", path, "-o", tmp_path / "build", timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    python = (tmp_path / "build" / "LegoMindstormsEV3" / "MyScriptEV3_1.py").read_text()
    sketch = next((tmp_path / "build" / "ArduinoShieldBot").glob("*/*.ino")).read_text()
    return python, sketch


def _longest_python_string(code):
    return max((node.value for node in ast.walk(ast.parse(code))
                if isinstance(node, ast.Constant) and isinstance(node.value, str)), key=len)


def test_a_quarter_megabyte_literal_builds_for_every_target(tmp_path):
    value = ("robot says hi " * (SIZE // 14 + 1))[:SIZE]
    python, sketch = _built(tmp_path, value)
    assert _longest_python_string(python) == value
    assert f'"{value}"' in sketch


def test_a_literal_of_escapes_keeps_each_of_them(tmp_path):
    # every other character an escape: the worst case for a scanner of strings
    source = "a\\n\\tb\\\\\\\"" * (SIZE // 10)
    value = "a\n\tb\\\"" * (SIZE // 10)
    python, sketch = _built(tmp_path, source)
    assert _longest_python_string(python) == value
    found = max(re.findall(r'"((?:[^"\\\n]|\\.)*)"', sketch), key=len)
    assert found == source
