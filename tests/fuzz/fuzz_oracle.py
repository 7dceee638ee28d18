"""What the fuzz suite asserts of one input: colc answers with diagnostics that each say
where (file:line, and the column in a script), or with programs that compile. Anything
else is a finding: a traceback, a hang, a diagnostic without a place, or a program
its compiler refuses.

    Python programs   compile() (what py_compile does, without writing a .pyc)
    C++ sketches      avr-g++ -fsyntax-only against the real Arduino core, with the
                      flags colc's own build uses; a HostKind sketch (the differential
                      tester's) with the host g++ against the Arduino stand-in of
                      tests/fixtures/host_arduino; and one in `avr_every` accepted
                      sketches through the whole avr-gcc build (compile_sketch)
"""

from __future__ import annotations

import shutil
import signal
import subprocess
import tempfile
import traceback
from dataclasses import dataclass
from pathlib import Path

from fuzz_mutations import ROBOT_FOLDERS, ROOT, robot_input, script_input

HOST_ARDUINO = ROOT / "tests" / "fixtures" / "host_arduino"
AVR_BOARDS = ("uno", "nano", "mega2560")
HANG_SECONDS = 30          # the slowest accepted input (thousands of repeated lines) takes ~2 s


@dataclass
class Verdict:
    outcome: str            # "rejected", "compiled" or "finding"
    kind: str = ""          # for a finding: one line that names the class of the bug
    detail: str = ""

    @property
    def found(self) -> bool:
        return self.outcome == "finding"


def judge_input(pick, oracle, robots: bool):
    """(input text, robot files, Verdict) of one mutated script, or of an example
    script with mutated robot files."""
    if robots:
        files, text = robot_input(pick)
    else:
        files, (_source, text) = {}, script_input(pick)
    return text, files, oracle.script(text, files)


class Hang(Exception):
    pass


def _alarm(_signum, _frame):
    raise Hang()


class Oracle:
    """Judges inputs one at a time in a scratch folder of its own."""

    def __init__(self, avr_every: int = 25, folder=None):
        self.folder = Path(folder or tempfile.mkdtemp(prefix="colc-fuzz-"))
        self.avr_every = avr_every
        self.counts = {"rejected": 0, "compiled": 0, "finding": 0, "c++ checked": 0,
                       "avr-gcc builds": 0, "host g++": 0}
        self._avr_flags = None
        self._cxx = 0

    def close(self):
        shutil.rmtree(self.folder, ignore_errors=True)

    # ----- one input ----------------------------------------------------------------

    def script(self, text: str, robots: dict | None = None) -> Verdict:
        """Judge a script (its robots found in `robots` {name: xml text}, then the
        corpus's robot folders, then the shipped ones)."""
        work = Path(tempfile.mkdtemp(dir=self.folder))
        try:
            path = work / "Fuzz.commonlang"
            path.write_text(text, encoding="utf-8", errors="surrogatepass")
            for name, xml in (robots or {}).items():
                (work / f"{name}.xml").write_text(xml, encoding="utf-8",
                                                  errors="surrogatepass")
            verdict = self._judge(path, work)
        finally:
            shutil.rmtree(work, ignore_errors=True)
        self.counts[verdict.outcome] += 1
        return verdict

    def _judge(self, path: Path, work: Path) -> Verdict:
        from commonlang.diagnostics import CompileError
        from commonlang.driver import CompileOptions, compile_file

        previous = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, HANG_SECONDS)
        try:
            result = compile_file(path, CompileOptions(config_paths=tuple(ROBOT_FOLDERS)))
        except CompileError as exc:
            return self._located(exc.diagnostics, path)
        except Hang:
            return Verdict("finding", f"hang: no answer within {HANG_SECONDS} s")
        except BaseException as exc:      # noqa: BLE001 -- any escape is the finding
            return Verdict("finding", _traceback_kind(exc), traceback.format_exc())
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
        unlocated = self._located(result.diagnostics, path)
        if unlocated.found:
            return unlocated
        for output in result.outputs:
            problem = self._compiles(output, work)
            if problem:
                return Verdict("finding", problem[0], problem[1])
        return Verdict("compiled")

    @staticmethod
    def _located(diagnostics, path: Path) -> Verdict:
        for d in diagnostics:
            in_script = Path(d.file) == path
            if not d.file or d.line < 1 or (in_script and d.col < 1):
                return Verdict("finding", f"diagnostic without a place: {_general(d.message)}",
                               f"{d.file}:{d.line}:{d.col}: {d.message}")
        return Verdict("rejected")

    # ----- compiling the outputs -----------------------------------------------------------

    def _compiles(self, output, work: Path):
        """None, or (kind, detail) when the output's compiler refuses it."""
        if output.target.backend == "python":
            try:
                compile(output.text, output.path, "exec")
            except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
                return (f"Python output does not compile: {type(exc).__name__}: "
                        f"{_general(str(exc).split(' (')[0])}", output.text)
            return None
        kind = output.program.kind
        board = kind.board or "uno"
        if kind.name == "HostKind":
            self.counts["host g++"] += 1
            return self._host_gxx(output.text, work)
        if board not in AVR_BOARDS:
            return None                # an ESP8266 sketch: no ESP core on this machine
        self.counts["c++ checked"] += 1
        self._cxx += 1
        if self.avr_every and self._cxx % self.avr_every == 0:
            return self._avr_build(output, work, board)
        return self._avr_syntax(output.text, work, board)

    def _avr_syntax(self, text, work: Path, board: str):
        from commonlang.platforms.arduino.firmware.boards import board_profile
        from commonlang.platforms.arduino.firmware.build_flags import build_flags
        from commonlang.platforms.arduino.firmware.compile_units import include_flags
        from commonlang.platforms.arduino.firmware.avr_toolchain import avr_toolchain

        if self._avr_flags is None or self._avr_flags[0] != board:
            profile = board_profile(board)
            tools = avr_toolchain()
            flags = build_flags(profile, tools.major_version)
            self._avr_flags = (board, [tools.gxx, *flags.for_language("cpp"),
                                       *include_flags([profile.core_dir, profile.variant_dir])])
        sketch = work / "sketch.cpp"
        sketch.write_text(text, encoding="utf-8")
        done = subprocess.run([*self._avr_flags[1], "-fsyntax-only", "-x", "c++", str(sketch)],
                              capture_output=True, text=True, errors="replace", timeout=120)
        if done.returncode != 0:
            return f"avr-g++ refuses the sketch: {_first_error(done.stderr)}", done.stderr + text
        return None

    def _host_gxx(self, text, work: Path):
        sketch = work / "host.cpp"
        sketch.write_text(text, encoding="utf-8")
        done = subprocess.run(["g++", "-std=gnu++11", "-fsyntax-only", f"-I{HOST_ARDUINO}",
                               "-x", "c++", "-include", "Arduino.h", str(sketch)],
                              capture_output=True, text=True, errors="replace", timeout=120)
        if done.returncode != 0:
            return f"host g++ refuses the sketch: {_first_error(done.stderr)}", done.stderr + text
        return None

    def _avr_build(self, output, work: Path, board: str):
        from commonlang.diagnostics import CompileError
        from commonlang.platforms.arduino import compile_sketch
        from commonlang.driver import write_outputs

        self.counts["avr-gcc builds"] += 1
        try:
            write_outputs(type("One", (), {"outputs": [output]})(), work / "out")
        except CompileError as exc:
            # colc accepted a program it cannot write (a name too long for the file system)
            message = exc.diagnostics[0].message if exc.diagnostics else "?"
            return f"colc cannot write the program it accepted: {_general(message)}", \
                "\n".join(str(d) for d in exc.diagnostics)
        try:
            compile_sketch((work / "out" / output.path).parent, board=board)
        except CompileError as exc:
            message = exc.diagnostics[0].message if exc.diagnostics else "?"
            if "does not fit" in message:
                return None            # too big for the board is a located, fair answer
            return (f"avr-gcc cannot build the sketch: {_general(message)}",
                    "\n".join(str(d) for d in exc.diagnostics) + "\n" + output.text)
        return None


def _first_error(stderr: str) -> str:
    line = next((line for line in stderr.splitlines() if " error: " in line), stderr[:200])
    return _general(line.split(" error: ", 1)[-1])


def _general(message: str) -> str:
    """A message without what changes from input to input, so one bug is one class."""
    import re

    message = re.sub(r"‘[^’]*’|'[^']*'|\"[^\"]*\"", "'…'", message)
    return re.sub(r"\d+", "N", message)[:160]


def _traceback_kind(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    ours = [f for f in frames if "/commonlang/" in f.filename] or frames
    where = f"{Path(ours[-1].filename).name}:{ours[-1].name}" if ours else "?"
    return f"traceback: {type(exc).__name__} in {where}"
