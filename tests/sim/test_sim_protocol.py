"""The Shield-Bot's lines to `colc bridge` (docs/mqtt.md) are `mqtt` events of their
own in `colc sim`: not program output, not printed unless --show-protocol."""

from __future__ import annotations

import re

from colc_testing import ROOT, run_colc

from commonlang.platform.trace import parse_line

MESSAGES = ROOT / "examples" / "Messages.commonlang"
POLL = re.compile(r'^  \d+\.\d{3} ms mqtt poll "0 0 1"$', re.MULTILINE)


def test_protocol_lines_are_mqtt_events_shown_only_when_asked(tmp_path):
    trace = tmp_path / "follower.trace"
    hidden = run_colc("sim", MESSAGES, "--target", "ShieldBot1", "--duration", "3.5s",
                      "--trace", trace, timeout=300)
    assert hidden.returncode == 0, hidden.stderr
    assert " mqtt " not in hidden.stdout and "@mqtt" not in hidden.stdout
    assert " meta StartConnection" in hidden.stdout
    events = [parse_line(line) for line in trace.read_text().splitlines()
              if not line.startswith("#")]
    polls = [e for e in events if e.source == "mqtt"]
    # the simulator's bridge answers "down" (no broker): the board polls every
    # MQTT_POLL_MS (20 ms for ShieldBot1) while a bridge answers, so that its `up`
    # would reach the board within a poll (docs/runtime.md)
    assert polls and {e.name for e in polls} == {"poll"}
    assert {e.detail for e in polls} == {'"0 0 1"'}   # no epoch yet, nothing taken, a topic
    # (each time is when the line ended on the wire; the board counts whole
    # milliseconds of millis(), so one gap may be a millisecond short)
    gaps = [b.t_ms - a.t_ms for a, b in zip(polls, polls[1:])]
    assert len(gaps) > 50 and all(19 <= gap < 25 for gap in gaps), gaps[:10]
    assert 20 <= sum(gaps) / len(gaps) < 21
    assert not any("@mqtt" in e.detail for e in events if e.source == "out")

    shown = run_colc("sim", MESSAGES, "--target", "ShieldBot1", "--duration", "3.5s",
                     "--show-protocol", timeout=300)
    assert shown.returncode == 0, shown.stderr
    assert len(POLL.findall(shown.stdout)) == len(polls)
