"""`colc sim` through the installed colc: the four commands of the issue, the trace
file, the picture, --compare passing and failing, and every bad input answered with
a message and exit status 1 (2 for wrong usage), never a traceback."""

from __future__ import annotations

import re

import pytest
from colc_testing import ROOT, run_colc
from sim_testing import SCENARIOS, SIM_FIXTURES

from commonlang.platform.trace import parse_line

MYSCRIPT = ROOT / "examples" / "MyScript.commonlang"
WHISKER = SCENARIOS / "whisker.toml"


def assert_clean(done):
    assert "Traceback" not in done.stderr + done.stdout


def test_shieldbot_with_a_duration():
    done = run_colc("sim", MYSCRIPT, "--target", "ShieldBot1", "--scenario", WHISKER,
                    "--duration", "2s")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("colc sim: ShieldBot1 (ArduinoShieldBot): 2.000 s simulated in ")
    events = [parse_line(line.strip()) for line in lines[1:]]
    assert [(e.source, e.name) for e in events][:3] == [("meta", "ReadSensors"),
                                                      ("meta", "Touching"),
                                                      ("meta", "MoveForward")]
    labels = [f"{e.source} {e.name} {e.detail}" for e in events]
    assert "input left_whisker true (pin 7 LOW=true)" in labels
    assert labels.index("meta MoveBackward 500") < labels.index("meta TurnLeft 90")
    assert events[-1].source == "end" and events[-1].t_ms == pytest.approx(2000, abs=0.01)


def test_ev3_trace_file(tmp_path):
    trace = tmp_path / "out.trace"
    done = run_colc("sim", MYSCRIPT, "--target", "EV3_1", "--scenario", WHISKER,
                    "--trace", trace, "-q")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1] == f"colc sim: wrote {trace}"
    text = trace.read_text().splitlines()
    assert text[0].startswith("# EV3_1 (LegoMindstormsEV3): LegoMindstormsEV3/MyScriptEV3_1.py")
    events = [parse_line(line) for line in text[1:]]
    assert [e.t_ms for e in events] == sorted(e.t_ms for e in events)
    sources = {e.source for e in events}
    assert {"meta", "motor", "wheel", "input", "end"} <= sources
    moves = [e for e in events if e.source == "meta" and e.name == "MoveBackward"]
    assert moves and moves[0].detail == "500"
    after = [e for e in events if e.source == "motor" and e.t_ms >= moves[0].t_ms][:4]
    assert [(e.name, e.detail) for e in after] == [("outA", "speed_sp=-525"),
                                                  ("outB", "speed_sp=-525"),
                                                  ("outA", "command=run-forever"),
                                                  ("outB", "command=run-forever")]


def test_compare_every_target():
    done = run_colc("sim", MYSCRIPT, "--compare", "--scenario", WHISKER)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "EV3_1 (LegoMindstormsEV3) and ShieldBot1 (ArduinoShieldBot) agree: 121 " \
           "metamethod calls" in done.stdout


def test_compare_finds_the_robots_that_break_the_promise():
    done = run_colc("sim", SIM_FIXTURES / "Divergent.commonlang", "--compare", "--scenario",
                    WHISKER)
    assert done.returncode == 1
    assert_clean(done)
    out = done.stdout
    # the extra call: MoveBackward of ExtraCallShieldBot ends with a TurnLeft(45)
    assert "EV3_1 (LegoMindstormsEV3) and ExtraCallBot (ExtraCallShieldBot) differ at call 19: " \
           "TurnLeft 90 vs TurnLeft 45" in out
    extra = out[out.index("+++ ExtraCallBot"):].splitlines()
    assert [line.split()[:3] for line in extra[5:7]] == [["-", "#19", "TurnLeft"],
                                                         ["+", "#19", "TurnLeft"]]
    assert extra[5].split()[3] == "90" and extra[6].split()[3] == "45"
    # the half turn: the call after TurnLeft(90) comes 315 ms early -- a timing
    # difference, reported as one (the calls and their values agree)
    half = re.search(r"EV3_1 \(LegoMindstormsEV3\) and HalfTurnBot \(HalfTurnEV3\) make the "
                     r"same calls with the same values, but their timing differs by [\d.]+ ms "
                     r"\(allowed [\d.]+ ms\) at call 20: ReadSensors comes ([\d.]+) ms vs "
                     r"([\d.]+) ms after TurnLeft 90", out)
    assert half, out
    assert float(half.group(1)) == pytest.approx(630, abs=2)      # 90 * 7 ms, within §8
    assert float(half.group(2)) == pytest.approx(315, abs=2)


def test_plot(tmp_path):
    pytest.importorskip("matplotlib", reason="the sim extra: pip install '.[sim]'")
    picture = tmp_path / "path.png"
    done = run_colc("sim", MYSCRIPT, "--target", "ShieldBot1", "--scenario", WHISKER,
                    "--duration", "2s", "--plot", picture, "-q")
    assert done.returncode == 0, done.stderr
    data = picture.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_plot_without_matplotlib(tmp_path):
    blocker = tmp_path / "no-matplotlib" / "matplotlib"
    blocker.mkdir(parents=True)
    (blocker / "__init__.py").write_text("raise ImportError('matplotlib is blocked here')\n")
    done = run_colc("sim", MYSCRIPT, "--scenario", WHISKER, "--plot", tmp_path / "p.png",
                    env={"PYTHONPATH": str(blocker.parent)})
    assert done.returncode == 1
    assert_clean(done)
    assert "error[E0711]: --plot needs matplotlib, which is not installed" in done.stderr
    assert "pip install 'colc[sim]'" in done.stderr
    assert not (tmp_path / "p.png").exists()


def test_unknown_target():
    done = run_colc("sim", MYSCRIPT, "--target", "ShieldBot9", "--scenario", WHISKER)
    assert done.returncode == 1
    assert_clean(done)
    assert "error[E0502]: no target pair names 'ShieldBot9' (targets: EV3_1, ShieldBot1)" \
        in done.stderr


def test_scenario_naming_an_input_the_robot_lacks(tmp_path):
    scenario = tmp_path / "sonar.toml"
    scenario.write_text("[inputs]\nbumper = false\ndistance_cm = [[0, 100], [500, 10]]\n")
    done = run_colc("sim", MYSCRIPT, "--target", "ShieldBot1", "--scenario", scenario)
    assert done.returncode == 1
    assert_clean(done)
    assert f"{scenario}:3: error[E0704]: [inputs] sets 'distance_cm', which is not an input of " \
           f"ShieldBot1 (robot kind ArduinoShieldBot)" in done.stderr
    assert "= note: inputs of ArduinoShieldBot: left_whisker, right_whisker" in done.stderr
    assert run_colc("sim", MYSCRIPT, "--target", "EV3_1", "--scenario", scenario,
                    "--duration", "1s", "-q").returncode == 0


def test_malformed_scenario(tmp_path):
    scenario = tmp_path / "bad.toml"
    scenario.write_text('duration = "1s"\n[inputs]\nbumper = [[0, false], [450 true]]\n')
    done = run_colc("sim", MYSCRIPT, "--scenario", scenario)
    assert done.returncode == 1
    assert_clean(done)
    assert f"{scenario}:3:28: error[E0701]: malformed scenario (TOML): Unclosed array" \
        in done.stderr
    assert "    3 | bumper = [[0, false], [450 true]]" in done.stderr


def test_missing_simavr(tmp_path):
    done = run_colc("sim", MYSCRIPT, "--target", "ShieldBot1", "--scenario", WHISKER,
                    env={"COLC_SIMAVR_PREFIX": str(tmp_path)})
    assert done.returncode == 1
    assert_clean(done)
    assert "error[E0803]: simavr's headers are not installed" in done.stderr
    assert "install the Debian packages libsimavr-dev, simavr" in done.stderr


@pytest.mark.parametrize("args, message", [
    (["--compare", "--target", "EV3_1"], "--compare runs every target of the script"),
    (["--duration", "soon"], "--duration: 'soon' is not a time"),
    (["--duration", "0"], "--duration: a duration must be longer than 0 ms"),
])
def test_wrong_usage(args, message):
    done = run_colc("sim", MYSCRIPT, *args)
    assert done.returncode == 2
    assert_clean(done)
    assert f"colc: error: {message}" in done.stderr
