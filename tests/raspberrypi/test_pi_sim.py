"""`colc sim` on the Raspberry Pi: the real generated program on the real gpiozero's
mock pins (sim_runner.py), and `--compare` against the EV3 and the Shield-Bot on the
shipped examples, each given a Pi target pair in a copy."""

from __future__ import annotations

import re

import pytest
from colc_testing import ROOT, run_colc
from pi_testing import PLUGIN

EXAMPLES = ROOT / "examples"
SCENARIOS = EXAMPLES / "scenarios"
PI_PAIR = "(RaspberryPi, ExampleRaspberryPiRobot)"


def with_the_pi(example, folder):
    """A copy of an example whose script targets the Pi too."""
    text = (EXAMPLES / f"{example}.commonlang").read_text()
    text, count = re.subn(r"(script \w+ targets [^{]*?)\s*\{", rf"\1, {PI_PAIR} {{", text,
                          count=1)
    assert count == 1
    path = folder / f"{example}.commonlang"
    path.write_text(text)
    return path


@pytest.mark.parametrize("example, scenario", [("Patrol", "obstacle"),
                                               ("BumpCounter", "bumps")])
def test_compare_agrees_with_the_ev3_and_the_shieldbot(pi_env, tmp_path, example, scenario):
    script = with_the_pi(example, tmp_path)
    done = run_colc("sim", script, "--compare", "--scenario", SCENARIOS / f"{scenario}.toml",
                    env=pi_env, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    agree = [line for line in done.stdout.splitlines() if " agree: " in line]
    assert len(agree) == 2, done.stdout
    assert any("ExampleRaspberryPiRobot (RaspberryPi) agree" in line for line in agree)


def test_a_run_shows_the_scenario_reaching_the_pins(pi_env, tmp_path):
    script = with_the_pi("Patrol", tmp_path)
    trace = tmp_path / "pi.trace"
    done = run_colc("sim", script, "--target", "ExampleRaspberryPiRobot", "--scenario",
                    SCENARIOS / "obstacle.toml", "--trace", trace, env=pi_env)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("colc sim: ExampleRaspberryPiRobot (RaspberryPi): 6.000 s "
                               "simulated")
    assert "  900.000 ms input distance_cm 10 (echo pin 18 (trigger 17))" in lines
    assert "  4000.000 ms input bumper true (pin 27 LOW=true)" in lines
    # the obstacle is seen at the first look after 0.9 s: the patrol backs away
    seen = next(i for i, line in enumerate(lines) if line.endswith("meta Seeing")
                and float(line.split()[0]) > 900)
    assert lines[seen + 1].endswith("meta MoveBackward 400")
    events = trace.read_text().splitlines()
    # the enable pins carry the duty cycle; the drive model turns it into wheel speed
    assert any(re.fullmatch(r"\S+ pin GPIO12 0\.5", e) for e in events)
    assert any(re.fullmatch(r"\S+ wheel left 149\.7mm/s", e) for e in events)
    assert any(re.fullmatch(r"\S+ wheel right -149\.7mm/s", e) for e in events)


DISTANCE = """\
script Ranging targets (LegoMindstormsEV3, EV3_1), (RaspberryPi, ExampleRaspberryPiRobot) {
    void loop() {
        ReadSensors();
        Log("distance " + Distance());
        Delay(100);
    }
}
metamethodscollection {
    meta void ReadSensors();
    meta int Distance();
    meta void Log(string text);
    meta void Delay(int time);
}
"""
RANGES = """\
duration = "1s"
[inputs]
distance_cm = [[0, 255], ["250ms", 42], ["550ms", 7], ["850ms", 180]]
"""


def test_the_echo_reads_the_scenarios_distance_as_the_ev3_does(pi_env, tmp_path):
    (tmp_path / "Ranging.commonlang").write_text(DISTANCE)
    (tmp_path / "ranges.toml").write_text(RANGES)
    done = run_colc("sim", tmp_path / "Ranging.commonlang", "--compare", "--scenario",
                    tmp_path / "ranges.toml", env=pi_env)
    assert done.returncode == 0, done.stdout + done.stderr
    pi = [line.split(" ", 3)[-1] for line in done.stdout.splitlines()
          if " meta Log " in line]
    assert pi == []          # --compare prints the summary only
    done = run_colc("sim", tmp_path / "Ranging.commonlang", "--target",
                    "ExampleRaspberryPiRobot", "--scenario", tmp_path / "ranges.toml",
                    env=pi_env)
    logged = [line.split("meta Log ", 1)[1] for line in done.stdout.splitlines()
              if "meta Log " in line]
    # a look every 100 ms: at 0-200, 300-500, 600-800 and 900 ms
    assert logged == ['"distance 255"'] * 3 + ['"distance 42"'] * 3 + \
        ['"distance 7"'] * 3 + ['"distance 180"']


def test_a_sensor_that_never_echoes_is_said(pi_env, tmp_path):
    # robot files next to the script win over the library's: the program listens on
    # GPIO5 while the simulated sensor answers on GPIO18, as a wrongly wired robot would
    (tmp_path / "Ranging.commonlang").write_text(DISTANCE.replace(
        "(LegoMindstormsEV3, EV3_1), ", ""))
    robots = PLUGIN / "colc_raspberrypi" / "robots"
    config = (robots / "ExampleRaspberryPiRobot.xml").read_text()
    (tmp_path / "ExampleRaspberryPiRobot.xml").write_text(config.replace(
        '<assign name="ULTRASONIC_ECHO_PIN">18</assign>',
        '<assign name="ULTRASONIC_ECHO_PIN">5</assign>'))
    kind = (robots / "RaspberryPi.xml").read_text()
    (tmp_path / "RaspberryPi.xml").write_text(kind.replace('echo="ULTRASONIC_ECHO_PIN"',
                                                           'echo="18"'))
    done = run_colc("sim", tmp_path / "Ranging.commonlang", "--duration", "500ms",
                    env=pi_env)
    assert done.returncode == 0, done.stderr
    said = [line for line in done.stdout.splitlines() if " out stderr " in line]
    assert [line.split(" out stderr ", 1)[1] for line in said] == [
        '"colc: no echo from the ultrasonic sensor (trigger GPIO17, echo GPIO5): check '
        'its wiring and its 5 V supply"']
    assert '"distance 255"' in done.stdout


TIMING = """\
script Timing targets (RaspberryPi, ExampleRaspberryPiRobot) {
    void setup() {
        MoveForward(300);
        TurnLeft(90);
        MoveBackward(120);
        Delay(200);
    }
    void loop() { Idle(1000); }
}
metamethodscollection {
    meta void MoveForward(int time);
    meta void MoveBackward(int time);
    meta void TurnLeft(int degrees);
    meta void Delay(int time);
    meta void Idle(int time);
}
"""


def test_durations_last_their_time_within_2_ms(pi_env, tmp_path):
    (tmp_path / "Timing.commonlang").write_text(TIMING)
    trace = tmp_path / "timing.trace"
    done = run_colc("sim", tmp_path / "Timing.commonlang", "--duration", "2s", "--trace",
                    trace, env=pi_env)
    assert done.returncode == 0, done.stderr
    events = [(line.split(" ", 3) + [""])[:4] for line in trace.read_text().splitlines()[1:]]
    calls = [(float(t), name) for t, source, name, _ in events if source == "meta"]
    # docs/language.md#time: each lasts its time (a pivot 7 ms a degree) from its start
    steps = [later - earlier for (earlier, _), (later, _) in zip(calls, calls[1:])]
    for step, expected in zip(steps, (300, 630, 120, 200)):
        assert abs(step - expected) <= 2.0, (calls, steps)
    # the left wheel turns while each drive lasts, forward, backward, backward
    left = [(float(t), float(detail[:-4])) for t, source, name, detail in events
            if source == "wheel" and name == "left"]
    runs = [(start, end, speed) for (start, speed), (end, _) in zip(left, left[1:]) if speed]
    assert [(round(end - start), speed) for start, end, speed in runs] == [
        (300, 149.7), (630, -149.7), (120, -149.7)]
    assert abs(runs[0][0] - calls[0][0]) <= 0.1


def test_a_pi_coordinator_commands_the_fleet(pi_env, tmp_path):
    # the Pi takes part in a fleet through its simulator's lockstep (docs/fleet-sim.md):
    # here it is a second coordinator, its bumper pressed, and its "go" reaches both
    # followers through the virtual broker
    script = with_the_pi("Messages", tmp_path)
    scenario = tmp_path / "press.toml"
    scenario.write_text('duration = "4s"\n[inputs."Coordinator/ExampleRaspberryPiRobot"]\n'
                        'bumper = [[0, false], ["2.5s", true], ["2.7s", false]]\n')
    done = run_colc("sim", script, "--fleet", "--scenario", scenario, "-q", "--trace",
                    tmp_path / "fleet.trace", env=pi_env, timeout=180)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    pi = "Coordinator/ExampleRaspberryPiRobot"
    assert f"colc sim: {pi} (RaspberryPi): " in done.stdout
    trace = (tmp_path / "fleet.trace").read_text().splitlines()
    sent = [line for line in trace if f" {pi} send fleet/follower \"go\"" in line]
    assert sent and float(sent[0].split()[0]) > 2500
    for follower in ("Follower/ShieldBot1", "Follower/EV3_1"):
        assert any(line.endswith(f'{follower} receive fleet/follower "go" from {pi}')
                   for line in trace)
    # the EV3 coordinator, never pressed, says no "go" (it hears the answers too, and
    # sends its own "TurnRight" for each)
    assert not [line for line in trace if ' Coordinator/EV3_1 send fleet/follower "go"' in line]
    assert any(line.endswith('Coordinator/EV3_1 send fleet/follower "TurnRight"')
               for line in trace)