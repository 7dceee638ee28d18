"""Comparing simulated runs: do all targets of a script call the same metamethods,
with the same arguments, in the same order, at about the same times, and end the
same way (a fault at the same line counts like a call)?

Only metamethods that every compared robot kind implements are compared: a call
to one that some target lacks is left out of that target's program
(docs/language.md#missing-metamethods), so its absence there is the language's
promise, not a divergence. Where such
a call was used in an expression it evaluated to its default on that robot (the
trace has an `absent` event): what happens after that may differ, so a difference
from then on is an *expected* divergence, reported apart, naming the metamethod
and the robot; it does not make `colc sim --compare` fail.

Times are compared twice, so that a call that takes a different time shows up at
once while the small drift every target has does not add up to a failure:
- step: the time since the previous compared call may differ by at most
  STEP_TOLERANCE_MS plus STEP_TOLERANCE_FRACTION of the longer of the two steps (a
  TurnLeft(90) that turns 45 degrees takes half the time: caught here);
- drift: the times since start may differ by at most DRIFT_TOLERANCE_MS plus
  DRIFT_TOLERANCE_FRACTION of the time (start-up differs by a few ms; every loop
  round may add up to 1 ms of overhead on one robot and not on the other).
Near the end of the shorter run, a call the other run made but this one had no
time left for is not a divergence.

Values and timing are judged apart: the calls, their arguments and their order are
compared first, over the whole run, and a difference there is a Divergence; only
when they all agree are the times compared, and a time beyond the tolerance is a
TimingDifference (a Divergence too, so it fails the run) that says by how much
and its likely cause: serial output (one run printed lines in that step and the
other printed fewer), or computation (neither printed: the program's own code, or
a native body, took the time). `Tolerance(ms)` (`colc sim --timing-tolerance MS`)
sets the fixed part: steps within MS + 5 %, times within 2 MS + 2 %.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable
from dataclasses import dataclass

from commonlang.platform.trace import DEFAULTED, MetaCall
from commonlang.sim.simulator import SimRun

FAULT = "fault"          # a fault, compared like a last call (no metamethod is lower-case)

# 2 ms: the promise of docs/language.md#time for a duration; 3 ms more for calls that take
# time of their own on some robots (a Shield-Bot's IR detector reads for 2 ms a
# side, a poll of colc bridge takes 2 ms of serial time).
STEP_TOLERANCE_MS = 5.0
STEP_TOLERANCE_FRACTION = 0.05
DRIFT_TOLERANCE_MS = 10.0
DRIFT_TOLERANCE_FRACTION = 0.02
CONTEXT = 3


@dataclass(frozen=True)
class Tolerance:
    """How far the times of two runs may differ: `ms` is the fixed part of a step's
    tolerance, twice it the fixed part of the drift's."""

    ms: float = STEP_TOLERANCE_MS

    def step(self, step_ms: float) -> float:
        """How much two steps between consecutive calls, of about step_ms, may differ."""
        return self.ms + STEP_TOLERANCE_FRACTION * step_ms

    def drift(self, t_ms: float) -> float:
        """How far apart two calls at about t_ms since start may be."""
        return self.ms * DRIFT_TOLERANCE_MS / STEP_TOLERANCE_MS + DRIFT_TOLERANCE_FRACTION * t_ms

    def describe(self) -> str:
        """The rule in words, for messages."""
        return (f"steps between calls within {self.ms:g} ms + "
                f"{STEP_TOLERANCE_FRACTION * 100:g} %, times within "
                f"{self.ms * DRIFT_TOLERANCE_MS / STEP_TOLERANCE_MS:g} ms + "
                f"{DRIFT_TOLERANCE_FRACTION * 100:g} %")


DEFAULT_TOLERANCE = Tolerance()


def step_tolerance(step_ms: float) -> float:
    """How much two steps between consecutive calls, of about step_ms, may differ."""
    return DEFAULT_TOLERANCE.step(step_ms)


def drift_tolerance(t_ms: float) -> float:
    """How far apart two calls at about t_ms since start may be."""
    return DEFAULT_TOLERANCE.drift(t_ms)


def describe_tolerance(tolerance: Tolerance = DEFAULT_TOLERANCE) -> str:
    """The rule in words, for messages."""
    return tolerance.describe()


@dataclass(frozen=True)
class Divergence:
    """The first place two runs differ."""

    reference: str                  # labels of the two runs
    other: str
    index: int                      # 0-based position in the compared calls
    reason: str                     # call | missing | time | ended | fault
    left: tuple[MetaCall, ...]      # the compared calls of the reference run
    right: tuple[MetaCall, ...]     # ... and of the other
    summary: str

    def diff(self) -> str:
        """The first difference as a unified-diff style block with a little context."""
        out = [f"--- {self.reference}", f"+++ {self.other}", f"@@ {self.summary} @@"]
        for i in range(max(0, self.index - CONTEXT), self.index):
            a, b = self.left[i], self.right[i]
            out.append(f"   #{i + 1:<4} {a.label():<28} {a.t_ms:10.1f} ms | {b.t_ms:.1f} ms")
        last = min(self.index + 1, max(len(self.left), len(self.right)))
        for i in range(self.index, last + 1):
            mine = self.left[i] if i < len(self.left) else None
            theirs = self.right[i] if i < len(self.right) else None
            if mine is not None:
                out.append(f"-  #{i + 1:<4} {mine.label():<28} {mine.t_ms:10.1f} ms")
            if theirs is not None:
                out.append(f"+  #{i + 1:<4} {theirs.label():<28} {theirs.t_ms:10.1f} ms")
        return "\n".join(out)


@dataclass(frozen=True)
class TimingDifference(Divergence):
    """Runs whose calls and values all agree but whose times do not: by how much
    (`size_ms` beyond what was allowed is `size_ms - allowed_ms`), and the likely
    cause in words."""

    size_ms: float = 0.0
    allowed_ms: float = 0.0
    cause: str = ""


@dataclass(frozen=True)
class ExpectedDivergence:
    """Two runs that differ after one of them used the default of a metamethod its
    robot lacks (docs/language.md#missing-metamethods): the language's promise, not a bug."""

    reference: str
    other: str
    metamethod: str
    robot: str                      # the label of the run whose robot lacks it
    used_ms: float                  # when that robot first used the default
    divergence: Divergence          # what differs, from then on

    @property
    def summary(self) -> str:
        return (f"{self.metamethod} is not implemented by {self.robot}, where it evaluated "
                f"to its default at {self.used_ms:.1f} ms; from then on the runs may "
                f"differ ({self.divergence.summary})")


@dataclass(frozen=True)
class Agreement:
    """Two runs that agree: how many calls and how far apart their times were."""

    reference: str
    other: str
    calls: int                      # metamethod calls compared
    largest_gap_ms: float
    fault: bool = False             # both ended by the same fault, compared too


# what comparing two runs found (a TimingDifference is a Divergence)
Comparison = Divergence | ExpectedDivergence | Agreement


def compared_metamethods(runs: Iterable[SimRun]) -> set[str]:
    """The metamethods every run's robot kind implements."""
    names = None
    for sim_run in runs:
        names = set(sim_run.implemented) if names is None else names & sim_run.implemented
    return names or set()


def _compared_calls(sim_run, names) -> tuple:
    """The calls of a run that are compared, a fault at its end as the last one."""
    calls = [c for c in sim_run.calls if c.name in names]
    calls += [MetaCall(e.t_ms, FAULT, (e.detail,), e.detail)
              for e in sim_run.events if e.source == "fault"][:1]
    return tuple(calls)


def _first_default(runs, until_ms):
    """(metamethod, run) of the first default a run used by until_ms, or None."""
    found = None
    for sim_run in runs:
        for event in sim_run.events:
            if event.source == "absent" and event.detail == DEFAULTED and \
                    event.t_ms <= until_ms:
                if found is None or event.t_ms < found[2]:
                    found = (event.name, sim_run, event.t_ms)
                break
    return found


def compare_pair(reference: SimRun, other: SimRun, names: Collection[str],
                 tolerance: Tolerance = DEFAULT_TOLERANCE) -> Comparison:
    """Divergence (TimingDifference when only the times differ),
    ExpectedDivergence or Agreement of two SimRuns over the metamethods `names`."""
    outcome = _compare_values(reference, other, names, tolerance)
    timing = _compare_times(reference, other, names, tolerance)
    # A run whose times went wrong makes more or fewer calls in the same time: a
    # call missing at the end, or another ending, then follows from the timing
    if outcome is None or (outcome.reason in ("missing", "ended") and
                           isinstance(timing, TimingDifference) and
                           timing.index <= outcome.index):
        outcome = timing
    if isinstance(outcome, Divergence) and not isinstance(outcome, TimingDifference):
        left, right = outcome.left, outcome.right
        times = [calls[outcome.index].t_ms for calls in (left, right)
                 if outcome.index < len(calls)]
        until = max(times) if times else max(reference.end.t_ms, other.end.t_ms)
        default = _first_default((reference, other), until)
        if default is not None:
            metamethod, sim_run, used_ms = default
            return ExpectedDivergence(reference.label, other.label, metamethod,
                                      sim_run.label, used_ms, outcome)
    return outcome


def _compare_values(reference, other, names, tolerance):
    """The first difference of calls, arguments, order or ending; None when none."""
    left = _compared_calls(reference, names)
    right = _compared_calls(other, names)
    horizon = min(reference.end.t_ms, other.end.t_ms)

    def diverge(index, reason, summary):
        return Divergence(reference.label, other.label, index, reason, left, right, summary)

    for index in range(max(len(left), len(right))):
        a = left[index] if index < len(left) else None
        b = right[index] if index < len(right) else None
        if a is None or b is None:
            present = a or b
            if present.t_ms >= horizon - tolerance.drift(horizon):
                break                  # the other run's time was up before this call
            missing = reference.label if a is None else other.label
            return diverge(index, "missing",
                           f"call {index + 1}: {present.label()} at {present.t_ms:.1f} ms "
                           f"is missing from {missing}")
        if (a.name, a.args) != (b.name, b.args):
            reason = "fault" if FAULT in (a.name, b.name) else "call"
            return diverge(index, reason, f"call {index + 1}: {a.label()} vs {b.label()}")
    if reference.end.name != other.end.name:
        index = min(len(left), len(right))
        return diverge(index, "ended",
                       f"{reference.label} ended by {reference.end.name} at "
                       f"{reference.end.t_ms:.1f} ms, {other.label} by {other.end.name} at "
                       f"{other.end.t_ms:.1f} ms")
    return None


def _printed(sim_run, since_ms, until_ms) -> int:
    """Lines the run printed from since_ms up to until_ms."""
    return sum(1 for e in sim_run.events
               if e.source == "out" and since_ms <= e.t_ms <= until_ms)


def _likely_cause(runs, calls, index) -> str:
    """Why one run took longer to reach calls[.][index]: what it printed on the
    way, or else its computation."""
    slow = 0 if calls[0][index].t_ms >= calls[1][index].t_ms else 1
    since = [c[index - 1].t_ms if index > 0 else 0.0 for c in calls]
    printed = [_printed(r, s, c[index].t_ms) for r, s, c in zip(runs, since, calls)]
    if printed[slow]:
        return (f"serial output: {runs[slow].label} printed {printed[slow]} lines "
                f"before the call")
    return f"computation: {runs[slow].label} spent the time between the calls"


def _compare_times(reference, other, names, tolerance):
    """TimingDifference at the first call whose time is beyond the tolerance, or
    Agreement."""
    left = _compared_calls(reference, names)
    right = _compared_calls(other, names)
    largest = 0.0
    for index in range(min(len(left), len(right))):
        a, b = left[index], right[index]
        problem = None
        if index > 0:
            step_a = a.t_ms - left[index - 1].t_ms
            step_b = b.t_ms - right[index - 1].t_ms
            allowed = tolerance.step(max(step_a, step_b))
            if abs(step_a - step_b) > allowed:
                problem = (abs(step_a - step_b), allowed,
                           f"call {index + 1}: {a.label()} comes {step_a:.1f} ms vs "
                           f"{step_b:.1f} ms after {left[index - 1].label()} "
                           f"(tolerance {allowed:.1f} ms)")
        gap = abs(a.t_ms - b.t_ms)
        allowed = tolerance.drift(max(a.t_ms, b.t_ms))
        if problem is None and gap > allowed:
            problem = (gap, allowed, f"call {index + 1}: {a.label()} at {a.t_ms:.1f} ms vs "
                                     f"{b.t_ms:.1f} ms, {gap:.1f} ms apart "
                                     f"(tolerance {allowed:.1f} ms)")
        if problem is not None:
            size, allowed, summary = problem
            cause = _likely_cause((reference, other), (left, right), index)
            return TimingDifference(reference.label, other.label, index, "time", left, right,
                                    f"{summary}; the values agree", size, allowed, cause)
        largest = max(largest, gap)
    calls = min(len(left), len(right))
    faulted = bool(calls) and left[calls - 1].name == FAULT
    return Agreement(reference.label, other.label, calls - faulted, largest, faulted)


def compare_runs(runs: Iterable[SimRun], tolerance: Tolerance = DEFAULT_TOLERANCE
                 ) -> list[Comparison]:
    """[Divergence | ExpectedDivergence | Agreement]: within each script of the file,
    every run after the first compared with the first (different scripts are different
    behaviours)."""
    by_script: dict[str, list[SimRun]] = {}
    for sim_run in runs:
        by_script.setdefault(sim_run.output.script, []).append(sim_run)
    outcomes = []
    for group in by_script.values():
        names = compared_metamethods(group)
        outcomes += [compare_pair(group[0], other, names, tolerance) for other in group[1:]]
    return outcomes
