"""`colc sim --fleet --broker URL`: simulated robots on a real mosquitto, playing
with real MQTT clients: what a real client publishes reaches the simulated
robots (they act on it), and what they publish is seen by a real mosquitto_sub."""

from __future__ import annotations

import shutil
import subprocess
import threading
import time

from colc_testing import ROOT, run_colc
from mqtt_broker import free_port

MESSAGES = ROOT / "examples" / "Messages.commonlang"


def test_a_real_client_and_simulated_robots_talk_through_a_real_broker(tmp_path, broker):
    url = f"mqtt://127.0.0.1:{broker.port}"
    watcher = subprocess.Popen([shutil.which("mosquitto_sub"), "-h", "127.0.0.1", "-p",
                                str(broker.port), "-t", "fleet/#", "-v", "-W", "30"],
                               stdout=subprocess.PIPE, text=True)
    # the real "coordinator" says go every half second from 2 s on: once the
    # simulated followers are subscribed (the Uno's bridge is up about 2 s into the
    # run, which starts after colc has compiled), they obey
    stop = threading.Event()

    def coordinator():
        stop.wait(2.0)
        while not stop.is_set():
            subprocess.run([shutil.which("mosquitto_pub"), "-h", "127.0.0.1", "-p",
                            str(broker.port), "-t", "fleet/follower", "-m", "go"], check=True)
            stop.wait(0.5)

    go = threading.Thread(target=coordinator)
    trace = tmp_path / "fleet.trace"
    go.start()
    try:
        started = time.monotonic()
        result = run_colc("sim", MESSAGES, "--fleet", "--target", "Follower", "--broker", url,
                          "--duration", "6s", "--trace", trace, timeout=120)
        took = time.monotonic() - started
    finally:
        stop.set()
        go.join()
        watcher.terminate()
    seen = watcher.communicate(timeout=10)[0].splitlines()
    assert result.returncode == 0, result.stdout + result.stderr
    assert f"colc sim: on the real broker {url}, paced to the wall clock" in result.stdout
    assert took >= 6.0                  # paced: 6 s of virtual time took 6 s
    lines = trace.read_text().splitlines()
    for robot in ("Follower/ShieldBot1", "Follower/EV3_1"):
        # the real client's message reached each simulated robot through mosquitto ...
        assert any(f" {robot} receive fleet/follower \"go\" from {url}" in line
                   for line in lines), f"{robot} never got go:\n" + "\n".join(lines[-20:])
        # ... it obeyed and answered
        assert any(f" {robot} meta MoveForward 500" in line for line in lines)
        assert any(f" {robot} send fleet/coordinator \"done\"" in line for line in lines)
    # and a real subscriber saw both answers
    assert "fleet/follower go" in seen
    assert seen.count("fleet/coordinator done") >= 2, seen


def test_a_broker_nobody_answers_is_said_before_simulating():
    port = free_port()
    result = run_colc("sim", MESSAGES, "--fleet", "--broker", f"mqtt://127.0.0.1:{port}",
                      "--duration", "1s")
    assert result.returncode == 1
    assert f"colc: error[E0710]: --broker: cannot reach mqtt://127.0.0.1:{port}" in result.stderr
    assert "Traceback" not in result.stderr


def test_broker_needs_fleet():
    result = run_colc("sim", MESSAGES, "--target", "EV3_1", "--broker", "mqtt://127.0.0.1")
    assert result.returncode == 2
    assert "--broker connects a fleet to a real broker: give --fleet too" in result.stderr


def test_a_bad_broker_url():
    result = run_colc("sim", MESSAGES, "--fleet", "--broker", "http://x")
    assert result.returncode == 1
    assert "--broker: broker URL must start with mqtt:// or mqtts://, not 'http://'" \
        in result.stderr


def test_tls_to_a_real_broker_and_its_failures_named_before_simulating(tmp_path):
    """mqtts:// with the test's own authority: the simulated robot connects; a
    stranger authority, and plain MQTT to the TLS port, are named at once."""
    from runtime_checks import tls_brokers

    tls, plain, authorities, wrong_name = tls_brokers(tmp_path)
    script = ROOT / "tests" / "mqtt" / "fixtures" / "Runtime.commonlang"
    try:
        url = f"mqtts://127.0.0.1:{tls.port}"
        good = run_colc("sim", script, "--fleet", "--target", "Echo", "--broker", url,
                        "--ca-file", authorities["trusted"], "--duration", "2s",
                        "--trace", tmp_path / "trace.txt", timeout=120)
        stranger = run_colc("sim", script, "--fleet", "--target", "Echo", "--broker", url,
                            "--ca-file", authorities["stranger"], "--duration", "1s")
        plain_to_tls = run_colc("sim", script, "--fleet", "--target", "Echo", "--broker",
                                f"mqtt://127.0.0.1:{tls.port}", "--duration", "1s")
    finally:
        for broker in (tls, plain, wrong_name):
            broker.stop()
    assert good.returncode == 0, good.stdout + good.stderr
    assert f"on the real broker {url}" in good.stdout
    trace = (tmp_path / "trace.txt").read_text()
    assert "colc: MQTT: connected" in trace and "got hello" in trace
    assert stranger.returncode == 1
    assert f"cannot use {url}: the certificate of the broker 127.0.0.1:{tls.port} is not " \
        "trusted" in stranger.stderr, stranger.stderr
    assert plain_to_tls.returncode == 1
    assert "(a TLS port? then use mqtts://)" in plain_to_tls.stderr, plain_to_tls.stderr
    assert "Traceback" not in stranger.stderr + plain_to_tls.stderr


def test_a_run_that_fell_behind_the_wall_clock_says_so():
    from types import SimpleNamespace

    from commonlang.sim.real_broker import pacing_report

    kept_up = SimpleNamespace(steps=600, behind_steps=0, lag_ms=4.0, behind_at_ms=None)
    assert pacing_report(kept_up) == \
        "colc sim: the simulation kept up with the wall clock within 4 ms"
    behind = SimpleNamespace(steps=600, behind_steps=150, lag_ms=850.0, behind_at_ms=4200.0)
    report = pacing_report(behind)
    assert report.startswith("colc sim: warning: the simulation fell behind the wall clock, "
                             "by up to 850 ms (at 4.2 s of robot time), for 25 % of the run")
