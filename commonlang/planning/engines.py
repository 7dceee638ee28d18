"""The planners behind `achieve`, behind one interface: Fast Downward (the
`up-fast-downward` wheel's own driver, `pip install 'colc[planning]'`) when it is
installed, pyperplan (a core dependency) otherwise.

Each engine runs as a separate process on PDDL files, as its own command line
does, for three reasons measured or seen here:
- a time limit that always holds: the process is ended at the deadline, where a
  search inside colc's process could only be asked to stop;
- the same plan under any PYTHONHASHSEED: both planners are (partly) Python, and
  pyperplan's grounding and tie-breaking follow set order, so the child gets a
  fixed seed (in-process, a 20-object errand gave 4 different plans for 5 seeds);
- what colc solves is the very PDDL `colc plan -o` writes.

Each goal is searched twice at most: first for a good plan fast (Fast
Downward's lama-first; pyperplan's greedy best-first search with hFF), then,
for a tenth of the time limit, for a cheaper one with A* and the LM-cut
heuristic, which never overestimates (Fast Downward's A* only looks below the
first plan's cost). When A* finishes, the plan is optimal by cost; when it does
not, the first plan stands, reported as not proven optimal with the lower bound
A* had proven. A* first (it was, with half the limit) spent 5 s of every goal of
a 50-object errand proving what lama-first had found in 0.3 s.

Why Fast Downward, and its own driver: measured with bench/bench_planning.py on
the same PDDL (errands of 5-100 objects, 3 goals; two runs on a shared
machine), lama-first planned the 100 objects in 3.2-4.3 s against pyperplan's
greedy search's 15-21 s, for plans of the same cost, and A* with LM-cut proved
the 50-object plans optimal in 73 s where pyperplan's did not finish in 60 s; in
a building with a lift (cost 10) and stairs (2 a floor), only Fast Downward's A*
found the cheapest plans (cost 40 and 44 against 56-58). Through
unified-planning the same solve took 2.6-3.6 s more, to import it. pyperplan
stays the fallback that always installs: pure Python, no binary, but it reads no
action costs (`honours_costs`), so its plans have the fewest steps, not the
lowest cost, which solve() says.
"""

from __future__ import annotations

import importlib.util
import os
import queue
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path


class PlanningStopped(Exception):
    """The engine gave no answer for the goal: out of time, or failed."""


class PlanTimeout(PlanningStopped):
    """The engine did not finish within the time limit; the message says what it tried."""


class EngineFailure(PlanningStopped):
    """The engine stopped with an error of its own (its output is in the message)."""


@dataclass(frozen=True)
class Found:
    """A plan an engine found: operator names as PDDL writes them, `(goto hall kitchen)`."""

    steps: tuple[str, ...]
    optimal: bool               # proven optimal for the costs the engine read
    lower_bound: int | None     # a proven lower bound on the optimal cost, if not optimal
    search: str                 # how it was found, for `colc plan`


# the part of the time limit a search for a cheaper plan than the first may take
# (1 s of the default 10 s: a build is not spent proving what is already good)
OPTIMAL_SHARE = 0.1
LAMA = "Fast Downward lama-first"
# Fast Downward's lama-first configuration (its driver's alias of that name): greedy
# search on the FF and landmark heuristics with preferred operators, costs ignored
LAMA_FIRST = ("let(hlm, eval_modify_costs(landmark_sum(lm_factory=lm_reasonable_orders_hps("
              "lm_rhw()), pref=false), cost_type=one), let(hff, eval_modify_costs(ff(), "
              "cost_type=one), lazy_greedy([hff, hlm], preferred=[hff, hlm], cost_type=one, "
              "reopen_closed=false)))")
OPTIMAL = "Fast Downward A* with LM-cut: optimal by cost"

# an engine run's outcomes besides a plan
UNSOLVABLE = "unsolvable"       # the search proved there is no plan
_OUT_OF_TIME = "out of time"
_INCOMPLETE = "stopped without a proof"
STOPPED = "stopped: enough"     # _run's status of a run ended once it had said enough


def _run(command, folder, seconds, stdin=None, env=(), enough=None):
    """(exit status, stdout) of `command` in `folder`, ended (with its children,
    the engine's own processes) after `seconds`: (None, output so far) then.
    `stdin`: a file in `folder` to read from; `env`: more environment variables;
    `enough(line)`: true for a line after which the rest is not needed, the run
    then ended early: (STOPPED, output so far)."""
    env = dict(os.environ, PYTHONHASHSEED="0", **dict(env))
    deadline = time.monotonic() + max(seconds, 0.001)
    lines = queue.Queue()
    with open(Path(folder, stdin) if stdin else os.devnull) as given, \
            subprocess.Popen(command, cwd=folder, env=env, stdin=given,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             start_new_session=True) as child:
        # (a thread reads, so that waiting for a line can end at the deadline)
        reader = threading.Thread(target=_read_lines, args=(child.stdout, lines), daemon=True)
        reader.start()
        out, status = [], None
        while True:
            try:
                line = lines.get(timeout=max(deadline - time.monotonic(), 0.001))
            except queue.Empty:
                break                               # out of time
            if line is None:                        # the output ended: so did the run
                status = child.wait()
                break
            out.append(line)
            if enough is not None and enough(line):
                status = STOPPED
                break
        if status is None or status == STOPPED:
            _end(child)
        reader.join(timeout=5)
        return status, "".join(out)


def _read_lines(stream, lines):
    for line in stream:
        lines.put(line)
    lines.put(None)


def _end(child):
    """End the child and the processes it started (a driver and its search)."""
    try:
        if hasattr(os, "killpg"):
            os.killpg(child.pid, signal.SIGKILL)
        else:
            child.kill()
    except ProcessLookupError:
        pass
    child.wait()


class FastDownward:
    """Fast Downward from the up-fast-downward wheel: its translator and its search
    binary, run as its driver (fast-downward.py) runs them. colc starts them itself:
    the driver is one more Python start for each, 0.3-0.4 s of every goal here."""

    name = "Fast Downward"
    honours_costs = True

    def __init__(self, driver: Path):
        self.driver = driver
        self.bin = driver.parent / "builds" / "release" / "bin"
        self.binary = next(p for p in (self.bin / "downward", self.bin / "downward.exe")
                           if p.is_file())

    @classmethod
    def find(cls) -> FastDownward | None:
        spec = importlib.util.find_spec("up_fast_downward")
        if spec is None or not spec.origin:
            return None
        driver = Path(spec.origin).parent / "downward" / "fast-downward.py"
        binary = driver.parent / "builds" / "release" / "bin" / "downward"
        if not driver.is_file() or not (binary.is_file() or binary.with_suffix(".exe").is_file()):
            return None
        return cls(driver)

    def command(self, *args: str) -> list[str]:
        """The driver's command line (what a person runs on colc plan -o's files)."""
        return [sys.executable, str(self.driver), "--log-level", "warning", *args]

    def solve(self, domain_pddl: str, problem_pddl: str, seconds: float) -> Found | str:
        deadline = time.monotonic() + seconds
        with tempfile.TemporaryDirectory(prefix="colc-plan-") as folder:
            Path(folder, "domain.pddl").write_text(domain_pddl)
            Path(folder, "problem.pddl").write_text(problem_pddl)
            # the translator's package is in the bin folder, as the driver finds it
            path = os.pathsep.join(filter(None, [str(self.bin), os.environ.get("PYTHONPATH")]))
            status, out = _run([sys.executable, "-m", "fast_downward.translate", "domain.pddl",
                                "problem.pddl", "--sas-file", "task.sas"], folder, seconds,
                               env={"PYTHONPATH": path})
            if status is None:
                raise PlanTimeout("Fast Downward's translator did not finish")
            if status == 10:                # the translator proved it unsolvable
                return UNSOLVABLE
            if status != 0:
                raise EngineFailure(f"Fast Downward's translator stopped ({status}):\n{out}")
            if "Generating unsolvable task" in out:     # e.g. the goal violates a mutex
                return UNSOLVABLE
            first, _ = self._search(folder, None, deadline - time.monotonic())
            if first == _INCOMPLETE:
                # lama-first gave up without a proof: A*, which is complete, decides
                first, _ = self._search(folder, "astar(lmcut())", deadline - time.monotonic())
                if isinstance(first, Found):
                    return Found(first.steps, True, None, OPTIMAL)
            if first in (_OUT_OF_TIME, _INCOMPLETE):
                raise PlanTimeout("Fast Downward's lama-first found no plan in that time")
            if first == UNSOLVABLE:
                return UNSOLVABLE
            cost = _plan_cost(Path(folder, "plan").read_text())
            # a cheaper plan, or the proof there is none, with A* and LM-cut
            share = min(seconds * OPTIMAL_SHARE, deadline - time.monotonic())
            if cost is None or share <= 0.05:
                return Found(first.steps, False, None, LAMA + ": not proven optimal")
            # (A* prunes by g only: once its f reaches the bound, the proof is done)
            better, out = self._search(folder, f"astar(lmcut(), bound={cost}, "
                                               f"max_time={share:.3f})",
                                       min(share + 1.0, deadline - time.monotonic()),
                                       enough=lambda line: _f_value(line) >= cost)
            if better == _OUT_OF_TIME:
                better = _INCOMPLETE            # (the process was ended: same as max_time)
            if isinstance(better, Found):
                return Found(better.steps, True, None, OPTIMAL)
            if better == UNSOLVABLE:        # none cheaper than lama-first's
                return Found(first.steps, True, None, f"{LAMA}, proven optimal by A* with "
                                                      "LM-cut")
            bound = _lower_bound(out)
            if bound is not None and bound >= cost:
                # it took out a node of f-value `cost` before any plan: none is cheaper
                return Found(first.steps, True, None, f"{LAMA}, proven optimal by A* with "
                                                      "LM-cut")
            return Found(first.steps, False, bound,
                         f"{LAMA}: not proven optimal (A* with LM-cut ran out of its "
                         f"{share:.1f} s" + (f"; the optimal cost is at least {bound}"
                                            if bound is not None else "") + ")")

    def _search(self, folder, search, seconds, enough=None):
        """(Found, UNSOLVABLE, _OUT_OF_TIME or _INCOMPLETE; the engine's output);
        `search` is a search option of Fast Downward, None for lama-first."""
        plan = Path(folder, "plan")
        plan.unlink(missing_ok=True)
        status, out = _run([str(self.binary), "--search", search or LAMA_FIRST,
                            "--internal-plan-file", "plan"], folder, seconds, stdin="task.sas",
                           enough=enough)
        if status == STOPPED:
            return _INCOMPLETE, out
        if status is None or status in (23, 24):
            return _OUT_OF_TIME, out
        if status == 12:                # gave up: its max_time, or an incomplete search
            return _INCOMPLETE, out
        if status in (11, 13):          # (13: none within the bound)
            return UNSOLVABLE, out
        if status not in (0, 1, 2, 3) or not plan.is_file():
            raise EngineFailure(f"Fast Downward's search stopped ({status}):\n{out}")
        return Found(_plan_steps(plan.read_text()), True, None, ""), out


class Pyperplan:
    """pyperplan's own command line (`python -m pyperplan`), which plans with unit costs."""

    name = "pyperplan"
    honours_costs = False

    def solve(self, domain_pddl: str, problem_pddl: str, seconds: float) -> Found | str:
        deadline = time.monotonic() + seconds
        with tempfile.TemporaryDirectory(prefix="colc-plan-") as folder:
            Path(folder, "domain.pddl").write_text(domain_pddl)
            Path(folder, "problem.pddl").write_text(problem_pddl)
            first = self._search(folder, "gbf", "hff", seconds)
            if first is _OUT_OF_TIME:
                raise PlanTimeout("pyperplan's greedy best-first search found no plan in "
                                  "that time")
            if first is UNSOLVABLE:     # its search is complete: there is none
                return UNSOLVABLE
            share = min(seconds * OPTIMAL_SHARE, deadline - time.monotonic())
            fewest = self._search(folder, "astar", "lmcut", share) if share > 0.05 \
                else _OUT_OF_TIME
            if isinstance(fewest, Found):
                return Found(fewest.steps, True, None, "pyperplan A* with LM-cut: fewest steps")
            return Found(first.steps, False, None,
                         "pyperplan greedy best-first with hFF: not proven optimal (A* with "
                         f"LM-cut ran out of its {share:.1f} s)")

    @staticmethod
    def _search(folder, search, heuristic, seconds):
        solution = Path(folder, "problem.pddl.soln")
        solution.unlink(missing_ok=True)
        status, out = _run([sys.executable, "-m", "pyperplan", "-l", "warning", "-s", search,
                            "-H", heuristic, "domain.pddl", "problem.pddl"], folder, seconds)
        if status is None:
            return _OUT_OF_TIME
        if status != 0:
            raise EngineFailure(f"pyperplan stopped ({status}):\n{out}")
        if not solution.is_file():      # both searches are complete: there is none
            return UNSOLVABLE
        return Found(_plan_steps(solution.read_text()), True, None, "")


def _plan_steps(text: str) -> tuple[str, ...]:
    """The steps of a plan file: one `(operator args)` a line, `;` comments."""
    return tuple(line.strip().lower() for line in text.splitlines()
                 if line.strip().startswith("("))


def _plan_cost(text) -> int | None:
    """The cost Fast Downward writes under a plan: `; cost = 6 (general cost)`."""
    found = re.search(r"; cost = (\d+)", text)
    return int(found.group(1)) if found else None


def _f_value(line) -> int:
    """The f-value of a line of Fast Downward's A* (`f = 36, 7321 evaluated, ...`), or -1."""
    found = re.search(r"\bf = (\d+)", line)
    return int(found.group(1)) if found else -1


def _lower_bound(output) -> int | None:
    """The highest f-value Fast Downward's A* reported. Until A* has found a plan of
    the optimal cost c, a node of the optimal plan waits with an f-value of at most c
    (LM-cut never overestimates), so every node it takes out has f <= c: the highest
    f it reports is a lower bound of c; one at the bound proves no cheaper plan."""
    values = [int(v) for v in re.findall(r"\bf = (\d+)", output)]
    return max(values) if values else None


_ENGINE: list[FastDownward | Pyperplan] = []      # the one found, once looked for


def engine() -> FastDownward | Pyperplan:
    """The engine colc plans with: Fast Downward when installed, else pyperplan."""
    if not _ENGINE:
        _ENGINE.append(FastDownward.find() or Pyperplan())
    return _ENGINE[0]


def describe(chosen: FastDownward | Pyperplan | None = None) -> str:
    """One line on the engine colc plans with, for `colc plan`."""
    chosen = chosen or engine()
    if isinstance(chosen, FastDownward):
        return "Fast Downward (the up-fast-downward wheel's driver)"
    return ("pyperplan; Fast Downward is not installed (pip install 'colc[planning]' "
            "plans by cost, and faster)")


# a plan is a function of the PDDL: a language server or `colc plan` that plans
# the same text again gets the same plan without running an engine
_MEMO: dict = {}
_MEMO_SIZE = 256


def solve_pddl(domain_pddl, problem_pddl, seconds, use=None) -> Found | str:
    """A Found plan, or UNSOLVABLE; raises PlanTimeout after `seconds`."""
    chosen = use or engine()
    key = (chosen.name, domain_pddl, problem_pddl)
    if key in _MEMO:
        return _MEMO[key]
    result = chosen.solve(domain_pddl, problem_pddl, seconds)
    # (a plan not proven optimal may be bettered with more time: not kept)
    if result == UNSOLVABLE or (isinstance(result, Found) and result.optimal):
        if len(_MEMO) >= _MEMO_SIZE:
            _MEMO.pop(next(iter(_MEMO)))
        _MEMO[key] = result
    return result
