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
    # no broker behind the simulator's bridge: the board polls about once a second
    assert [e.name for e in polls] == ["poll"] * 3
    assert polls[0].detail == '"0 0 1"'               # no epoch yet, nothing taken, a topic
    assert not any("@mqtt" in e.detail for e in events if e.source == "out")

    shown = run_colc("sim", MESSAGES, "--target", "ShieldBot1", "--duration", "3.5s",
                     "--show-protocol", timeout=300)
    assert shown.returncode == 0, shown.stderr
    assert len(POLL.findall(shown.stdout)) == 3
