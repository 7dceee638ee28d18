"""The fast micro:bit simulator: the same generated program on CPython over
stand-in `microbit`, `utime`, `machine` and `radio` modules on a virtual clock
(colc_microbit/sim_runner.py, microbit_standin.py), which `colc sim` runs with
COLC_MICROBIT_SIMULATOR=python: the examples with a micro:bit pair agree with the
EV3 and the Shield-Bot under `--compare` (test_microbit_firmware.py shows it
agrees with the firmware in QEMU)."""

from __future__ import annotations

import re

import pytest
from colc_testing import run_colc
from microbit_testing import SCENARIOS, agreeing, with_the_microbit


@pytest.mark.parametrize("example, scenario", [("MyScript", "whisker"),
                                               ("Patrol", "obstacle"),
                                               ("BumpCounter", "bumps")])
def test_the_examples_agree_with_the_ev3_and_the_shieldbot(microbit_env, tmp_path, example,
                                                           scenario):
    script = with_the_microbit(example, tmp_path)
    done = run_colc("sim", script, "--compare", "--scenario", SCENARIOS / f"{scenario}.toml",
                    env=dict(microbit_env, COLC_MICROBIT_SIMULATOR="python"), timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert len(agreeing(done.stdout)) == 1, done.stdout
    assert " differ " not in done.stdout


def test_the_wheels_follow_the_motor_drivers_writes(microbit_env, tmp_path):
    script = with_the_microbit("MyScript", tmp_path)
    trace = tmp_path / "run.trace"
    done = run_colc("sim", script, "--target", "Maqueen1", "--scenario",
                    SCENARIOS / "whisker.toml", "--trace", trace,
                    env=dict(microbit_env, COLC_MICROBIT_SIMULATOR="python"))
    assert done.returncode == 0, done.stderr
    events = trace.read_text().splitlines()
    # speed 128 of 255 forward, 77.2 rpm at full duty on 43 mm wheels: 87.2 mm/s
    assert any(re.fullmatch(r"\S+ wheel left 87\.2mm/s", e) for e in events)
    # the pivot of TurnLeft(90): left backward, right forward
    assert any(re.fullmatch(r"\S+ wheel left -87\.2mm/s", e) for e in events)
    assert "input bumper true (pin 5 LOW=true)" in done.stdout


def test_an_unknown_simulator_choice_is_said(microbit_env, tmp_path):
    script = with_the_microbit("MyScript", tmp_path)
    done = run_colc("sim", script, "--target", "Maqueen1", "--duration", "1s",
                    env=dict(microbit_env, COLC_MICROBIT_SIMULATOR="fast"))
    assert done.returncode == 1
    assert "COLC_MICROBIT_SIMULATOR='fast' is not one of qemu, python" in done.stderr


PING_PONG = """\
script Pinger targets (LegoMindstormsEV3, EV3_1) {
    void setup() {
        StartConnection();
        Subscribe("pong/answer");
    }
    void loop() {
        StartConnection();
        Publish("pong/ask", "ping");
        if (ReceivedMessage("pong 1")) {
            Log("got pong 1");
        }
        Delay(300);
    }
}

script Pong targets (MicrobitMaqueen, Maqueen1) {
    int pongs = 0;
    void setup() {
        StartConnection();
        Subscribe("pong/ask");
    }
    void loop() {
        StartConnection();
        if (ReceivedMessage("ping")) {
            pongs++;
            Publish("pong/answer", "pong " + pongs);
        }
        Delay(20);
    }
}

metamethodscollection {
    meta void StartConnection();
    meta void Subscribe(string topic);
    meta void Publish(string topic, string message);
    meta boolean ReceivedMessage(string message);
    meta void Delay(int time);
    meta void Log(string text);
}
"""


def test_a_microbit_in_a_fleet_talks_through_the_bridge_to_an_ev3(microbit_env, tmp_path):
    # the micro:bit's serial line behind colc bridge's stand-in (fleet_bridge.py), on
    # the fleet's virtual broker with an EV3's paho-mqtt
    (tmp_path / "PingPong.commonlang").write_text(PING_PONG)
    trace = tmp_path / "fleet.trace"
    done = run_colc("sim", tmp_path / "PingPong.commonlang", "--fleet", "--duration", "3s",
                    "-q", "--trace", trace, env=microbit_env, timeout=180)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    assert "colc sim: Pong/Maqueen1 (MicrobitMaqueen): " in done.stdout
    lines = trace.read_text().splitlines()
    heard = [line for line in lines
             if line.endswith('Pong/Maqueen1 receive pong/ask "ping" from Pinger/EV3_1')]
    answered = [line for line in lines
                if line.endswith('Pong/Maqueen1 send pong/answer "pong 1"')]
    assert heard and answered and float(answered[0].split()[0]) > float(heard[0].split()[0])
    assert any(line.endswith('Pinger/EV3_1 out text "got pong 1"') for line in lines)


RADIO = """\
script Caller targets (MicrobitMaqueen, Maqueen1) {
    void loop() {
        RadioSend("ping");
        Delay(200);
        if (RadioReceived("pong")) {
            Log("got pong");
        }
        if (RadioReceived("ping")) {
            Log("heard myself");
        }
        Delay(300);
    }
}

script Answerer targets (MicrobitMaqueen, Maqueen1) {
    void loop() {
        if (RadioReceived("ping")) {
            Log("heard ping");
            RadioSend("pong");
        }
        Delay(20);
    }
}

metamethodscollection {
    meta void RadioSend(string message);
    meta boolean RadioReceived(string message);
    meta void Delay(int time);
    meta void Log(string text);
}
"""


def test_micro_bits_in_a_fleet_hear_each_others_radio_and_not_their_own(microbit_env,
                                                                          tmp_path):
    (tmp_path / "Radio.commonlang").write_text(RADIO)
    trace = tmp_path / "fleet.trace"
    done = run_colc("sim", tmp_path / "Radio.commonlang", "--fleet", "--duration", "3s",
                    "-q", "--trace", trace, env=microbit_env, timeout=180)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    lines = trace.read_text().splitlines()
    heard = [float(line.split()[0]) for line in lines
             if line.endswith('Answerer/Maqueen1 out text "heard ping"')]
    got = [float(line.split()[0]) for line in lines
           if line.endswith('Caller/Maqueen1 out text "got pong"')]
    # a ping every 500 ms, each answered within the 200 ms the caller waits
    assert len(heard) >= 4 and len(got) >= 4, "\n".join(lines[-30:])
    assert got[0] > heard[0]
    assert not any("heard myself" in line for line in lines)
