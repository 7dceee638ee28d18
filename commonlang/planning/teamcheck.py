"""The model check of a team's split at compile time: each goal's team plan as a
Promela model (promela.py, the protocol the generated programs run) checked by
SPIN (spin.py). A refuted split is an error at its `achieve`, with SPIN's
counterexample as a message sequence in the notes; without spin installed the
split is built unchecked, with one warning that says so.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.planning import promela, spin
from commonlang.resources import cache_root

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.frontend import syntax as s
    from commonlang.planning.team import TeamPlan

MAX_LOSS = 2                    # messages the liveness check lets the network lose
MAX_FAILURES = 1                # steps that can fail (a GoTo that bumps) and do
PROTOCOL = "current"          # promela.PROTOCOLS; "answer-once" only in tests
TRACE_LINES = 40                # the counterexample's lines shown at most
NOTE_INDENT = " " * 16          # its lines under the note's text ("      = note: ")


@dataclass(frozen=True)
class ModelCheck:
    """What `colc plan` reports of one goal's check."""

    checked: bool
    holds: bool
    states: int
    facts: int
    why: str = ""               # why it was not checked
    model: str = ""             # the Promela model (colc plan -o writes it)


def model_check(plan: TeamPlan, goal: int, statement: s.Node, reporter: Reporter, file: str,
                repairable: frozenset[int] = frozenset()) -> ModelCheck:
    """Check goal `goal`'s split; report a refutation (E0650) or a missing checker
    (W0650) at `statement`. `repairable`: the steps their robot may replan on board
    when they fail (teamrepair.py)."""
    model = promela.model(plan, goal, PROTOCOL, MAX_LOSS, MAX_FAILURES, repairable)
    try:
        result = spin.check(model.text, cache_root() / "spin")
    except spin.SpinMissing as missing:
        reporter.warning(f"the team's hand-overs were not model-checked: {missing}",
                         file, statement.line, statement.col, len("achieve"),
                         notes=["install it (Debian: apt-get install spin); see "
                                "docs/language.md#teams"], code="W0650")
        return ModelCheck(False, True, 0, len(model.facts), str(missing), model.text)
    refutation = result.refutation
    if result.incomplete:
        reporter.warning("the team's hand-overs were model-checked only in part: "
                         f"{result.incomplete} after {result.states} states",
                         file, statement.line, statement.col, len("achieve"),
                         notes=["a goal with fewer steps or hand-overs makes a smaller model; "
                                "see docs/language.md#teams"], code="W0651")
    if refutation is not None:
        trace = list(refutation.trace)
        if len(trace) > TRACE_LINES:
            trace = trace[:TRACE_LINES // 2] + ["..."] + trace[-TRACE_LINES // 2:]
        reporter.error("SPIN refutes this goal's team split: "
                       f"{_meaning(refutation)} ({refutation.problem})",
                       file, statement.line, statement.col, len("achieve"),
                       notes=["the counterexample, SPIN's run of the robots' programs:"
                              + "".join(f"\n{NOTE_INDENT}{line}" for line in trace),
                              "see docs/language.md#teams"], code="E0650")
    return ModelCheck(True, refutation is None, result.states, len(model.facts),
                      model=model.text)


def _meaning(refutation) -> str:
    if "assertion" in refutation.problem:
        return "a robot can reach a step whose preconditions do not hold"
    trace = refutation.trace
    if trace and trace[-1] == spin.STOPPED:
        return "the robots can stop for good before the goal is reached (a deadlock)"
    return "the robots can go on for ever without reaching the goal"
