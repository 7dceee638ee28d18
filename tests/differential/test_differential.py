"""Differential testing of colc, in the spirit of Csmith.

Hypothesis draws random well-typed CommonLang programs (programs.py): ints at the
edges of 32 bits, nested bounded loops, bounded recursion, && || !&& !|| with
side-effecting methods, string building and comparison, globals, compound
assignments, ++/--, and `/` `%` whose divisor may be zero at run time. Each runs
on the Python target, as a C++ sketch compiled by the host g++ against the Arduino
stand-in, and (one in AVR_EVERY) built by avr-gcc and run in simavr; with the
reference model of docs/language.md#same-on-every-robot (reference_model.py) beside them, every
observation must be the same, line by line.

The CI slice is seeded (derandomize), keeps no example database and runs
CI_PROGRAMS programs. A divergence fails the test with Hypothesis's shrunk
program, numbered, and a diff of each disagreeing back end against the model.
For thousands of programs and a report of every distinct divergence:
`python bench/differential.py --programs 5000 --seed 1 --avr-every 20 --report r.md`.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from collections import Counter

import pytest
from backends import (
    HOST_ARDUINO,
    AvrSample,
    Backends,
    Run,
    check,
    console_lines,
    fails_the_same_way,
)
from divergence import compare, kind_of
from hypothesis import HealthCheck, Phase, given, settings
from program_tree import (
    RESERVED_NAMES,
    SOURCE_NAME,
    Assign,
    Binary,
    Decl,
    Lit,
    Log,
    Method,
    Program,
    Var,
    features,
)
from programs import programs as program_strategy
from reduction import reduce_program
from reference_model import run_model

# COLC_DIFFERENTIAL_PROGRAMS / _AVR_EVERY change the slice for a local run
CI_PROGRAMS = int(os.environ.get("COLC_DIFFERENTIAL_PROGRAMS") or 150)
AVR_EVERY = int(os.environ.get("COLC_DIFFERENTIAL_AVR_EVERY") or 10)
SHRINK_SECONDS = 60         # Hypothesis's shrinking, then the smallest so far is kept
REDUCE_SECONDS = 60         # then statement deletion (reduction.py)

FEATURES = [
    "literal int max", "literal int min", "literal 46341", "literal 0", "literal 1",
    "literal -1", "loop near an int edge", "for", "while", "nested loops", "recursion",
    "short-circuit && with a side effect", "short-circuit || with a side effect",
    "short-circuit !&& with a side effect", "short-circuit !|| with a side effect",
    "side-effecting method", "string + int", "string + string", "string ==", "string !=",
    "global written", "assign =", "assign +=", "assign -=", "assign *=", "assign /=",
    "x++", "x--", "operator /", "operator %", "operator *", "early return",
    "local shadows a global", "loop with a variable bound", "side effects on both sides of +",
    "side effects on both sides of + - * / %", "side effects on both sides of ==",
    "two arguments with side effects", "a name a target reserves",
]


class DivergenceFound(AssertionError):
    pass


@pytest.fixture(scope="module")
def backends():
    bench = Backends()
    yield bench
    bench.close()


def _seeded_sample(strategy, count):
    """The first `count` values a derandomized Hypothesis run draws."""
    drawn = []

    @settings(max_examples=count, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(strategy)
    def collect(value):
        drawn.append(value)

    collect()
    return drawn


# ----- the differential run ------------------------------------------------------

def test_every_back_end_prints_what_the_model_prints(backends):
    tally = Counter()
    sample = AvrSample(AVR_EVERY)
    start = time.perf_counter()
    found = {}      # the first divergence, the class shrunk, the smallest program so far

    # no explain phase: it traces every line of colc, which slows each run tenfold
    @settings(max_examples=CI_PROGRAMS, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck), print_blob=False,
              phases=(Phase.generate, Phase.shrink))
    @given(program=program_strategy())
    def same_everywhere(program):
        avr = sample.next()
        tally["programs"] += 1
        tally["avr"] += avr
        tally["faults"] += program.outcome.fault_line is not None
        if found:
            tally["shrink runs"] += 1
            if time.perf_counter() - found["at"] > SHRINK_SECONDS:
                return          # enough shrinking: Hypothesis replays the smallest
        # while shrinking, only the back end of the divergence being shrunk runs
        divergence = check(backends, program, avr, found["target"][0] if found else None)
        if divergence is None:
            return
        if not found:
            # shrink for one (back end, kind): the shrinker must not slip to another bug
            found.update(first=divergence, target=min(divergence.pairs),
                         at=time.perf_counter())
            sample.failed(divergence)
        if found["target"] in divergence.pairs:
            found["smallest"], found["program"] = divergence, program
            raise DivergenceFound(divergence.summary())

    try:
        same_everywhere()
    except Exception as exc:    # also Flaky: the replay passed, shrinking ran out of time
        if "smallest" not in found:
            raise
        raise DivergenceFound(_failure(found, backends)) from exc
    finally:
        seconds = time.perf_counter() - start
        print(f"\ndifferential: {tally['programs']} program runs ({tally['avr']} also on "
              f"avr-simavr, {tally['faults']} ending in a fault, {tally['shrink runs']} "
              f"while shrinking) in {seconds:.1f} s, {tally['programs'] / seconds:.2f} "
              "programs/s")


def _failure(found, backends) -> str:
    """The message: the divergence, its program shrunk by Hypothesis and then
    reduced by statement deletion, and how each back end differs."""
    backend, kind = found["target"]
    reduced = reduce_program(found["program"], fails_the_same_way(backends, found["target"]),
                             REDUCE_SECONDS)
    divergence = check(backends, reduced, avr=True) or found["smallest"]
    return (f"first divergent program: {found['first'].summary()}\n"
            f"shrunk by Hypothesis, then reduced, for {backend}: {kind}\n\n"
            + divergence.describe())


# ----- the generator -------------------------------------------------------------

def test_generated_programs_are_well_typed(backends, tmp_path):
    """colc compiles every program of a seeded sample with no error."""
    for n, program in enumerate(_seeded_sample(program_strategy(), 40)):
        folder = tmp_path / str(n)
        folder.mkdir()
        texts = backends.compile(program.source, folder)        # ColcFailed fails
        assert sorted(texts) == ["arduino", "python_ev3"]


def test_a_seeded_sample_covers_every_feature():
    sample = _seeded_sample(program_strategy(), 150)
    seen = Counter(tag for program in sample for tag in features(program))
    missing = [tag for tag in FEATURES if seen[tag] < 2]
    assert not missing, f"fewer than 2 of 150 programs use: {missing}\nseen: {dict(seen)}"
    faults = sum(p.outcome.fault_line is not None for p in sample)
    assert 10 <= faults <= 100, f"{faults} of 150 programs end in a division-by-zero fault"
    assert all(p.outcome.lines[-1] == "end" or p.outcome.fault_line for p in sample)


def test_each_reserved_name_is_listed_once():
    # a name listed twice could be drawn twice: a duplicate declaration colc rejects
    assert len(set(RESERVED_NAMES)) == len(RESERVED_NAMES)
    assert all(name[0].islower() for name in RESERVED_NAMES)     # the naming rule


def test_the_avr_sample_is_one_in_avr_every_until_a_failure():
    sample = AvrSample(10)
    assert sum(sample.next() for _ in range(300)) == 30
    sample.failed(compare({"reference": ["a"], "python": ["b"]}))
    assert not any(sample.next() for _ in range(20))     # shrinking a Python divergence
    sample = AvrSample(10)
    sample.failed(compare({"reference": ["a"], "python": ["a"], "avr-simavr": ["b"]}))
    assert all(sample.next() for _ in range(20))         # shrinking an AVR divergence


# ----- the reference model -------------------------------------------------------

def _setup_only(*statements):
    globals_ = [("int", "calls", Lit(0, "int"))]
    setup = Method("void", "setup", [], list(statements), role="setup")
    program = Program(globals_, [setup, Method("void", "loop", [], [], role="loop")])
    program.number_lines()
    return program


def test_the_model_wraps_truncates_and_faults_as_language_md_says():
    x, z = Var("x", "int"), Var("z", "int")
    program = _setup_only(
        Decl("int", "x", Lit(2147483647, "int")),
        Assign("x", "+=", Lit(1, "int")),
        Log(Binary("+", Lit("wrap ", "string"), x, "string")),
        Decl("int", "z", Lit(-7, "int")),
        Log(Binary("+", Lit("div ", "string"), Binary("/", z, Lit(2, "int"), "int"),
                   "string")),
        Log(Binary("+", Lit("mod ", "string"), Binary("%", z, Lit(2, "int"), "int"),
                   "string")),
        Log(Binary("+", Lit("min/-1 ", "string"), Binary("/", x, Lit(-1, "int"), "int"),
                   "string")),
        Assign("z", "=", Lit(0, "int")),
        Log(Binary("+", Lit("never ", "string"), Binary("%", x, z, "int"), "string")),
        Log(Lit("not reached", "string")))
    line = program.source.splitlines().index('        Log("never " + x % z);') + 1
    assert run_model(program).lines == [
        "wrap -2147483648", "div -3", "mod -1", "min/-1 -2147483648",
        f"{SOURCE_NAME}:{line}: division by zero"]


def test_the_reducer_deletes_what_the_failure_does_not_need():
    """A planted 'failure' (the model's console has a line of method f...) stays,
    and the program around it shrinks."""
    def logs_an_effect(program):
        return any(line.startswith("f") for line in program.outcome.lines)

    program = max((p for p in _seeded_sample(program_strategy(), 40) if logs_an_effect(p)),
                  key=lambda p: len(p.source))
    reduced = reduce_program(program, logs_an_effect, seconds=30)
    assert logs_an_effect(reduced)
    assert len(reduced.source.splitlines()) < len(program.source.splitlines()) / 2, \
        reduced.source


# ----- the comparer --------------------------------------------------------------

def test_the_comparer_finds_a_planted_difference():
    same = ["L0 1", "L1 x", "end"]
    assert compare({"reference": same, "python": list(same), "host-g++": list(same)}) is None
    planted = ["L0 1", "L1 y", "end"]
    divergence = compare({"reference": same, "python": list(same), "host-g++": planted})
    assert divergence is not None
    assert divergence.kinds == {"host-g++": "another value"}
    assert divergence.groups == [["reference", "python"], ["host-g++"]]
    assert "-L1 x" in divergence.describe() and "+L1 y" in divergence.describe()


def test_the_comparer_names_how_a_back_end_differs():
    fault = f"{SOURCE_NAME}:7: division by zero"
    assert kind_of(["a 1", fault], ["a 1", "b 2", "end"]) == "no fault where the model faults"
    assert kind_of(["a 1", "end"], ["a 1", fault]) == "faults where the model does not"
    assert kind_of(["a 1", fault], ["a 1", f"{SOURCE_NAME}:8: division by zero"]) == \
        "fault reported on another line"
    assert kind_of(["a -2147483648"], ["a 2147483648"]) == \
        "an int outside 32 bits (no wrapping)"
    assert kind_of(["-1 L5"], ["-4294967297 L5"]) == "an int outside 32 bits (no wrapping)"
    assert kind_of(["L1 x", "L2 y"], ["L1 x", "L3 z"]) == "other lines (another path taken)"
    assert kind_of(["L1 x", "L2 y", "L3 z"], ["L1 x", "L3 z"]) == "a line is missing"
    assert kind_of(["L1 x", "L3 z"], ["L1 x", "L2 y", "L3 z"]) == "an extra line"
    assert kind_of(["f1", "f2"], ["f2", "f1"]) == "the same lines in another order"
    assert kind_of(["a 1"], ["a 1", "Traceback (most recent call last):", "  x",
                             "ZeroDivisionError: integer division or modulo by zero"]) == \
        "Python exception ZeroDivisionError"
    assert kind_of(["a 1", "end"], ["a 1", "<killed by SIGFPE>"]) == "killed by SIGFPE"
    # one class for one bug, whatever name or number it meets
    clash = ("<g++ could not build the sketch: error: ‘int32_t atoi’ redeclared as "
             "different kind of entity>")
    assert kind_of(["end"], [clash]) == \
        "g++ could not build the sketch: error: '…' redeclared as different kind of entity"
    assert kind_of(["end"], ["<simavr: still running after 1.5 s simulated>"]) == \
        "simavr: still running after N s simulated"


def test_a_planted_difference_in_a_real_run_is_found(backends):
    """One real program through every back end: the same lines, until one is changed."""
    program = next(p for p in _seeded_sample(program_strategy(), 20)
                   if len(p.outcome.lines) >= 3)
    runs = backends.run(program.source, avr=False)
    observed = {"reference": list(program.outcome.lines),
                **{name: run.observed() for name, run in runs.items()}}
    honest = compare(observed, program.source)
    assert honest is None, honest.describe()
    observed["host-g++"][1] += "!"
    planted = compare(observed, program.source)
    assert planted is not None and list(planted.kinds) == ["host-g++"]


# ----- the Arduino stand-in ------------------------------------------------------

def test_the_stand_in_halts_like_a_board(tmp_path):
    """F(), the Print overloads, flush and noInterrupts() ending the process with
    status 0 after flushing, as tests/fixtures/host_arduino promises."""
    sketch = tmp_path / "halt.ino"
    sketch.write_text(
        "void setup() {\n"
        "    Serial.begin(9600);\n"
        "    Serial.print(F(\"Prog.commonlang\"));\n"
        "    Serial.print(':');\n"
        "    Serial.print((int32_t)-2147483647 - 1);\n"
        "    Serial.print(' ');\n"
        "    Serial.print((uint32_t)4294967295UL);\n"
        "    Serial.print(' ');\n"
        "    Serial.print(String(\"s\") + F(\"f\") + (long)-5);\n"
        "    Serial.println(F(\": division by zero\"));\n"
        "    Serial.flush();\n"
        "    noInterrupts();\n"
        "    while (true) {\n"
        "    }\n"
        "}\n"
        "void loop() { Serial.println(\"loop ran\"); }\n")
    exe = tmp_path / "halt"
    build = subprocess.run(
        [shutil.which("g++"), "-std=gnu++11", "-Os", f"-I{HOST_ARDUINO}", "-x", "c++",
         "-include", "Arduino.h", str(sketch), "-x", "none", str(HOST_ARDUINO / "main.cpp"),
         "-o", str(exe)], check=False, capture_output=True, text=True, timeout=120)
    assert build.returncode == 0, build.stderr
    done = subprocess.run([str(exe)], check=False, capture_output=True, timeout=10)
    assert done.returncode == 0
    assert console_lines(done.stdout, serial=True) == [
        "Prog.commonlang:-2147483648 4294967295 sf-5: division by zero"]
    assert done.stdout.endswith(b"\r\n")


def test_a_run_note_is_part_of_the_observation():
    assert Run("host-g++", ["a"], ["killed by SIGFPE"]).observed() == ["a", "<killed by SIGFPE>"]
