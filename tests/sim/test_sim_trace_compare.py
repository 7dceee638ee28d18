"""Trace lines and metamethod calls, and the comparison rule of docs/simulator.md:
names, arguments and order must match; steps between calls and times since start
must agree within their tolerances; a run cut off by its end is no divergence."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import pytest

from commonlang.sim.compare import (
    Agreement,
    Divergence,
    compare_pair,
    compare_runs,
    compared_metamethods,
    drift_tolerance,
    step_tolerance,
)
from commonlang.sim.trace import (
    Event,
    format_trace,
    metamethod_calls,
    parse_arguments,
    parse_line,
    program_line_events,
)


def test_trace_lines_round_trip():
    events = [Event(0.0, "meta", "ReadSensors"), Event(450.0, "input", "bumper", "true (in1)"),
              Event(1234.5678, "out", "text", "bumps: 1")]
    text = format_trace(events)
    assert text.splitlines() == ["0.000 meta ReadSensors", "450.000 input bumper true (in1)",
                                 "1234.568 out text bumps: 1"]
    assert [parse_line(line) for line in text.splitlines()][1] == events[1]
    with pytest.raises(ValueError):
        parse_line("nonsense")


@pytest.mark.parametrize("text, values", [
    ("", ()), ("90", (90,)), ("-5 true", (-5, True)), ('"bumps: 1"', ("bumps: 1",)),
    ('"a b" false 3', ("a b", False, 3)), ('"" 0', ("", 0)),
    ('"say "hi""', ('"say "hi""',)),            # an unescaped quote: kept whole, still compares
])
def test_arguments(text, values):
    assert parse_arguments(text) == values


def test_program_lines_are_calls_or_output():
    assert program_line_events(5.0, "@meta TurnLeft 90") == Event(5.0, "meta", "TurnLeft", "90")
    assert program_line_events(6.0, "ready") == Event(6.0, "out", "text", "ready")
    calls = metamethod_calls([Event(1.0, "meta", "Log", '"hi there"'),
                              Event(2.0, "out", "text", "hi there")])
    assert [(c.name, c.args, c.label()) for c in calls] == [("Log", ("hi there",),
                                                              'Log "hi there"')]


@dataclass
class FakeRun:
    label: str
    lines: list                      # (t_ms, "Name args")
    end_ms: float = 10_000.0
    end_reason: str = "time"
    implemented: set = field(default_factory=lambda: {"ReadSensors", "MoveForward",
                                                      "TurnLeft", "LightOn"})
    script: str = "MyScript"

    @property
    def output(self):
        return SimpleNamespace(script=self.script)

    @property
    def calls(self):
        return metamethod_calls([program_line_events(t, "@meta " + text)
                                 for t, text in self.lines])

    @property
    def end(self):
        return Event(self.end_ms, "end", self.end_reason)


LOOP = [(0.0, "ReadSensors"), (1.0, "MoveForward 100"), (101.0, "ReadSensors"),
        (102.0, "TurnLeft 90"), (732.0, "ReadSensors"), (733.0, "MoveForward 100")]


def shifted(lines, by=0.0, scale=1.0):
    return [(t * scale + by, text) for t, text in lines]


def test_the_same_calls_agree():
    outcome = compare_pair(FakeRun("a", LOOP), FakeRun("b", shifted(LOOP, 3.0, 1.02)),
                           {"ReadSensors", "MoveForward", "TurnLeft"})
    assert isinstance(outcome, Agreement)
    assert outcome.calls == 6 and outcome.largest_gap_ms == pytest.approx(3.0 + 733 * 0.02)


def test_a_different_argument_is_the_first_divergence():
    other = list(LOOP)
    other[3] = (102.0, "TurnLeft 45")
    outcome = compare_pair(FakeRun("ShieldBot1", LOOP), FakeRun("EV3_1", other),
                           {"ReadSensors", "MoveForward", "TurnLeft"})
    assert isinstance(outcome, Divergence)
    assert (outcome.index, outcome.reason) == (3, "call")
    assert outcome.summary == "call 4: TurnLeft 90 vs TurnLeft 45"
    diff = outcome.diff().splitlines()
    assert diff[:3] == ["--- ShieldBot1", "+++ EV3_1", "@@ call 4: TurnLeft 90 vs TurnLeft 45 @@"]
    assert diff[3].split()[:2] == ["#1", "ReadSensors"]          # context before
    assert diff[6].split()[:4] == ["-", "#4", "TurnLeft", "90"]
    assert diff[7].split()[:4] == ["+", "#4", "TurnLeft", "45"]


def test_an_extra_call_is_a_divergence():
    other = LOOP[:3] + [(101.5, "ReadSensors")] + LOOP[3:]
    outcome = compare_pair(FakeRun("a", LOOP), FakeRun("b", other),
                           {"ReadSensors", "MoveForward", "TurnLeft"})
    assert outcome.summary == "call 4: TurnLeft 90 vs ReadSensors"


def test_a_call_taking_half_the_time_is_a_step_divergence():
    other = LOOP[:4] + [(417.0, "ReadSensors"), (418.0, "MoveForward 100")]
    outcome = compare_pair(FakeRun("a", LOOP), FakeRun("b", other),
                           {"ReadSensors", "MoveForward", "TurnLeft"})
    assert (outcome.index, outcome.reason) == (4, "time")
    assert outcome.summary.startswith("call 5: ReadSensors comes 630.0 ms vs 315.0 ms after "
                                      "TurnLeft 90")


def test_slow_drift_beyond_the_tolerance():
    lines = [(i * 100.0, "MoveForward 100") for i in range(60)]
    outcome = compare_pair(FakeRun("a", lines), FakeRun("b", shifted(lines, scale=1.3)),
                           {"MoveForward"})
    assert outcome.reason == "time" and "apart (tolerance" in outcome.summary
    assert drift_tolerance(1000) == 300.0 and step_tolerance(100) == 35.0


def test_calls_cut_off_by_the_end_are_no_divergence():
    a = FakeRun("a", LOOP, end_ms=740.0)
    b = FakeRun("b", LOOP[:4], end_ms=740.0)         # its time ran out during TurnLeft
    assert isinstance(compare_pair(a, b, {"ReadSensors", "MoveForward", "TurnLeft"}),
                      Agreement)
    early = FakeRun("c", LOOP[:2], end_ms=10_000.0, end_reason="time")
    outcome = compare_pair(FakeRun("a", LOOP), early, {"ReadSensors", "MoveForward",
                                                       "TurnLeft"})
    assert outcome.reason == "missing"
    assert outcome.summary == "call 3: ReadSensors at 101.0 ms is missing from c"


def test_a_program_that_ends_early():
    outcome = compare_pair(FakeRun("a", LOOP), FakeRun("b", LOOP, end_reason="exit"),
                           {"ReadSensors"})
    assert outcome.reason == "ended"


def test_metamethods_some_kind_lacks_are_not_compared():
    with_light = FakeRun("shield", [(0.0, "LightOn")] + shifted(LOOP, 1.0))
    without = FakeRun("ev3", LOOP, implemented={"ReadSensors", "MoveForward", "TurnLeft"})
    assert compared_metamethods([with_light, without]) == {"ReadSensors", "MoveForward",
                                                           "TurnLeft"}
    (outcome,) = compare_runs([with_light, without])
    assert isinstance(outcome, Agreement)


def test_only_targets_of_one_script_are_compared():
    coordinator = FakeRun("Coordinator/EV3_1", [(0.0, "TurnLeft 90")], script="Coordinator")
    follower_a = FakeRun("Follower/ShieldBot1", LOOP, script="Follower")
    follower_b = FakeRun("Follower/EV3_1", LOOP, script="Follower")
    outcomes = compare_runs([coordinator, follower_a, follower_b])
    assert [(o.reference, o.other) for o in outcomes] == [("Follower/ShieldBot1",
                                                           "Follower/EV3_1")]
