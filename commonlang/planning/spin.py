"""Model checking a team's split with SPIN (Debian's `spin`): the Promela model of
promela.py is compiled into a verifier (`spin -a model.pml`, `gcc -o pan pan.c`)
and searched for acceptance cycles of its `ltl finished` claim under weak
fairness (`./pan -a -f`). One search finds all three kinds of refutation:

- a step whose preconditions do not hold (an assertion of the model);
- a deadlock: a run in which the robots block for good before they are done
  (SPIN extends a run that stops by stuttering in its last state, so it is an
  accepting cycle of "never finished");
- a livelock: a weakly fair run that goes round for ever without the goal and
  every robot done (the robots resend without end).

A refutation is replayed (`spin -t`) and its MSC lines become the counterexample:
the steps and messages in order, a cycle marked where it starts. The search is
bounded by the model's size (MAX_LOSS, the mailboxes) and by `-m` depth and
`-DMEMLIM`; the number of states stored is reported, so its cost can be seen.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

DEPTH = 100_000
MEMORY_MB = 512
TIMEOUT_S = 60                  # a search that takes longer is W0651, not a proof
STOPPED = "then nothing more happens: every robot waits for good"
_STATES = re.compile(r"(\d+) states, stored")
_ERRORS = re.compile(r"errors: (\d+)")


class SpinMissing(Exception):
    """spin or gcc is not installed, or would not build the verifier: the split is
    not model-checked."""


@dataclass(frozen=True)
class Check:
    """One run of the verifier."""

    name: str                   # 'safety' or 'liveness'
    errors: int
    states: int
    problem: str = ""           # what pan reported, for a refutation
    trace: tuple = ()           # the counterexample's MSC lines
    incomplete: str = ""        # why the search did not cover every state, if it did not


@dataclass
class Result:
    checks: list = field(default_factory=list)

    @property
    def holds(self) -> bool:
        return all(c.errors == 0 for c in self.checks)

    @property
    def refutation(self) -> Check | None:
        return next((c for c in self.checks if c.errors), None)

    @property
    def incomplete(self) -> str:
        return next((c.incomplete for c in self.checks if c.incomplete), "")

    @property
    def states(self) -> int:
        return sum(c.states for c in self.checks)


def available() -> bool:
    return bool(shutil.which("spin") and shutil.which("gcc"))


def _run(command, cwd):
    try:
        done = subprocess.run(command, cwd=cwd, capture_output=True, text=True,
                              timeout=TIMEOUT_S, env={**os.environ, "LC_ALL": "C"})
    except OSError as error:        # not runnable after all (a broken install)
        raise SpinMissing(f"{command[0]} did not run: {error}") from error
    return done.stdout + done.stderr, done.returncode


def _problem(output: str) -> str:
    for line in output.splitlines():
        if line.startswith("pan:") and ("invalid end state" in line or "assertion violated"
                                        in line or "acceptance cycle" in line):
            return line.split(":", 2)[-1].strip()
    return "SPIN reported an error"


def _replay(folder) -> tuple:
    output, _ = _run(["spin", "-t", "-k", "model.pml.trail", "model.pml"], folder)
    lines = []
    for line in output.splitlines():
        if "START OF CYCLE" in line:
            lines.append("then, over and over:")
        elif "MSC: " in line:
            lines.append(line.split("MSC: ", 1)[1].strip())
    if lines and lines[-1] == "then, over and over:":
        # a cycle of no step at all: the run stopped there (SPIN's stutter)
        lines[-1] = STOPPED
    return tuple(lines)


def check(text: str, cache: Path | None = None) -> Result:
    """Check a Promela model; SpinMissing when the tools are not there. A result
    is kept in `cache` (a folder) under the model's fingerprint: the same model
    gives the same answer, and a build of an unchanged team checks nothing."""
    if not available():
        raise SpinMissing("spin (and gcc) are needed to model-check a team's hand-overs")
    kept = cache / f"{fingerprint(text)}.json" if cache is not None else None
    if kept is not None and kept.is_file():
        try:
            return _loaded(json.loads(kept.read_text(encoding="utf-8")))
        except (OSError, ValueError, KeyError, TypeError):
            pass                 # a damaged entry is checked again
    result = Result([_verify(text)])
    if kept is not None:
        try:
            kept.parent.mkdir(parents=True, exist_ok=True)
            temporary = kept.with_suffix(f".{os.getpid()}.tmp")
            temporary.write_text(json.dumps([asdict(c) for c in result.checks]),
                                 encoding="utf-8")
            temporary.replace(kept)
        except OSError:
            pass                 # no cache: checked again next time
    return result


def _verify(text: str) -> Check:
    with tempfile.TemporaryDirectory(prefix="colc-spin-") as folder:
        Path(folder, "model.pml").write_text(text, encoding="utf-8")
        output, status = _run(["spin", "-a", "model.pml"], folder)
        if status:
            raise SpinMissing(f"spin refused the model: {_first_line(output)}")
        # -O0: the models are small, and gcc -O2 takes longer than the search
        output, status = _run(["gcc", "-O0", "-w", f"-DMEMLIM={MEMORY_MB}", "-o", "pan",
                               "pan.c"], folder)
        if status:
            raise SpinMissing(f"gcc did not compile SPIN's verifier: {_first_line(output)}")
        try:
            output, _ = _run(["./pan", f"-m{DEPTH}", "-a", "-f"], folder)
        except subprocess.TimeoutExpired:
            return Check("liveness", 0, 0, incomplete=f"the search took over {TIMEOUT_S} s")
        found, states = _ERRORS.search(output), _STATES.search(output)
        errors = int(found[1]) if found else 1
        stored = int(states[1]) if states else 0
        if not errors:
            return Check("liveness", 0, stored, incomplete=_incomplete(output))
        trail = Path(folder, "model.pml.trail")
        trace = _replay(folder) if trail.exists() else ()
        return Check("liveness", errors, stored, _problem(output), trace)


def _first_line(output: str) -> str:
    return next((line.strip() for line in output.splitlines() if line.strip()), "no message")


def _incomplete(output: str) -> str:
    if "max search depth too small" in output:
        return f"the search reached its depth limit ({DEPTH} steps)"
    if "out of memory" in output:
        return f"the search ran out of its {MEMORY_MB} MB"
    return ""


def _loaded(entries) -> Result:
    return Result([Check(e["name"], e["errors"], e["states"], e["problem"],
                         tuple(e["trace"]), e["incomplete"]) for e in entries])


@functools.cache
def _version() -> str:
    return _run(["spin", "-V"], None)[0]


def fingerprint(text: str) -> str:
    """What identifies a model's result: its text, the verifier's options and the
    SPIN that checked it."""
    key = f"{_version()}\n{DEPTH} {MEMORY_MB} -a -f\n{text}"
    return hashlib.sha256(key.encode()).hexdigest()[:24]
