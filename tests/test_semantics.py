"""Expression semantics (docs/language.md#same-on-every-robot) reproduced by every
target, run for real.

tests/fixtures/semantics/Semantics.commonlang logs one line per tricky expression
from setup(). EXPECTED below is the specification: each line worked out by hand
with C rules (truncating `/`, `%` with the dividend's sign, 32-bit int, the
precedence table of §4, short-circuit `&&`/`||`, concatenation left to right), never
taken from a target's output. The same program is then run three ways:

- the Python program (python_ev3 target), imported and its setup() called;
- the Arduino sketch compiled with the host g++ against the Arduino stand-in in
  tests/fixtures/host_arduino and run on the PC;
- the same sketch built by commonlang.platforms.arduino.compile_sketch with avr-gcc and the
  real Arduino core, and run in simavr, where a C `int` is 16 bits: only a sketch
  that really uses 32-bit ints prints the i32 lines right.

A compile or build failure fails the tests; nothing here skips.
"""

from __future__ import annotations

import difflib
import importlib.util
import io
import re
import shutil
import subprocess
import threading
from contextlib import redirect_stdout

import pytest
from colc_testing import FIXTURES

from commonlang.platforms.arduino import compile_sketch
from commonlang.driver import compile_file

SEMANTICS = FIXTURES / "semantics"
SCRIPT = SEMANTICS / "Semantics.commonlang"
HOST_ARDUINO = FIXTURES / "host_arduino"
SIMAVR_SECONDS = 20          # wall-clock bound; the whole log takes well under 1 s

# (rule, line) in the order setup() logs them.
EXPECTED = [
    # / truncates toward zero, % has the sign of the dividend (C), 7 / 2 style on
    # variables so nothing is folded, plus two folded literals and /= on a negative
    ("division", "div -7/2 -3"),
    ("division", "mod -7%2 -1"),
    ("division", "mod 7%-2 1"),
    ("division", "div -7/-2 3"),
    ("division", "div 7/-2 -3"),
    ("division", "mod -7%-2 -1"),
    ("division", "div lit -7/2 -3"),
    ("division", "mod lit -7%2 -1"),
    ("division", "div assign -3"),
    ("division", "sub assign 7"),
    ("division", "mul assign -21"),
    ("division", "add assign -42"),
    # * / % above + -, all left-associative; unary minus tightest
    ("arithmetic precedence", "prec 1+2*3 7"),
    ("arithmetic precedence", "prec (1+2)*3 9"),
    ("arithmetic precedence", "lit 1+2*3 7"),
    ("arithmetic precedence", "assoc 10-4-3 3"),          # right-assoc would be 9
    ("arithmetic precedence", "assoc 100/10/5 2"),        # right-assoc would be 50
    ("arithmetic precedence", "assoc 2*3%4 2"),           # 2*(3%4) would be 6
    ("arithmetic precedence", "assoc 20%7*2 12"),         # 20%(7*2) would be 6
    ("arithmetic precedence", "assoc lit 10-4-3 3"),
    ("arithmetic precedence", "assoc lit 100/10/5 2"),
    ("arithmetic precedence", "neg --x 5"),               # not a C++ decrement
    ("arithmetic precedence", "neg -(-x) 5"),
    ("arithmetic precedence", "neg ---x -5"),
    ("arithmetic precedence", "neg -x*-x 25"),
    ("arithmetic precedence", "neg 10--x 15"),
    ("arithmetic precedence", "neg -x--x 0"),
    ("arithmetic precedence", "neg -x/2 -2"),             # (-5)/2 truncates to -2
    ("arithmetic precedence", "neg -x%3 -2"),
    ("arithmetic precedence", "neg -(x%3) -2"),
    # == != below < >, left-associative, no Python-style chaining; ! tightest;
    # !&& and !|| at the levels of && and ||, left-associative
    ("boolean precedence", "eq t==f==f true"),            # a Python chain gives false
    ("boolean precedence", "eq f!=f!=t true"),            # a Python chain gives false
    ("boolean precedence", "eq 1<2==3<4 true"),           # a Python chain gives false
    ("boolean precedence", "eq 2<1==f true"),
    ("boolean precedence", "eq x==5!=f true"),
    ("boolean precedence", "not !t==t false"),
    ("boolean precedence", "not !f&&f false"),            # !(f&&f) would be true
    ("boolean precedence", "not !(f&&f) true"),
    ("boolean precedence", "not !!t true"),
    ("boolean precedence", "not !!!t false"),
    ("boolean precedence", "nand t!&&t false"),
    ("boolean precedence", "nand t!&&f true"),
    ("boolean precedence", "nand f!&&f!&&t false"),       # right-assoc would be true
    ("boolean precedence", "nor f!||f true"),
    ("boolean precedence", "nor t!||f false"),
    ("boolean precedence", "nor f!||t&&f true"),          # (f!||t)&&f would be false
    ("boolean precedence", "nor t!||f!||f true"),         # right-assoc would be false
    ("boolean precedence", "nand t!&&f||t true"),         # t!&&(f||t) would be false
    ("boolean precedence", "nand t||t!&&t true"),         # (t||t)!&&t would be false
    ("boolean precedence", "or t||f&&f true"),            # (t||f)&&f would be false
    ("boolean precedence", "or f&&f||t true"),            # f&&(f||t) would be false
    ("boolean precedence", "cmp 1<3||1>4&&1>6 true"),     # no precedence: false
    ("boolean precedence", "cmp 5>3&&5<10||5==0 true"),
    ("boolean precedence", "cmp 5+1>5*2==f true"),
    ("boolean precedence", "cmp -5<-4 true"),
    # the right side of && / || (and of !&& / !||) runs only when the left does not
    # decide; the counter counts calls of bump()
    ("short-circuit", "short f&&bump false 0"),
    ("short-circuit", "short t||bump true 0"),
    ("short-circuit", "short f!&&bump true 0"),
    ("short-circuit", "short t!||bump false 0"),
    ("short-circuit", "short t&&bump true 1"),
    ("short-circuit", "short f||bump true 2"),
    ("short-circuit", "short bump||bump true 3"),
    ("short-circuit", "short f&&bump||t true 3"),
    ("short-circuit", "short if 3"),                      # and "short if taken" never
    # + concatenates left to right once a string is involved; ints before the first
    # string add up first
    ("concatenation", "cat 12"),
    ("concatenation", "3 cat"),
    ("concatenation", "cat (1+2) 3"),
    ("concatenation", "cat x+1 51"),
    ("concatenation", "6 cat x+1"),
    ("concatenation", "cat x*2 10"),
    ("concatenation", "cat -x -5"),
    ("concatenation", "cat neg -7"),
    ("concatenation", "cat 12 12"),
    ("concatenation", "3-12"),
    ("concatenation", "cat var 12"),
    ("concatenation", "3 cat var"),
    ("concatenation", "3-12"),
    ("concatenation", "cat var (1+2) 3"),
    ("concatenation", "1abab2"),
    ("concatenation", "-5 cat neg var"),
    ("concatenation", "cat twice abab"),
    ("concatenation", 'cat esc q"uote\\'),
    ("concatenation", "cat s+= s5-35x5-5"),
    # == / != on strings compare contents
    ("string equality", "streq p==q true"),
    ("string equality", "streq p!=q false"),
    ("string equality", "streq p==lit true"),
    ("string equality", "streq a+b==ab true"),
    ("string equality", "streq lit==lit true"),
    ("string equality", "streq b1 true"),
    ("string equality", "streq p==q+q false"),
    # int is 32-bit everywhere (on AVR a C int is 16-bit)
    ("32-bit int", "i32 max 2147483647"),
    ("32-bit int", "i32 min -2147483648"),
    ("32-bit int", "i32 lit max 2147483647"),
    ("32-bit int", "i32 lit min -2147483648"),
    ("32-bit int", "i32 min+max -1"),
    ("32-bit int", "i32 big*big 2147395600"),             # 46340 * 46340
    ("32-bit int", "i32 k*300 90000"),
    ("32-bit int", "i32 lit 300*300 90000"),
    ("32-bit int", "i32 lit 200*200/100 400"),
    ("32-bit int", "i32 k*k/100 900"),
    ("32-bit int", "i32 max/-10 -214748364"),
    ("32-bit int", "i32 min/2 -1073741824"),
    ("32-bit int", "i32 min%10 -8"),
    ("32-bit int", "i32 max%10 7"),
    ("32-bit int", "i32 max-1+1 2147483647"),
    ("32-bit int", "i32 cmp true"),
    ("end", "done"),
]
EXPECTED_LINES = [line for _, line in EXPECTED]
RULES = list(dict.fromkeys(rule for rule, _ in EXPECTED))
WAYS = ["python", "host-g++", "avr-simavr"]


# ----- the generated programs -------------------------------------------------------

@pytest.fixture(scope="module")
def programs():
    """{target name: Output} of the semantics script, compiled once."""
    result = compile_file(SCRIPT)
    assert result.diagnostics == []
    outputs = {o.target.name: o for o in result.outputs}
    assert sorted(outputs) == ["arduino", "python_ev3"]
    return outputs


def run_python(output, folder):
    """Import the Python program (its __main__ guard keeps it from looping) and run
    setup() once; returns the printed lines."""
    path = folder / output.path.split("/")[-1]
    path.write_text(output.text)
    spec = importlib.util.spec_from_file_location("colc_semantics_program", path)
    module = importlib.util.module_from_spec(spec)
    printed = io.StringIO()
    with redirect_stdout(printed):
        spec.loader.exec_module(module)
        module.setup()
    return printed.getvalue().splitlines()


def write_sketch(output, folder):
    """The sketch folder X/X.ino, as colc emits it."""
    ino = folder / output.path.split("/", 1)[1]
    ino.parent.mkdir(parents=True)
    ino.write_text(output.text)
    return ino


def run_host_cpp(output, folder):
    """Compile the sketch with the host g++ against the Arduino stand-in, run it
    (setup() then loop() once) and return its Serial lines."""
    compiler = shutil.which("g++")
    assert compiler, "g++ is not installed"
    ino = write_sketch(output, folder)
    exe = folder / "semantics-host"
    build = subprocess.run(
        [compiler, "-std=gnu++11", "-O1", f"-I{HOST_ARDUINO}", "-x", "c++",
         "-include", "Arduino.h", str(ino), "-x", "none", str(HOST_ARDUINO / "main.cpp"),
         "-o", str(exe)], check=False, capture_output=True, text=True, timeout=120)
    if build.returncode != 0:
        pytest.fail(f"the generated sketch does not compile with g++:\n{build.stderr}")
    run = subprocess.run([str(exe)], check=False, capture_output=True, timeout=30)
    assert run.returncode == 0, f"host run failed ({run.returncode}): {run.stderr!r}"
    text = run.stdout.decode()
    # Serial.println ends lines with CR LF, as the real core does
    assert text.endswith("\r\n") and text.count("\r\n") == text.count("\n"), repr(text[-80:])
    return text.splitlines()


_ANSI = re.compile(r"\x1b\[[0-9;]*m")


def simavr_lines(stderr_text):
    """The UART lines in simavr's stderr: each is printed coloured, with the CR and
    LF of println shown as '..'."""
    lines = []
    for raw in _ANSI.sub("", stderr_text).split("\n")[:-1]:
        assert raw.endswith(".."), f"not a println line from simavr: {raw!r}"
        lines.append(raw[:-2])
    return lines


def run_avr_simavr(output, folder):
    """Build the sketch for the Uno with the real core and run it in simavr until it
    logs 'done' (or the time bound runs out); returns the Serial lines."""
    ino = write_sketch(output, folder)
    firmware = compile_sketch(ino.parent)           # a CompileError fails the test
    assert firmware.board.mcu == "atmega328p"
    proc = subprocess.Popen(
        ["timeout", str(SIMAVR_SECONDS), "simavr", "-m", "atmega328p", "-f", "16000000",
         str(firmware.elf)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    watchdog = threading.Timer(SIMAVR_SECONDS + 5, proc.kill)
    watchdog.start()
    received = []
    try:
        for raw in proc.stderr:
            received.append(raw.decode("latin-1"))
            if _ANSI.sub("", received[-1]).rstrip("\n") == "done..":
                break
    finally:
        watchdog.cancel()
        proc.terminate()                            # timeout passes it on to simavr
        proc.wait(10)
        proc.stderr.close()
    return simavr_lines("".join(received))


RUNNERS = {"python": ("python_ev3", run_python), "host-g++": ("arduino", run_host_cpp),
           "avr-simavr": ("arduino", run_avr_simavr)}


@pytest.fixture(scope="module")
def printed(programs, tmp_path_factory):
    """printed(way) -> the lines the program printed that way (each way runs once)."""
    cache = {}

    def lines(way):
        if way not in cache:
            target, runner = RUNNERS[way]
            cache[way] = runner(programs[target], tmp_path_factory.mktemp(way))
        return cache[way]

    return lines


# ----- the tests --------------------------------------------------------------------

@pytest.mark.parametrize("way", WAYS)
def test_program_prints_every_expected_line_in_order(way, printed):
    lines = printed(way)
    if lines != EXPECTED_LINES:
        diff = difflib.unified_diff(EXPECTED_LINES, lines, "expected (C semantics)", way,
                                    lineterm="")
        pytest.fail(f"{way} output differs from the specification:\n" + "\n".join(diff))


@pytest.mark.parametrize("rule", RULES[:-1])
@pytest.mark.parametrize("way", WAYS)
def test_rule(way, rule, printed):
    lines = printed(way)
    assert len(lines) == len(EXPECTED), (
        f"{way} printed {len(lines)} lines, expected {len(EXPECTED)}: cannot line the "
        f"cases up (see test_program_prints_every_expected_line_in_order)")
    wrong = [f"  expected {want!r}\n       got {got!r}"
             for (r, want), got in zip(EXPECTED, lines) if r == rule and got != want]
    assert not wrong, f"{way} breaks the rule '{rule}':\n" + "\n".join(wrong)

