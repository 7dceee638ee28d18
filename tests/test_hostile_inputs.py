"""Input meant to break colc gets a located error (file:line:col), or a program that
compiles; never a traceback, a hang, or a file written before every check passed
(issue 13). Speed is kept linear by counting steps, not by timing."""

from __future__ import annotations

import py_compile
import shutil

import pytest

from colc_testing import ROOT, run_colc, SHIPPED_ROBOTS
from commonlang.diagnostics import CompileError
from commonlang.driver import compile_file
from commonlang.frontend import constant_eval
from commonlang.frontend.checker import MAX_BRACKETED, MAX_EXPRESSION_DEPTH, MAX_LOOP_NESTING
from commonlang.frontend.parser import MAX_NESTING
from commonlang.frontend.source import MAX_SOURCE_BYTES
from commonlang.middle.operand_order import Ordering

PAIRS = "(ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1)"
TAIL = "    void loop() { }\n}\nmetamethodscollection {\n    meta void Log(string text);\n}\n"


def script(tmp_path, body, globals_="    int g = 0;\n", name="Hostile"):
    path = tmp_path / f"{name}.commonlang"
    path.write_text(f"script {name} targets {PAIRS} {{\n{globals_}{body}{TAIL}")
    return path


def errors(path):
    with pytest.raises(CompileError) as caught:
        compile_file(path)
    return [(d.line, d.col, d.message) for d in caught.value.diagnostics]


def outputs(path):
    return {o.target.name: o.text for o in compile_file(path).outputs}


def python_compiles(text, tmp_path):
    program = tmp_path / "program.py"
    program.write_text(text)
    py_compile.compile(str(program), doraise=True)


# ----- integer literals ------------------------------------------------------------

@pytest.mark.parametrize("digits", [11, 4301, 100_000])
def test_an_integer_literal_of_any_length_is_a_located_error(tmp_path, digits):
    # CPython refuses int() of 4,301 digits or more: that was a traceback
    path = script(tmp_path, f"    void setup() {{ g = {'7' * digits}; }}\n")
    [(line, col, message)] = errors(path)
    assert (line, col) == (3, 24)
    assert message.startswith("integer literal ") and message.endswith(
        "does not fit in a 32-bit int")
    assert len(message) < 120       # the digits are not all repeated


def test_a_long_line_is_shown_around_the_caret(tmp_path):
    from commonlang.diagnostics import render

    path = script(tmp_path, f"    void setup() {{ g = {'7' * 100_000}; }}\n")
    with pytest.raises(CompileError) as caught:
        compile_file(path)
    [diagnostic] = caught.value.diagnostics
    lines = path.read_text().splitlines()
    shown = render(diagnostic, lines).splitlines()
    assert shown[1] == "    3 |     void setup() { g = " + "7" * 97 + "..."
    assert shown[2] == "      |" + " " * 24 + "^" + "~" * 96
    # a caret far into the line: the window moves with it
    far = type(diagnostic)(diagnostic.severity, "x", diagnostic.file, 3, 50_000)
    assert render(far, lines).splitlines()[1:] == ["    3 | ..." + "7" * 120 + "...",
                                                   "      |" + " " * 44 + "^"]


def test_a_user_errno_is_renamed_for_cores_whose_c_library_makes_it_a_macro(tmp_path):
    # found by bench/fuzz.py on the host stand-in (glibc's errno is a macro)
    path = script(tmp_path, "    void setup() { errno = 1; }\n", globals_="    int errno = 0;\n")
    # (an int only ever set to a byte constant is kept in a byte: backends/cpp/narrow.py)
    assert "\nuint8_t errno_ = 0;\n" in outputs(path)["arduino"]


def test_leading_zeros_do_not_make_a_literal_too_big(tmp_path):
    path = script(tmp_path, f"    void setup() {{ g = {'0' * 5000}42; }}\n")
    assert "g = 42;" in outputs(path)["arduino"]


# ----- long expressions: linear, with a limit --------------------------------------

def counting(monkeypatch, owner, name):
    calls = [0]
    original = getattr(owner, name)

    def counted(*args, **kwargs):
        calls[0] += 1
        return original(*args, **kwargs)

    monkeypatch.setattr(owner, name, counted)
    return calls


def test_a_5000_term_constant_sum_is_folded_in_linear_steps(tmp_path, monkeypatch):
    # issue 13: 29-47 s and ~9 million evaluations before each node kept its value
    steps = counting(monkeypatch, constant_eval, "_evaluate")
    path = script(tmp_path, f"    void setup() {{ g = {' + '.join(['1'] * 5000)}; }}\n")
    texts = outputs(path)
    assert "g = 5000;" in texts["arduino"]
    assert steps[0] <= 2 * 5000
    python_compiles(texts["python_ev3"], tmp_path)


def test_operand_order_asks_each_operand_once(tmp_path, monkeypatch):
    # a chain of calls and globals on C++: every level asked about the whole subtree
    steps = counting(monkeypatch, Ordering, "_facts_of")
    terms = " + ".join(["f()", "g"] * 500)
    path = script(tmp_path, f"    int f() {{ g++; return g; }}\n"
                            f"    void setup() {{ g = {terms}; }}\n")
    outputs(path)
    assert steps[0] <= 10 * 1000        # each subtree again at every level: ~500,000


def test_the_deepest_expression_allowed_compiles_on_every_target(tmp_path):
    terms = " + ".join(["g"] * (MAX_EXPRESSION_DEPTH + 1))      # 1,000 operators
    path = script(tmp_path, f"    void setup() {{ while (g < 3) {{ g = {terms}; }} }}\n")
    python_compiles(outputs(path)["python_ev3"], tmp_path)


def test_a_deeper_expression_is_an_error_at_the_operator_past_the_limit(tmp_path):
    terms = ["g"] * 5000
    path = script(tmp_path, f"    void setup() {{ g = {' + '.join(terms)}; }}\n")
    [(line, col, message)] = errors(path)
    # the operator after the 1,000th: columns count "g + " per term from column 24
    assert (line, col) == (3, 24 + 4 * MAX_EXPRESSION_DEPTH + 2)
    assert message == f"expression more than {MAX_EXPRESSION_DEPTH} operators deep"


@pytest.mark.parametrize("shape, make", [
    ("unary minus", lambda n: "g = " + "- " * n + "g;"),
    ("division", lambda n: "g = g" + " / 3" * n + ";"),
    ("comparison", lambda n: "boolean b = g == 1" + " == true" * (n - 1) + ";"),
])
def test_what_the_generated_code_brackets_has_a_limit_python_compiles(tmp_path, shape, make):
    # found by bench/fuzz.py: 2,000 unary minuses were -(-(-...)) in Python, past its
    # 200 nested brackets, with no bracket in the script
    allowed = script(tmp_path, f"    void setup() {{ {make(MAX_BRACKETED)} }}\n")
    python_compiles(outputs(allowed)["python_ev3"], tmp_path)
    refused = script(tmp_path, f"    void setup() {{ {make(3000)} }}\n", name="Refused")
    found = errors(refused)        # (and, at 1,000 levels, the expression depth limit)
    assert any(line == 3 and message.startswith(
        f"calls, unary operators, divisions and comparisons nested more than {MAX_BRACKETED}")
        for line, _col, message in found), found


# ----- nesting -----------------------------------------------------------------------

def test_brackets_nested_too_deep_are_an_error_at_the_first_bracket_too_many(tmp_path):
    # script { and setup() { are two levels; the first '(' is at column 24
    path = script(tmp_path, f"    void setup() {{ g = {'(' * 3000}1{')' * 3000}; }}\n")
    [(line, col, message)] = errors(path)
    assert (line, col) == (3, 24 + MAX_NESTING - 2)
    assert message == f"brackets nested more than {MAX_NESTING} deep"


def test_brackets_in_strings_and_comments_do_not_count(tmp_path):
    path = script(tmp_path, f'    // {"(" * 100}\n    /* {"{" * 100} */\n'
                            f'    void setup() {{ Log("{"(" * 100}"); }}\n')
    assert outputs(path)


def test_loops_nested_too_deep_are_an_error_at_the_loop_too_many(tmp_path):
    loops = MAX_LOOP_NESTING + 1
    path = script(tmp_path, "    void setup() {" + " while (g == 0) {" * loops + " g = 1;"
                  + " }" * loops + " }\n")
    [(line, col, message)] = errors(path)
    assert (line, col) == (3, 19 + 17 * MAX_LOOP_NESTING + 1)
    assert message == f"loops nested more than {MAX_LOOP_NESTING} deep"


def test_the_most_nested_loops_allowed_compile_in_python(tmp_path):
    # CPython: "too many statically nested blocks" from 21
    loops = MAX_LOOP_NESTING
    path = script(tmp_path, "    void setup() {" + " for (int i = 0; i < 2; i++) {" * loops
                  + " g = 1;" + " }" * loops + " }\n")
    python_compiles(outputs(path)["python_ev3"], tmp_path)


@pytest.mark.parametrize("shape", ["else-if", "unary"])
def test_other_deep_shapes_end_in_a_located_error(tmp_path, shape):
    body = {"else-if": "    void setup() { if (g == 0) { }" + " else if (g == 1) { }" * 20000
                       + " }\n",
            "unary": "    void setup() { g = " + "- " * 30000 + "g; }\n"}[shape]
    [(line, col, message)] = errors(script(tmp_path, body))
    assert line == 3 and col > 1
    assert message == "expressions or statements are nested too deeply to compile"


# ----- huge and endless files ----------------------------------------------------------

def test_build_of_dev_zero_is_a_clean_error_and_writes_nothing(tmp_path):
    done = run_colc("build", "/dev/zero", "-o", tmp_path / "out", timeout=60)
    assert done.returncode == 1
    assert "/dev/zero: error[E0004]: CommonLang file is larger than 2 MiB" in done.stderr
    assert "Traceback" not in done.stderr and not (tmp_path / "out").exists()


def test_a_file_just_over_the_limit_is_refused_and_one_at_it_is_read(tmp_path):
    head = f"script Big targets {PAIRS} {{\n{TAIL}//"
    path = tmp_path / "Big.commonlang"
    path.write_text(head + "x" * (MAX_SOURCE_BYTES - len(head)))
    compile_file(path)
    path.write_text(head + "x" * (MAX_SOURCE_BYTES - len(head) + 1))
    [(line, col, message)] = errors(path)
    assert message.startswith("CommonLang file is larger than 2 MiB")


# ----- every check before anything is written -----------------------------------------

def test_compile_for_an_unknown_board_writes_nothing(tmp_path):
    out = tmp_path / "out"
    done = run_colc("build", ROOT / "examples" / "MyScript.commonlang", "-o", out,
                    "--compile", "--board", "zx81")
    assert done.returncode == 1
    assert "unknown board 'zx81'" in done.stderr and "wrote" not in done.stderr
    assert not out.exists()


def test_a_sketch_gcc_refuses_writes_nothing(tmp_path):
    # a native body the C++ compiler rejects: found by --compile before any write
    robots = tmp_path / "robots"
    robots.mkdir()
    for file in SHIPPED_ROBOTS.glob("*.xml"):
        shutil.copy(file, robots)
    kind = robots / "ArduinoShieldBot.xml"
    text = kind.read_text()
    kind.write_text(text.replace("<body>", "<body>\n    this is not C++;", 1))
    out = tmp_path / "out"
    done = run_colc("build", ROOT / "examples" / "MyScript.commonlang", "-o", out,
                    "--compile", "--config-path", robots,
                    env={"COLC_PATH": str(robots)})
    assert done.returncode == 1, done.stderr
    assert "ArduinoShieldBot.xml:" in done.stderr and "this is not C++" in done.stderr
    assert "nothing was written" in done.stderr and "Traceback" not in done.stderr
    assert not out.exists()


# ----- names in robot files ---------------------------------------------------------

def robots_with(tmp_path, edits):
    """The shipped robot files copied into the script's folder with `edits`
    ({file: [(old, new)]}); returns the script, which finds them there first."""
    for name in ("ArduinoShieldBot", "ShieldBot1", "LegoMindstormsEV3", "EV3_1"):
        text = (SHIPPED_ROBOTS / f"{name}.xml").read_text()
        for old, new in edits.get(name, []):
            assert old in text
            text = text.replace(old, new, 1)
        (tmp_path / f"{name}.xml").write_text(text)
    shutil.copy(ROOT / "examples" / "MyScript.commonlang", tmp_path)
    return tmp_path / "MyScript.commonlang"


def robot_errors(path):
    with pytest.raises(CompileError) as caught:
        compile_file(path)
    return {(d.file.rsplit("/", 1)[-1], d.line, d.message) for d in caught.value.diagnostics}


def line_of(path, text):
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if text in line)


@pytest.mark.parametrize("file, old, name, why", [
    ("EV3_1", 'name="LEFT_MOTOR_PORT"', "class", "a Python keyword"),
    ("EV3_1", 'name="LEFT_MOTOR_PORT"', "None", "a Python keyword"),
    ("EV3_1", 'name="LEFT_MOTOR_PORT"', "_wrap", "colc's generated code defines it"),
    ("EV3_1", 'name="LEFT_MOTOR_PORT"', "str", "a name the program's language or libraries "
                                               "define"),
    ("ShieldBot1", 'name="LEFT_SERVO_PIN"', "setup", "colc's generated code defines it"),
    ("ShieldBot1", 'name="LEFT_SERVO_PIN"', "loop", "colc's generated code defines it"),
    ("ShieldBot1", 'name="LEFT_SERVO_PIN"', "delay", "a name the program's language or "
                                                     "libraries define"),
    ("ShieldBot1", 'name="LEFT_SERVO_PIN"', "class", "a C++ keyword or a macro without "
                                                     "parameters"),
    ("ShieldBot1", 'name="LEFT_SERVO_PIN"', "HIGH", "a C++ keyword or a macro without "
                                                    "parameters"),
])
def test_a_robot_constant_with_a_reserved_name_is_an_error_at_its_line(tmp_path, file, old,
                                                                       name, why):
    path = robots_with(tmp_path, {file: [(old, f'name="{name}"')]})
    line = line_of(tmp_path / f"{file}.xml", f'name="{name}"')
    target = "python_ev3" if file == "EV3_1" else "arduino"
    assert (f"{file}.xml", line, f"constant '{name}' is a reserved name of target {target} "
            f"({why}), so the program would not compile") in robot_errors(path)


def test_a_metamethod_parameter_that_is_a_keyword_is_an_error(tmp_path):
    kind = (SHIPPED_ROBOTS / "LegoMindstormsEV3.xml").read_text()
    first_param = kind[kind.index("<param "):kind.index("/>", kind.index("<param ")) + 2]
    path = robots_with(tmp_path, {"LegoMindstormsEV3": [(
        first_param, first_param.replace(first_param.split('name="')[1].split('"')[0],
                                         "lambda"))]})
    found = robot_errors(path)
    assert any(f == "LegoMindstormsEV3.xml" and "parameter 'lambda' of metamethod" in m
               and "(a Python keyword)" in m for f, _, m in found), found


def test_a_metamethod_with_two_parameters_of_one_name_is_an_error(tmp_path):
    param = '<param name="time" type="int"/>'
    path = robots_with(tmp_path, {"ArduinoShieldBot": [(param, param + param)]})
    assert any(f == "ArduinoShieldBot.xml" and m.startswith("metamethod '")
               and m.endswith("has two parameters named 'time'") for f, _, m in robot_errors(path))


def test_a_metamethod_parameter_named_like_a_plain_macro_is_an_error(tmp_path):
    # found by bench/fuzz.py: `void MoveForward(int32_t NULL)` is `int32_t __null`
    param = '<param name="time" type="int"/>'
    path = robots_with(tmp_path, {"ArduinoShieldBot": [(param, param.replace("time", "NULL"))]})
    assert any(f == "ArduinoShieldBot.xml" and "parameter 'NULL' of metamethod" in m
               and "(a C++ keyword or a macro without parameters)" in m
               for f, _, m in robot_errors(path))


def test_a_parameter_may_shadow_a_library_name(tmp_path):
    # ArduinoShieldBot's TurnLeft(int degrees): degrees is an Arduino macro, but one
    # taking arguments, so a parameter of that name compiles
    path = robots_with(tmp_path, {})
    assert compile_file(path).outputs


def test_a_robot_name_taken_twice_is_an_error(tmp_path):
    path = robots_with(tmp_path, {"ShieldBot1": [('name="LEFT_SERVO_PIN"',
                                                  'name="MoveForward"')]})
    assert any(f == "ShieldBot1.xml" and m.startswith(
        "constant 'MoveForward' has the name of the metamethod 'MoveForward' at ")
        for f, _, m in robot_errors(path))


@pytest.mark.parametrize("file, old", [("ArduinoShieldBot", 'helper name="driveFor"'),
                                       ("ShieldBot1", 'assign name="RIGHT_SERVO_PIN"')])
def test_a_name_driveFor_uses_renamed_to_a_c_library_function_is_an_error(tmp_path, file, old):
    """The only robot-file names the Shield-Bot's driveFor uses are its own and the
    servo pins' (a long atheris run once reported "too few arguments to function
    'int isdigit(int)'" in driveFor; no single rename reproduces it today): each
    renamed everywhere to that C function is an error at the robot file's line,
    not a sketch avr-g++ refuses."""
    kind, name = old.split(" name=")
    path = robots_with(tmp_path, {})
    for robot in ("ArduinoShieldBot", "ShieldBot1"):
        xml = tmp_path / f"{robot}.xml"
        xml.write_text(xml.read_text().replace(name.strip('"'), "isdigit"))
    what = "helper" if kind == "helper" else "constant"
    line = line_of(tmp_path / f"{file}.xml", f'{kind} name="isdigit"')
    assert (f"{file}.xml", line, f"{what} 'isdigit' is a reserved name of target arduino (a "
            "name the program's language or libraries define), so the program would not "
            "compile") in robot_errors(path)


def test_a_program_name_too_long_for_the_file_system_is_an_error_at_the_script(tmp_path):
    # found by the atheris run: a 250-character script name made the Shield-Bot's
    # sketch folder 260 bytes long, which the write refused after every check
    name = "Paren" * 50
    path = tmp_path / "Long.commonlang"
    path.write_text(f"script {name} targets (ArduinoShieldBot, ShieldBot1), "
                    "(LegoMindstormsEV3, EV3_1) {\n    void loop() { MoveForward(10); }\n}\n"
                    "metamethodscollection { meta void MoveForward(int time); }\n")
    (tmp_path / "build").mkdir()
    result = run_colc("build", path.name, cwd=tmp_path)
    assert result.returncode == 1
    assert "Long.commonlang:1:8: error[E0503]: the program of target pair (ArduinoShieldBot, " \
           "ShieldBot1) would be written to a file or folder name of 260 bytes; at most " \
           "240 can be written" in result.stderr
    assert "(LegoMindstormsEV3, EV3_1) would be written to a file or folder name of 258" \
        in result.stderr
    assert "Traceback" not in result.stderr
    assert list((tmp_path / "build").iterdir()) == []
    # a name that fits is built
    path.write_text(path.read_text().replace(name, "Paren" * 40))
    assert run_colc("build", path.name, cwd=tmp_path).returncode == 0
