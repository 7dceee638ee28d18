"""Serial output that does not stall the Shield-Bot (docs/runtime.md): a script
that logs 20 lines at start-up passes `colc sim --compare` with the default
tolerance, its first drive starting within 2 ms on the EV3 and the Shield-Bot
(the firmware in simavr); a flood of output is dropped whole lines at a time,
counted, and said once."""

from __future__ import annotations

import re

from colc_testing import ROOT, run_colc

SCRIPT = ROOT / "tests" / "sim" / "fixtures" / "LogAtStart.commonlang"


def trace_sections(path):
    """label -> [(t_ms, source, name, detail)] of a --trace file."""
    sections, current = {}, None
    for line in path.read_text().splitlines():
        if line.startswith("# "):
            current = sections.setdefault(line[2:].split(":")[0], [])
        elif line.strip() and current is not None:
            t, source, name, *detail = line.split(" ", 3)
            current.append((float(t), source, name, detail[0] if detail else ""))
    return sections


def test_twenty_lines_at_start_up_pass_compare(tmp_path):
    scenario = tmp_path / "quiet.toml"
    scenario.write_text('description = "nothing happens"\nduration = "2s"\n')
    done = run_colc("sim", SCRIPT, "--compare", "--scenario", scenario,
                    "--trace", tmp_path / "trace.txt", timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "agree" in done.stdout + done.stderr
    sections = trace_sections(tmp_path / "trace.txt")
    firsts = {}
    for label, events in sections.items():
        firsts[label] = next(t for t, source, name, _ in events
                             if source == "meta" and name == "MoveForward")
        printed = [detail for _, source, _, detail in events if source == "out"]
        assert len(printed) == 20 and "start-up line 20" in printed[-1], (label, printed)
    assert len(firsts) == 2
    # No serial stall is left (the firmware before the service layer started
    # driving after 12 ms, 87 us a character once the core's 64-byte buffer was
    # full, and went on falling behind). What is left is each robot's computation:
    # the EV3's runner charges 0.1 ms a printed line (python_runner.LINE_COST_MS),
    # 2.0 ms for the 20; the Uno builds each line (in a traced build, as colc sim
    # runs it, an Arduino String: "start-up line " and the number's digits),
    # copies it into its serial ring in one piece and leaves the sending to the
    # UART's interrupt (docs/runtime.md), about 0.18 ms a line with the trace's
    # own bytes: 3.7 ms. So the first drives are 1.7 ms apart, within the 2 ms of
    # docs/language.md#time.
    assert max(firsts.values()) - min(firsts.values()) <= 2.0, firsts


def test_a_flood_of_output_is_dropped_counted_and_said_once(tmp_path):
    script = tmp_path / "Flood.commonlang"
    script.write_text(SCRIPT.read_text().replace("script LogAtStart", "script Flood")
                      .replace("i <= 20", "i <= 200")
                      .replace('"start-up line " + i',
                               '"a long start-up line that fills the ring, number " + i'))
    scenario = tmp_path / "quiet.toml"
    scenario.write_text('description = "nothing happens"\nduration = "3s"\n')
    done = run_colc("sim", script, "--target", "ShieldBot1", "--scenario", scenario,
                    "--trace", tmp_path / "trace.txt", timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    events = next(iter(trace_sections(tmp_path / "trace.txt").values()))
    printed = [detail for _, source, _, detail in events if source == "out"]
    said = [line for line in printed if "serial output too fast" in line]
    assert len(said) == 1, said
    dropped = int(re.search(r"dropped (\d+) bytes", said[0]).group(1))
    kept = [line for line in printed if "fills the ring" in line]
    # every line is whole: kept or dropped, never cut
    assert all(re.search(r"number \d+\"$", line) for line in kept), kept[:3]
    line_bytes = len("a long start-up line that fills the ring, number 100") + 2
    assert 0 < dropped and len(kept) < 200
    assert abs(dropped - (200 - len(kept)) * line_bytes) <= (200 - len(kept)) * 2
