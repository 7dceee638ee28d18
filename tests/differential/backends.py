"""Running one generated program on every back end and capturing its console.

    python      the python_ev3 program (PyKind/PyBot), run by a small runner in a
                subprocess that imports it and calls setup() once (the program's
                own main would call loop() forever); stdout, then stderr, where a
                fault's message goes before the program exits with status 1
    host-g++    the Arduino sketch (HostKind/HostBot) compiled by the host g++ -Os
                against the Arduino STAND-IN in tests/fixtures/host_arduino and run
                (setup(), loop() once); its Serial is stdout, and a halted board
                (noInterrupts()) ends the process with status 0
    avr-simavr  the same sketch built by colc's real avr-gcc build
                (commonlang.platforms.arduino.compile_sketch) and run in simavr
                (commonlang.platforms.arduino.simavr.harness.run_firmware); the console is the UART bytes

A `Run` is what one back end printed, line by line (Serial's "\\r\\n" read as a line
end), plus notes for how it ended when that was not the program's doing (an exit
status a fault does not explain, a signal, a timeout, a build failure). Notes are
compared with the lines: they are part of the behaviour.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from program_tree import END, SOURCE_NAME

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SEMANTICS = ROOT / "tests" / "fixtures" / "semantics"
HOST_ARDUINO = ROOT / "tests" / "fixtures" / "host_arduino"
BACKENDS = ("python", "host-g++", "avr-simavr")
CXX_FLAGS = ("-std=gnu++11", "-Os")
RUN_TIMEOUT = 10                 # seconds; every generated program ends in milliseconds
AVR_CLOCK = 16_000_000
UART_BYTES_PER_SECOND = 115200 / 10

RUNNER = '''\
"""Run a generated CommonLang program's setup() once (differential tester)."""
import importlib.util
import sys

spec = importlib.util.spec_from_file_location("colc_differential_program", sys.argv[1])
program = importlib.util.module_from_spec(spec)
spec.loader.exec_module(program)
program.setup()
'''


@dataclass
class Run:
    backend: str
    lines: list
    notes: list = field(default_factory=list)
    seconds: float = 0.0

    def observed(self) -> list:
        """What is compared: the console lines, then each note as `<note>`."""
        return self.lines + [f"<{note}>" for note in self.notes]


class ColcFailed(Exception):
    """colc rejected the generated program or crashed on it."""


def console_lines(data: bytes, serial: bool) -> list:
    """Decoded lines; on a Serial console println's "\\r\\n" ends a line."""
    text = data.decode("utf-8", errors="backslashreplace")
    if serial:
        text = text.replace("\r\n", "\n")
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def _ends_with_fault(lines) -> bool:
    return bool(lines) and lines[-1].endswith(": division by zero")


def _status_note(returncode) -> str:
    if returncode < 0:
        try:
            return f"killed by {signal.Signals(-returncode).name}"
        except ValueError:
            return f"killed by signal {-returncode}"
    return f"exit status {returncode}"


class Backends:
    """The tools and a work folder for one session: the stand-in header compiled
    once as a precompiled header, its main() compiled once, the Python runner."""

    def __init__(self, folder=None):
        self.folder = Path(folder or tempfile.mkdtemp(prefix="colc-differential-"))
        self.count = 0
        self.pool = ThreadPoolExecutor(3)
        self.gxx = shutil.which("g++")
        if self.gxx is None:
            raise RuntimeError("g++ is not installed")
        pch = self.folder / "stand-in"
        pch.mkdir(parents=True, exist_ok=True)
        for name in ("Arduino.h", "main.cpp"):
            shutil.copy(HOST_ARDUINO / name, pch / name)
        self._tool([self.gxx, *CXX_FLAGS, "-x", "c++-header", str(pch / "Arduino.h"),
                    "-o", str(pch / "Arduino.h.gch")])
        self._tool([self.gxx, *CXX_FLAGS, f"-I{pch}", "-c", str(pch / "main.cpp"),
                    "-o", str(pch / "main.o")])
        self.include = pch
        self.runner = self.folder / "run_setup.py"
        self.runner.write_text(RUNNER)

    @staticmethod
    def _tool(argv):
        done = subprocess.run(argv, check=False, capture_output=True, text=True,
                              timeout=120)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(argv)} failed:\n{done.stderr}")

    def close(self):
        self.pool.shutdown()
        shutil.rmtree(self.folder, ignore_errors=True)

    # ----- colc ----------------------------------------------------------------------

    def compile(self, source: str, folder: Path) -> dict:
        """{target name: generated text}; ColcFailed when colc does not compile it."""
        from commonlang.diagnostics import CompileError
        from commonlang.driver import CompileOptions, compile_file

        path = folder / SOURCE_NAME
        path.write_text(source, encoding="utf-8")
        try:
            result = compile_file(path, CompileOptions(config_paths=(SEMANTICS,)))
        except CompileError as exc:
            raise ColcFailed("colc rejected the program:\n"
                             + "\n".join(f"  {d.line}:{d.col}: {d.message}"
                                         for d in exc.diagnostics)) from None
        except Exception as exc:          # a crash in colc is a finding too
            raise ColcFailed(f"colc crashed: {type(exc).__name__}: {exc}") from exc
        return {o.target.name: o.text for o in result.outputs}

    # ----- running -------------------------------------------------------------------

    def run(self, source: str, avr: bool, expected_bytes: int = 2000, only=None,
            ends=True) -> dict:
        """{back end: Run} of one program (the back ends run side by side); `only`
        names the one back end to run (shrinking a divergence of that back end);
        `ends`: the program's last line is `end` or a fault (else simavr cannot
        tell a finished program from one still running)."""
        self.count += 1
        folder = self.folder / f"p{self.count}"
        folder.mkdir()
        wanted = [only] if only else ["python", "host-g++", *(["avr-simavr"] if avr else [])]
        try:
            texts = self.compile(source, folder)
            work = {"python": (self.run_python, texts["python_ev3"], folder),
                    "host-g++": (self.run_host, texts["arduino"], folder),
                    "avr-simavr": (self.run_avr, texts["arduino"], folder, expected_bytes,
                                   ends)}
            jobs = {name: self.pool.submit(*work[name]) for name in wanted if name in work}
            return {name: job.result() for name, job in jobs.items()}
        finally:
            shutil.rmtree(folder, ignore_errors=True)

    def run_python(self, text: str, folder: Path) -> Run:
        start = time.perf_counter()
        program = folder / "program.py"
        program.write_text(text, encoding="utf-8")
        env = {**os.environ, "PYTHONIOENCODING": "utf-8", "PYTHONDONTWRITEBYTECODE": "1"}
        try:
            # -S: no site-packages (the program needs only the standard library), so
            # nothing installed, or being reinstalled meanwhile, can print at start
            done = subprocess.run([sys.executable, "-S", str(self.runner), str(program)],
                                  check=False, capture_output=True, timeout=RUN_TIMEOUT,
                                  env=env)
        except subprocess.TimeoutExpired as exc:
            lines = console_lines((exc.stdout or b"") + (exc.stderr or b""), serial=False)
            return Run("python", lines, [f"timed out after {RUN_TIMEOUT} s"])
        lines = console_lines(done.stdout, serial=False) + console_lines(done.stderr,
                                                                         serial=False)
        expected = 1 if _ends_with_fault(lines) else 0     # a fault exits with status 1
        notes = [] if done.returncode == expected else [_status_note(done.returncode)]
        return Run("python", lines, notes, time.perf_counter() - start)

    def run_host(self, text: str, folder: Path) -> Run:
        start = time.perf_counter()
        sketch = folder / "host" / "Sketch" / "Sketch.ino"
        sketch.parent.mkdir(parents=True)
        sketch.write_text(text, encoding="utf-8")
        exe = folder / "host" / "sketch"
        build = subprocess.run(
            [self.gxx, *CXX_FLAGS, "-Winvalid-pch", f"-I{self.include}", "-x", "c++",
             "-include", "Arduino.h", str(sketch), "-x", "none",
             str(self.include / "main.o"), "-o", str(exe)],
            check=False, capture_output=True, text=True, timeout=120)
        if build.returncode != 0:
            return Run("host-g++", [], ["g++ could not build the sketch: "
                                        + _first_error(build.stderr)])
        try:
            done = subprocess.run([str(exe)], check=False, capture_output=True,
                                  timeout=RUN_TIMEOUT)
        except subprocess.TimeoutExpired as exc:
            return Run("host-g++", console_lines(exc.stdout or b"", serial=True),
                       [f"timed out after {RUN_TIMEOUT} s"])
        notes = [] if done.returncode == 0 else [_status_note(done.returncode)]
        return Run("host-g++", console_lines(done.stdout, serial=True), notes,
                   time.perf_counter() - start)

    def run_avr(self, text: str, folder: Path, expected_bytes: int, ends=True) -> Run:
        from commonlang.diagnostics import CompileError
        from commonlang.platforms.arduino import compile_sketch
        from commonlang.platforms.arduino.simavr.harness import run_firmware

        start = time.perf_counter()
        sketch = folder / "avr" / "Sketch" / "Sketch.ino"
        sketch.parent.mkdir(parents=True)
        sketch.write_text(text, encoding="utf-8")
        try:
            firmware = compile_sketch(sketch.parent)
        except CompileError as exc:
            return Run("avr-simavr", [], ["avr-gcc could not build the sketch: "
                                          + exc.diagnostics[0].message])
        # long enough to send twice what the model printed, plus half a second
        seconds = 0.5 + 2 * expected_bytes / UART_BYTES_PER_SECOND
        run = run_firmware(firmware.elf, firmware.board.mcu, AVR_CLOCK,
                           int(seconds * AVR_CLOCK), timeout=120)
        lines = console_lines(bytes(b for _, b in run.uart), serial=True)
        notes = []
        if run.end_reason == "crashed":
            notes.append("simavr: the AVR crashed")
        elif ends and (not lines or (lines[-1] != END and not _ends_with_fault(lines))):
            notes.append(f"simavr: still running after {seconds:.1f} s simulated")
        return Run("avr-simavr", lines, notes, time.perf_counter() - start)


def _first_error(stderr: str) -> str:
    """gcc's first error, without the file:line:col that differs from run to run."""
    for line in stderr.splitlines():
        if "error:" in line:
            return "error:" + line.split("error:", 1)[1]
    return stderr.strip().splitlines()[-1] if stderr.strip() else "(no message)"


def model_run(program) -> Run:
    """The reference model's console as a Run (reference_model.py)."""
    return Run("reference", list(program.outcome.lines))


class AvrSample:
    """Which programs also run on avr-simavr: every `every`-th one while Hypothesis
    generates; once a divergence has been found (Hypothesis then shrinks it and
    replays the result), exactly when that divergence involved the AVR, so that
    shrinking neither loses an AVR-only failure nor pays for runs it does not need.
    (A drawn choice would shrink the same way, but Hypothesis draws small integers
    so unevenly that the sampling rate would be anyone's guess.)"""

    def __init__(self, every: int):
        self.every = every
        self.drawn = 0
        self.after_failure = None       # None while generating; else avr or not

    def next(self) -> bool:
        if self.after_failure is not None:
            return self.after_failure
        self.drawn += 1
        return self.every > 0 and self.drawn % self.every == 0

    def failed(self, divergence):
        if self.after_failure is None:
            self.after_failure = "avr-simavr" in divergence.kinds

    def reset(self):
        self.after_failure = None


def fails_the_same_way(backends: Backends, target):
    """still_fails for reduction.reduce_program: the program still shows the
    (back end, kind) `target` (only that back end runs)."""
    backend = target[0]

    def still_fails(program) -> bool:
        divergence = check(backends, program, avr=backend == "avr-simavr", only=backend)
        return divergence is not None and target in divergence.pairs

    return still_fails


def check(backends: Backends, program, avr: bool, only=None):
    """Run a generated program everywhere (or on the back end `only`); the
    Divergence, or None when they and the reference model print the same."""
    from divergence import Divergence, compare

    observed = {"reference": model_run(program).observed()}
    lines = program.outcome.lines
    ends = bool(lines) and (lines[-1] == END or program.outcome.fault_line is not None)
    try:
        runs = backends.run(program.source, avr, program.outcome.text_bytes, only, ends)
    except ColcFailed as exc:
        from divergence import general

        lines = str(exc).splitlines()
        kind = lines[0].rstrip(":") + (": " + lines[1].split(": ", 1)[-1] if len(lines) > 1
                                       else "")
        return Divergence({**observed, "colc": lines}, {"colc": general(kind)},
                          [["reference"], ["colc"]], program.source)
    observed.update({name: run.observed() for name, run in runs.items()})
    return compare(observed, program.source)
