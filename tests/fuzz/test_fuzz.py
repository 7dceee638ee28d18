"""The fuzz suite's CI slice: mutated scripts and robot files (tests/fuzz/fuzz_mutations.py)
each get a located diagnostic or programs that compile (tests/fuzz/fuzz_oracle.py) --
never a traceback, a hang, a diagnostic without a place, or an uncompilable program.

Seeded and bounded: hypothesis is pinned (pyproject.toml) and derandomized, so CI draws
the same inputs every run; the budget is ~1,600 inputs, well under a minute here. Long
runs with new inputs: bench/fuzz.py.
"""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from fuzz_mutations import SCRIPTS, Seeded
from fuzz_oracle import Oracle, Verdict, judge_input
from hypothesis import HealthCheck, Phase, given, note, settings
from hypothesis import strategies as st

SCRIPT_INPUTS = 1000
ROBOT_INPUTS = 600

def seeded_slice(examples):
    return settings(max_examples=examples, derandomize=True, database=None, deadline=None,
                    print_blob=False, phases=(Phase.generate, Phase.shrink),
                    suppress_health_check=list(HealthCheck))


class Pick:
    """hypothesis's random source as the mutators' `pick`."""

    def __init__(self, random):
        self.random = random

    def below(self, n):
        return self.random.randrange(n) if n > 0 else 0


@pytest.fixture(scope="module")
def oracle():
    judge = Oracle(avr_every=25)
    yield judge
    print(f"\nfuzz slice: {judge.counts}")
    judge.close()


def report(text, files, verdict):
    robots = "".join(f"\n--- {name}.xml\n{xml}" for name, xml in files.items())
    return f"{verdict.kind}\n{verdict.detail}\n--- the script\n{text}{robots}"


@seeded_slice(SCRIPT_INPUTS)
@given(st.randoms(use_true_random=False))
def test_mutated_scripts_get_a_located_error_or_compile(oracle, random):
    text, files, verdict = judge_input(Pick(random), oracle, robots=False)
    note(text)
    assert not verdict.found, report(text, files, verdict)


@seeded_slice(ROBOT_INPUTS)
@given(st.randoms(use_true_random=False))
def test_mutated_robot_files_get_a_located_error_or_compile(oracle, random):
    text, files, verdict = judge_input(Pick(random), oracle, robots=True)
    assert not verdict.found, report(text, files, verdict)


# ----- the suite can fail ------------------------------------------------------------

def test_the_slices_reach_errors_and_compiled_programs_on_every_compiler(oracle):
    def reached(counts):
        return counts["rejected"] >= 50 and counts["compiled"] >= 15 and \
            counts["c++ checked"] >= 10 and counts["avr-gcc builds"] >= 1 and \
            counts["host g++"] >= 1

    # what the two slices above judged (the module runs in one process, in order:
    # these are the CI slices' own counts); run alone, seeded inputs are judged until
    # every compiler has had one, at most 1,000 (how many it takes moves with the
    # corpus: new error fixtures make a HostKind draw rarer)
    for seed in range(1000):
        if reached(oracle.counts):
            break
        judge_input(Seeded(seed), oracle, robots=seed % 2 == 1)
    counts = oracle.counts
    assert counts["rejected"] >= 50 and counts["compiled"] >= 15, counts
    assert counts["c++ checked"] >= 10 and counts["avr-gcc builds"] >= 1, counts
    assert counts["host g++"] >= 1, counts
    assert len(SCRIPTS) >= 20


def test_the_oracle_reports_a_traceback_an_unlocated_error_and_bad_output(monkeypatch):
    import commonlang.driver as driver
    from commonlang.diagnostics import CompileError, Diagnostic, Severity

    judge = Oracle()
    good = (SCRIPTS[0]).read_text()
    try:
        def crash(*_args, **_kwargs):
            raise KeyError("planted")

        monkeypatch.setattr(driver, "compile_file", crash)
        assert judge.script(good).kind == "traceback: KeyError in test_fuzz.py:crash"

        def unlocated(*_args, **_kwargs):
            raise CompileError([Diagnostic(Severity.ERROR, "somewhere", "x.xml", 0)])

        monkeypatch.setattr(driver, "compile_file", unlocated)
        assert judge.script(good).kind == "diagnostic without a place: somewhere"
        monkeypatch.undo()

        python = SimpleNamespace(text="def f(:\n", path="p.py",
                                 target=SimpleNamespace(backend="python"))
        assert judge._compiles(python, judge.folder)[0].startswith(
            "Python output does not compile: SyntaxError")
        cpp = SimpleNamespace(text="int f( {", path="s.ino",
                              target=SimpleNamespace(backend="cpp"),
                              program=SimpleNamespace(kind=SimpleNamespace(name="K",
                                                                           board="uno")))
        assert judge._compiles(cpp, judge.folder)[0].startswith("avr-g++ refuses the sketch")
        host = SimpleNamespace(text="int f( {", path="s.ino",
                               target=SimpleNamespace(backend="cpp"),
                               program=SimpleNamespace(kind=SimpleNamespace(name="HostKind",
                                                                            board="uno")))
        assert judge._compiles(host, judge.folder)[0].startswith("host g++ refuses")
        assert Verdict("finding", "x").found and not Verdict("compiled").found
    finally:
        judge.close()
