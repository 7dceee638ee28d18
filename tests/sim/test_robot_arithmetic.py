"""Robot-library arithmetic inside the language's semantics (issue 26): the int
expressions of the robots' own code -- a turn's `degrees * TURN_MS_PER_DEGREE` --
wrap around in 32 bits on every robot, as the script's ints do
(docs/language.md#integers-wrap). The Shield-Bot's C++ wraps by itself (-fwrapv);
the Python robots wrap in their `turn_time` helper. A script that turns by angles
whose durations leave 32 bits runs the same on the Shield-Bot (its firmware in
simavr) and the EV3 (python-ev3dev2 on a fake sysfs): `colc sim --compare` agrees
and both traces show the wrapped durations. Before, the EV3 turned for 2.8e9 ms
where the Shield-Bot did not turn at all."""

from __future__ import annotations

from colc_testing import ROOT, run_colc
from test_startup_output import trace_sections

SCRIPT = ROOT / "tests" / "sim" / "fixtures" / "LargeTurns.commonlang"


def test_large_angles_agree_on_the_shieldbot_and_the_ev3(tmp_path):
    scenario = tmp_path / "quiet.toml"
    scenario.write_text('description = "nothing happens"\nduration = "1.5s"\n')
    done = run_colc("sim", SCRIPT, "--compare", "--scenario", scenario,
                    "--trace", tmp_path / "trace.txt", timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "agree" in done.stdout + done.stderr
    sections = trace_sections(tmp_path / "trace.txt")
    assert len(sections) == 2
    for label, events in sections.items():
        calls = [(t, name) for t, source, name, _ in events if source == "meta"]
        names = [name for _, name in calls]
        assert names == ["TurnLeft", "MoveForward", "TurnRight", "MoveForward",
                         "TurnLeft", "MoveForward", "TurnRight"], (label, calls)
        starts = [t for t, _ in calls]
        # the wrapped negative turns take no time, the wrapped 3 ms one 3 ms
        assert starts[1] - starts[0] < 1.0, (label, calls)
        assert starts[3] - starts[2] - 300 < 1.0, (label, calls)
        assert abs(starts[5] - starts[4] - 3.0) < 1.0, (label, calls)
        # and the last turns on past the end of the run (605,032,704 ms)
        assert starts[6] < 1000, (label, calls)
