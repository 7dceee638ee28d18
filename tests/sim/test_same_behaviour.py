"""Same behaviour on every robot: the edge-case scripts of tests/same_behaviour/,
each run on (LegoMindstormsEV3, EV3_1) and (ArduinoShieldBot, ShieldBot1) through
the real `colc sim SCRIPT --compare [--scenario S]` command line with its default
tolerances, and each robot's run checked against what
docs/language.md#same-on-every-robot prescribes.

The expectations are written by hand, from the language reference, in each
script's header comments (never copied from a target's output):

    // expect: Log "a -2147483648"     the next metamethod call of every robot, with
                                       its arguments (strings with the escapes of
                                       docs/language.md#types, true/false, integers)
    // expect[EV3_1]: Distance         ... of one robot configuration only
    // cycle: MoveForward 30           the calls repeat these, in order, to the end
    // lasts: MoveForward 1            every MoveForward lasts 1 ms per unit of its
                                       argument, within 2 ms (§8), until the next call
    // fault: 18                       the run ends with a division-by-zero fault
                                       reported as FILE.commonlang:18 (§4)
    // expected-divergence: Distance   a metamethod the Shield-Bot lacks, used in an
                                       expression (§5): --compare reports an expected
                                       divergence and exits 0
    // warning: 16 Distance ArduinoShieldBot   the one warning (§5) for the call at
                                       line 16 and the robot that lacks it
    // duration: 1s                    simulated time when there is no SCRIPT.toml
    // values: trace                   read the calls from the --trace file of the
                                       --compare run (the 60 s script, simulated once)

A script with `expect` lines must make exactly those calls; what it logs must also
be exactly the lines it prints. Every script's runs are simulated once per module:
the command line in a subprocess, alongside the same simulation through
commonlang.sim.simulator.simulate for the calls and compare_runs' outcomes.
"""

from __future__ import annotations

import itertools
import re
import subprocess
import threading
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from colc_testing import ROOT, run_cache, run_colc

from commonlang.sim import compare as sim_compare
from commonlang.platform import trace as sim_trace
from commonlang.sim.scenario import parse_duration
from commonlang.sim.simulator import simulate
from commonlang.platform.trace import metamethod_calls, parse_line

# the line an `out` event stands for (its detail is a string literal)
printed_text = getattr(sim_trace, "printed_text", lambda event: event.detail)

SAME = ROOT / "tests" / "same_behaviour"
SCRIPTS = sorted(SAME.glob("*.commonlang"))
CONFIGS = ("EV3_1", "ShieldBot1")
SHIELDBOT_NAMES = ("ShieldBot1", "ArduinoShieldBot")
TIME_TOLERANCE_MS = 2.0          # docs/language.md#time
DEFAULT_DURATION = "1s"

# ----- the scripts' expectations ---------------------------------------------------

_DIRECTIVE = re.compile(r"^\s*//\s*(expect|cycle|lasts|fault|expected-divergence|warning|"
                        r"duration|values)(?:\[(\w+)\])?:\s*(.*?)\s*$")
_ESCAPES = {'"': '"', "'": "'", "\\": "\\", "n": "\n", "t": "\t", "r": "\r", "b": "\b",
            "f": "\f"}


def _string_literal(text: str, start: int):
    """A double-quoted string with the escapes of docs/language.md#string-literals ->
    (value, end)."""
    out, i = [], start + 1
    while text[i] != '"':
        if text[i] == "\\":
            escape = text[i + 1]
            if escape == "u":
                out.append(chr(int(text[i + 2:i + 6], 16)))
                i += 6
                continue
            out.append(_ESCAPES[escape])
            i += 2
        else:
            out.append(text[i])
            i += 1
    return "".join(out), i + 1


def parse_call(text: str):
    """'Log "a\\tb"' -> ('Log', ('a\\tb',)); 'TurnLeft 7' -> ('TurnLeft', (7,))."""
    name, _, rest = text.partition(" ")
    args, i = [], 0
    while i < len(rest):
        if rest[i] == " ":
            i += 1
        elif rest[i] == '"':
            value, i = _string_literal(rest, i)
            args.append(value)
        else:
            token = re.match(r"true|false|-?\d+", rest[i:])
            assert token, f"cannot read the arguments of {text!r}"
            word = token.group(0)
            args.append(word == "true" if word in ("true", "false") else int(word))
            i += len(word)
    return name, tuple(args)


@dataclass
class Spec:
    path: Path
    scenario: Path | None = None
    duration: str | None = None
    expect: list = field(default_factory=list)       # (config or None, (name, args))
    cycle: list = field(default_factory=list)
    lasts: dict = field(default_factory=dict)        # name -> ms per unit of argument 0
    fault_line: int | None = None
    divergent: list = field(default_factory=list)
    warnings: list = field(default_factory=list)     # (line, metamethod, robot kind)
    from_trace: bool = False

    @property
    def name(self):
        return self.path.stem

    def expected_calls(self, config):
        if not self.expect:
            return None
        return [call for only, call in self.expect if only in (None, config)]

    @property
    def duration_ms(self):
        return parse_duration(self.duration) if self.duration else None


def read_spec(path: Path) -> Spec:
    spec = Spec(path)
    scenario = path.with_suffix(".toml")
    if scenario.is_file():
        spec.scenario = scenario
    for line in path.read_text(encoding="utf-8").splitlines():
        match = _DIRECTIVE.match(line)
        if not match:
            continue
        kind, only, value = match.groups()
        assert only is None or only in CONFIGS, f"{path.name}: unknown robot {only}"
        if kind == "expect":
            spec.expect.append((only, parse_call(value)))
        elif kind == "cycle":
            spec.cycle.append(parse_call(value))
        elif kind == "lasts":
            name, per_unit = value.split()
            spec.lasts[name] = float(per_unit)
        elif kind == "fault":
            spec.fault_line = int(value)
        elif kind == "expected-divergence":
            spec.divergent.append(value)
        elif kind == "warning":
            line_number, metamethod, robot = value.split()
            spec.warnings.append((int(line_number), metamethod, robot))
        elif kind == "duration":
            spec.duration = value
        elif kind == "values":
            assert value == "trace", f"{path.name}: values: {value}"
            spec.from_trace = True
    if spec.scenario is None and spec.duration is None:
        spec.duration = DEFAULT_DURATION
    return spec


SPECS = {path.stem: read_spec(path) for path in SCRIPTS}

# ----- running them --------------------------------------------------------------


@dataclass
class Run:
    """One robot's run, from a SimRun or read back from a trace file."""

    config: str
    label: str
    events: list

    @property
    def calls(self):
        return metamethod_calls(self.events)

    @property
    def end(self):
        return self.events[-1]


@dataclass
class Result:
    spec: Spec
    cli: object = None               # CompletedProcess of colc sim --compare
    runs: dict = field(default_factory=dict)     # config -> Run
    outcomes: list | None = None     # compare_runs(...)
    error: str | None = None         # simulate() failed


def _cli_args(spec: Spec, trace: Path | None):
    args = ["sim", spec.path, "--compare"]
    if spec.scenario:
        args += ["--scenario", spec.scenario]
    if spec.duration:
        args += ["--duration", spec.duration]
    if trace:
        args += ["--trace", trace]
    return args


def _runs_from_trace(trace: Path) -> dict:
    runs, current = {}, None
    for line in trace.read_text(encoding="utf-8").splitlines():
        if line.startswith("# "):
            label = line[2:].split(":")[0]
            current = Run(label.split(" (")[0], label, [])
            runs[current.config] = current
        elif line.strip() and current is not None:
            current.events.append(parse_line(line))
    return runs


def _describe(exc: BaseException) -> str:
    diagnostics = getattr(exc, "diagnostics", None)
    if diagnostics:
        return "; ".join(f"{d.message}" for d in diagnostics)
    return f"{type(exc).__name__}: {exc}"


def _run_cli(spec: Spec, result: Result, folder: Path):
    trace = folder / f"{spec.name}.trace" if spec.from_trace else None
    args = _cli_args(spec, trace)
    try:
        result.cli = run_colc(*args, timeout=900)
    except subprocess.SubprocessError as exc:     # a timeout: the other scripts go on
        result.cli = subprocess.CompletedProcess(args, -1, "", f"colc sim did not finish: {exc}")
        return
    if spec.from_trace:
        if trace.is_file():
            result.runs = _runs_from_trace(trace)
        else:
            result.error = "colc sim --compare --trace wrote no trace file"


def _run_api(spec: Spec, result: Result):
    try:
        sim_runs = simulate(spec.path, spec.scenario, duration_ms=spec.duration_ms)
        result.runs = {r.robot.config: Run(r.robot.config, r.label, list(r.events))
                       for r in sim_runs}
        result.outcomes = sim_compare.compare_runs(sim_runs)
    except Exception as exc:  # noqa: BLE001 - a target that fails to build or crashes
        result.error = _describe(exc)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """{script stem: Result}: every script through the command line and the API.

    The command lines run one after another in a thread (each a colc subprocess)
    while this thread runs the API simulations (compilers, simavr and the EV3
    runner are subprocesses too), so the two cores both work."""
    folder = tmp_path_factory.mktemp("same-behaviour")
    out = {name: Result(spec) for name, spec in SPECS.items()}
    with pytest.MonkeyPatch.context() as patch:
        # as conftest's isolated_cache does for each test: the session's own cache
        patch.setenv("XDG_CACHE_HOME", str(run_cache(tmp_path_factory)))
        patch.delenv("COLC_PATH", raising=False)
        patch.setenv("NO_COLOR", "1")
        names = sorted(SPECS, key=lambda n: (not SPECS[n].from_trace, n))
        first = next(n for n in names if not SPECS[n].from_trace)
        _run_api(SPECS[first], out[first])       # builds the Arduino core and harness once

        def command_lines():
            for name in names:
                _run_cli(SPECS[name], out[name], folder)

        worker = threading.Thread(target=command_lines)
        worker.start()
        for name in names:
            if name != first and not SPECS[name].from_trace:
                _run_api(SPECS[name], out[name])
        worker.join()
    return out


def _result(results, name) -> Result:
    return results[name]


def _run(results, name, config) -> Run:
    result = _result(results, name)
    assert result.error is None, f"{name}: {result.error}"
    assert config in result.runs, f"{name}: no run of {config} (runs: {sorted(result.runs)})"
    return result.runs[config]



def _pairs(names):
    return [pytest.param(n, c, id=f"{n}-{c}") for n in names for c in CONFIGS]


ALL = sorted(SPECS)
WITH_EXPECT = [n for n in ALL if SPECS[n].expect]
WITH_CYCLE = [n for n in ALL if SPECS[n].cycle]
WITH_LASTS = [n for n in ALL if SPECS[n].lasts]
WITH_OUTCOMES = [n for n in ALL if not SPECS[n].from_trace]
WITH_WARNINGS = [n for n in ALL if SPECS[n].warnings]
DIVERGENT = [n for n in ALL if SPECS[n].divergent]

# ----- the tests ---------------------------------------------------------------


def test_the_folder_has_its_scripts():
    assert len(SCRIPTS) >= 25
    for spec in SPECS.values():
        text = spec.path.read_text(encoding="utf-8")
        assert "(LegoMindstormsEV3, EV3_1)" in text and "(ArduinoShieldBot, ShieldBot1)" in text
        assert spec.expect or spec.cycle, f"{spec.name} expects nothing"


@pytest.mark.parametrize("name", ALL)
def test_compare_on_the_command_line(results, name):
    """`colc sim SCRIPT --compare` with the default tolerances: every robot agrees,
    exit status 0; a §5 metamethod is reported as an expected divergence."""
    done = _result(results, name).cli
    text = done.stdout + done.stderr
    assert "Traceback" not in text, text[-3000:]
    assert done.returncode == 0, f"exit status {done.returncode}\n{text[-3000:]}"
    assert " differ at " not in done.stdout, done.stdout[-3000:]
    for metamethod in SPECS[name].divergent:
        lines = [line for line in done.stdout.splitlines()
                 if "expected" in line.lower() and metamethod in line]
        assert lines, f"no line reports {metamethod} as an expected divergence:\n" \
                      f"{done.stdout[-3000:]}"
        assert any(robot in line for line in lines for robot in SHIELDBOT_NAMES), lines


@pytest.mark.parametrize("name, config", _pairs(WITH_EXPECT))
def test_calls(results, name, config):
    """Exactly the metamethod calls the reference prescribes, in order."""
    run = _run(results, name, config)
    actual = [(c.name, c.args) for c in run.calls]
    assert actual == SPECS[name].expected_calls(config)


@pytest.mark.parametrize("name, config", _pairs(WITH_EXPECT))
def test_printed_lines(results, name, config):
    """A program prints what it logs, line by line, and nothing else (a fault's
    own report aside); no logged text turns into a metamethod call."""
    run = _run(results, name, config)
    logged = [args[0] for call, args in SPECS[name].expected_calls(config) if call == "Log"]
    expected = "\n".join(logged).split("\n") if logged else []
    printed = [printed_text(e) for e in run.events if e.source == "out"]
    printed = [line for line in printed if "division by zero" not in line]
    assert printed == expected


@pytest.mark.parametrize("name, config", _pairs(ALL))
def test_how_the_run_ends(results, name, config):
    """A division by zero ends the run as a fault at its script line (§4); every
    other run lasts its whole simulated time."""
    spec = SPECS[name]
    run = _run(results, name, config)
    end = run.end
    if spec.fault_line is None:
        assert (end.source, end.name) == ("end", "time"), end
        return
    assert end.name == "fault", end
    assert f"{spec.path.name}:{spec.fault_line}: division by zero" in end.detail, end
    calls = run.calls
    assert not calls or end.t_ms >= calls[-1].t_ms
    duration = spec.duration_ms or parse_duration("10s")
    assert end.t_ms < duration, f"the fault at {end.t_ms} ms did not end the run"


@pytest.mark.parametrize("name, config", _pairs(WITH_CYCLE))
def test_calls_repeat(results, name, config):
    """A loop's calls repeat, in order, until the end of the run."""
    spec = SPECS[name]
    actual = [(c.name, c.args) for c in _run(results, name, config).calls]
    assert len(actual) >= 2 * len(spec.cycle), actual
    expected = [spec.cycle[i % len(spec.cycle)] for i in range(len(actual))]
    assert actual == expected


@pytest.mark.parametrize("name, config", _pairs(WITH_LASTS))
def test_durations(results, name, config):
    """Every timed call lasts its time within 2 ms (docs/language.md#time): the next call
    comes that long after it, and the last one is still running when time is up."""
    spec = SPECS[name]
    run = _run(results, name, config)
    calls = run.calls

    def lasts(call):
        return spec.lasts[call.name] * call.args[0]

    timed = [(a, b) for a, b in itertools.pairwise(calls) if a.name in spec.lasts]
    assert timed, "no timed call"
    wrong = [f"{a.label()} at {a.t_ms:.3f} ms lasts {b.t_ms - a.t_ms:.3f} ms, not {lasts(a):g}"
             for a, b in timed if abs(b.t_ms - a.t_ms - lasts(a)) > TIME_TOLERANCE_MS]
    assert not wrong, f"{len(wrong)} of {len(timed)} timed calls off by more than " \
                      f"{TIME_TOLERANCE_MS:g} ms, e.g.:\n" + "\n".join(wrong[:8])
    last = calls[-1]
    if last.name in spec.lasts and run.end.name == "time":
        assert run.end.t_ms - last.t_ms <= lasts(last) + TIME_TOLERANCE_MS, \
            f"nothing was called for {run.end.t_ms - last.t_ms:.1f} ms after {last.label()}"


@pytest.mark.parametrize("name", WITH_OUTCOMES)
def test_compare_outcomes(results, name):
    """compare_runs: no divergence; an ExpectedDivergence (naming the metamethod and
    the Shield-Bot) exactly for the §5 metamethods of the script."""
    result = _result(results, name)
    assert result.error is None, f"{name}: {result.error}"
    expected_type = getattr(sim_compare, "ExpectedDivergence", None)
    real = [o for o in result.outcomes if isinstance(o, sim_compare.Divergence)
            and not (expected_type and isinstance(o, expected_type))]
    assert not real, "\n".join(f"{o.summary}\n{o.diff()}" for o in real)
    divergent = SPECS[name].divergent
    if not divergent:
        if expected_type is not None:
            assert not [o for o in result.outcomes if isinstance(o, expected_type)]
        return
    assert expected_type is not None, "commonlang.sim.compare has no ExpectedDivergence"
    found = [o for o in result.outcomes if isinstance(o, expected_type)]
    for metamethod in divergent:
        assert any(o.metamethod == metamethod and
                   any(robot in str(o.robot) for robot in SHIELDBOT_NAMES) for o in found), \
            f"no ExpectedDivergence for {metamethod} on ShieldBot1: {found}"


@pytest.mark.parametrize("name", WITH_WARNINGS)
def test_warnings_for_absent_metamethods(results, name):
    """One warning per call site and target that lacks the metamethod, naming both
    (docs/language.md#missing-metamethods), and none for the robots that have it."""
    spec = SPECS[name]
    warnings = [line for line in _result(results, name).cli.stderr.splitlines()
                if "warning" in line]
    for line_number, metamethod, robot in spec.warnings:
        here = [w for w in warnings if f"{spec.path.name}:{line_number}:" in w]
        assert len(here) == 1, f"line {line_number}: {here or warnings}"
        assert metamethod in here[0] and robot in here[0], here[0]
    sites = {line_number for line_number, _, _ in spec.warnings}
    others = [w for w in warnings if not any(f"{spec.path.name}:{n}:" in w for n in sites)]
    assert not others, others
