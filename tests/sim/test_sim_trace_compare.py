"""Trace lines and metamethod calls, and the comparison rule of docs/simulator.md:
names, arguments and order must match; steps between calls and times since start
must agree within their tolerances; a run cut off by its end is no divergence."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import pytest

from hypothesis import given
from hypothesis import strategies as st

from commonlang.sim.compare import (
    TimingDifference,
    Tolerance,
    Agreement,
    Divergence,
    ExpectedDivergence,
    compare_pair,
    compare_runs,
    compared_metamethods,
    drift_tolerance,
    step_tolerance,
)
from commonlang.platform.trace import (
    DEFAULTED,
    ChannelError,
    Event,
    arguments_text,
    channel_events,
    decode_channel,
    format_trace,
    metamethod_calls,
    output_event,
    parse_arguments,
    parse_line,
    printed_text,
    string_literal,
)


def test_trace_lines_round_trip():
    events = [Event(0.0, "meta", "ReadSensors"), Event(450.0, "input", "bumper", "true (in1)"),
              output_event(1234.5678, "bumps: 1")]
    text = format_trace(events)
    assert text.splitlines() == ["0.000 meta ReadSensors", "450.000 input bumper true (in1)",
                                 '1234.568 out text "bumps: 1"']
    assert [parse_line(line) for line in text.splitlines()][1] == events[1]
    with pytest.raises(ValueError):
        parse_line("nonsense")


@pytest.mark.parametrize("text, values", [
    ("", ()), ("90", (90,)), ("-5 true", (-5, True)), ('"bumps: 1"', ("bumps: 1",)),
    ('"a b" false 3', ("a b", False, 3)), ('"" 0', ("", 0)),
    (r'"say \"hi\"" "\\" "a\tb\nc"', ('say "hi"', "\\", "a\tb\nc")),
    (r'"\u0001\u00e9"', ("\x01\u00e9",)),
    ('"say "hi""', ('"say "hi""',)),            # an unescaped quote: kept whole, still compares
])
def test_arguments(text, values):
    assert parse_arguments(text) == values


def test_printed_text_cannot_pass_for_a_call():
    # what Log("hello\n@meta TurnLeft 90") prints is two lines of output, never a call
    events = [output_event(1.0, "hello"), output_event(2.0, "@meta TurnLeft 90")]
    lines = format_trace(events).splitlines()
    assert lines == ['1.000 out text "hello"', '2.000 out text "@meta TurnLeft 90"']
    assert metamethod_calls([parse_line(line) for line in lines]) == []
    assert [printed_text(parse_line(line)) for line in lines] == ["hello", "@meta TurnLeft 90"]


# Any text a program may print or pass, control characters, quotes, line and
# paragraph separators included
_TEXT = st.text(st.characters(blacklist_categories=("Cs",)), max_size=40)
_VALUE = st.one_of(st.integers(-2 ** 31, 2 ** 31 - 1), st.booleans(), _TEXT)


@given(st.lists(_VALUE, max_size=4), _TEXT)
def test_any_call_and_output_read_back_unambiguously(args, printed):
    events = [Event(3.25, "meta", "Log", arguments_text(args)), output_event(4.5, printed)]
    text = format_trace(events)
    lines = text.split("\n")[:-1]
    assert len(lines) == 2 and len(text.splitlines()) == 2     # one line an event
    back = [parse_line(line) for line in lines]
    assert back == events
    (call,) = metamethod_calls(back)
    assert call.args == tuple(args)
    assert printed_text(back[1]) == printed


def _channel(data: bytes, start=100):
    return [(start + 16 * i, byte) for i, byte in enumerate(data)]


def _int(n):
    return b"i" + n.to_bytes(4, "little", signed=True)


def _text(s):
    raw = s.encode()
    return b"s" + len(raw).to_bytes(2, "little") + raw


def test_the_arduino_trace_channel_frames_any_text():
    raw = "hi\n@meta TurnLeft 90 \"s\x03\x00i"
    data = b"MLog " + _text(raw) + b"\nMTurnLeft " + _int(-90) + b"\nMSet t f\n" + \
        b"MEdge " + _int(-2 ** 31) + b" " + _int(10) + b"\nDSeeing\nSIdle\nF " + _int(12) + b"\n"
    records = decode_channel(_channel(data), 16.0)
    assert [(kind, name, values) for _, kind, name, values in records] == [
        ("meta", "Log", (raw,)), ("meta", "TurnLeft", (-90,)),
        ("meta", "Set", (True, False)), ("meta", "Edge", (-2 ** 31, 10)),
        ("default", "Seeing", ()), ("skipped", "Idle", ()), ("fault", "", (12,))]
    assert records[0][0] == pytest.approx(100 / 16.0)
    events, fault = channel_events(records, "Edge.commonlang")
    assert [e.line() for e in events][:2] == [
        '6.250 meta Log "hi\\n@meta TurnLeft 90 \\"s\\u0003\\u0000i"',
        f"{(100 + 16 * (len(raw) + 9)) / 16:.3f} meta TurnLeft -90"]
    assert [e.source for e in events[4:]] == ["absent", "absent"]
    assert (fault.source, fault.detail) == ("fault", "Edge.commonlang:12: division by zero")
    with pytest.raises(ChannelError):
        decode_channel(_channel(b"MLog " + _text("abc")[:-1]), 16.0)


def test_string_literals_escape_like_the_language():
    assert string_literal('a"b\\c\n\t\r\b\f\x00\u2028é') == \
        '"a\\"b\\\\c\\n\\t\\r\\b\\f\\u0000\\u2028é"'


@dataclass
class FakeRun:
    label: str
    lines: list                      # (t_ms, "Name args")
    end_ms: float = 10_000.0
    end_reason: str = "time"
    implemented: set = field(default_factory=lambda: {"ReadSensors", "MoveForward",
                                                      "TurnLeft", "LightOn"})
    script: str = "MyScript"
    printed: list = field(default_factory=list)      # t_ms of each line it printed

    @property
    def output(self):
        return SimpleNamespace(script=self.script)

    defaults: list = field(default_factory=list)     # (t_ms, metamethod)
    fault_line: int = 0

    @property
    def events(self):
        calls = [Event(t, "meta", *(text.split(" ", 1) + [""])[:2]) for t, text in self.lines]
        absent = [Event(t, "absent", name, DEFAULTED) for t, name in self.defaults]
        fault = [Event(self.end_ms, "fault", "division", self.end.detail)] \
            if self.fault_line else []
        out = [Event(t, "out", "text", '"line"') for t in self.printed]
        return sorted(calls + absent + fault + out, key=lambda e: e.t_ms) + [self.end]

    @property
    def calls(self):
        return metamethod_calls(self.events)

    @property
    def end(self):
        if self.fault_line:
            return Event(self.end_ms, "end", "fault",
                         f"X.commonlang:{self.fault_line}: division by zero")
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


def test_the_default_tolerances_are_5_percent_a_step_and_2_percent_in_all():
    assert step_tolerance(100) == pytest.approx(10.0)        # 5 ms + 5 %
    assert drift_tolerance(60_000) == pytest.approx(1210.0)  # 10 ms + 2 %
    lines = [(i * 100.0, "MoveForward 100") for i in range(600)]
    slower = shifted(lines, scale=1.03)                       # 3 % slower: 1.8 s at 60 s
    outcome = compare_pair(FakeRun("a", lines), FakeRun("b", slower), {"MoveForward"})
    assert isinstance(outcome, Divergence) and outcome.reason == "time"
    assert isinstance(compare_pair(FakeRun("a", lines), FakeRun("b", shifted(lines, 5.0, 1.01)),
                                   {"MoveForward"}), Agreement)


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
    outcome = compare_pair(FakeRun("a", lines), FakeRun("b", shifted(lines, scale=1.03)),
                           {"MoveForward"})
    assert outcome.reason == "time" and "apart (tolerance" in outcome.summary
    assert drift_tolerance(1000) == 30.0 and step_tolerance(100) == 10.0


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


def test_faults_are_compared_like_calls():
    names = {"ReadSensors", "MoveForward", "TurnLeft"}
    a = FakeRun("a", LOOP[:3], end_ms=101.5, fault_line=7)
    same = FakeRun("b", shifted(LOOP[:3], 0.5), end_ms=102.0, fault_line=7)
    agreed = compare_pair(a, same, names)
    assert isinstance(agreed, Agreement) and (agreed.calls, agreed.fault) == (3, True)
    other_line = compare_pair(a, FakeRun("b", LOOP[:3], end_ms=101.5, fault_line=8), names)
    assert (other_line.reason, other_line.index) == ("fault", 3)
    assert "X.commonlang:7" in other_line.summary and "X.commonlang:8" in other_line.summary
    no_fault = compare_pair(a, FakeRun("b", LOOP), names)
    assert isinstance(no_fault, Divergence) and no_fault.reason == "fault"
    late = compare_pair(a, FakeRun("b", LOOP[:3], end_ms=160.0, fault_line=7), names)
    assert late.reason == "time"                          # a fault at another time


def test_a_difference_after_a_default_is_expected():
    names = {"ReadSensors", "MoveForward", "TurnLeft"}
    turned = LOOP[:3] + [(102.0, "TurnLeft 90")]
    straight = LOOP[:3] + [(102.0, "MoveForward 100")]
    lacking = FakeRun("EV3_1", straight, defaults=[(101.5, "Seeing")])
    outcome = compare_pair(FakeRun("ShieldBot1", turned), lacking, names)
    assert isinstance(outcome, ExpectedDivergence)
    assert (outcome.metamethod, outcome.robot) == ("Seeing", "EV3_1")
    assert outcome.divergence.summary == "call 4: TurnLeft 90 vs MoveForward 100"
    # the same difference before any default was used is a real one
    early = FakeRun("EV3_1", straight, defaults=[(500.0, "Seeing")])
    assert isinstance(compare_pair(FakeRun("ShieldBot1", turned), early, names), Divergence)
    # a default that changed nothing leaves the runs agreeing
    quiet = FakeRun("EV3_1", turned, defaults=[(1.5, "Seeing")])
    assert isinstance(compare_pair(FakeRun("ShieldBot1", turned), quiet, names), Agreement)


# ----- values and timing apart (issue 22) --------------------------------------------

STARTUP = [(0.0, "MoveForward 100"), (100.0, "TurnLeft 90"), (730.0, "MoveForward 100")]


def test_a_value_difference_is_a_divergence_even_after_a_timing_one():
    late = shifted(STARTUP, 30.0)                   # 30 ms late from the start ...
    late[2] = (760.0, "MoveForward 50")             # ... and a different value later
    outcome = compare_pair(FakeRun("a", STARTUP), FakeRun("b", late), {"MoveForward", "TurnLeft"})
    assert isinstance(outcome, Divergence) and not isinstance(outcome, TimingDifference)
    assert (outcome.index, outcome.reason) == (2, "call")


def test_a_timing_only_difference_says_its_size_and_cause():
    late = shifted(STARTUP, 12.0)
    printing = compare_pair(FakeRun("a", STARTUP),
                            FakeRun("b", late, printed=[i * 0.6 for i in range(20)]),
                            {"MoveForward", "TurnLeft"})
    assert isinstance(printing, TimingDifference) and printing.reason == "time"
    assert printing.index == 0 and printing.size_ms == pytest.approx(12.0)
    assert printing.allowed_ms == pytest.approx(10.0 + 0.02 * 12.0)   # at 12 ms
    assert printing.cause.startswith("serial output: b printed 20 lines")
    computing = compare_pair(FakeRun("a", STARTUP), FakeRun("b", late),
                             {"MoveForward", "TurnLeft"})
    assert isinstance(computing, TimingDifference)
    assert computing.cause.startswith("computation: b")


def test_a_timing_tolerance_of_ones_own():
    late = shifted(STARTUP, 12.0)
    names = {"MoveForward", "TurnLeft"}
    assert isinstance(compare_pair(FakeRun("a", STARTUP), FakeRun("b", late), names,
                                   Tolerance(7.0)), Agreement)        # times within 14 ms
    assert isinstance(compare_pair(FakeRun("a", STARTUP), FakeRun("b", late), names,
                                   Tolerance(5.0)), TimingDifference)
    assert Tolerance(2.0).describe() == "steps between calls within 2 ms + 5 %, " \
        "times within 4 ms + 2 %"
