"""The Python robots of the runtime's tests (docs/runtime.md), in real time:
fixtures/Runtime.commonlang built for the EV3 (python-ev3dev2 on a fake sysfs
whose clock is the real one, ev3_runner.py --real-time) or for the Pi (the real
gpiozero on its mock pins), started against a broker port and watched through
their console (network_robots.Process: each line with its time.monotonic()).

`motor_times(robot)` is when the robot commanded its motors, on the same clock
as the console lines: the EV3's `command` writes (run and stop; the reset of
the motors' first use is not a drive), the Pi's enable-pin changes.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
from pathlib import Path

from network_robots import EV3_RUNNER, Process, colc_command

HERE = Path(__file__).resolve().parent
SCRIPT = HERE / "fixtures" / "Runtime.commonlang"
PI_TARGET = "(RaspberryPi, ExampleRaspberryPiRobot)"

# The Pi program under the real gpiozero on PWM-capable mock pins until Ctrl-C;
# then every pin's history as [time.monotonic(), state] pairs on the last line.
PI_HARNESS = """\
import json, runpy, sys
from gpiozero import Device
from gpiozero.pins.mock import MockFactory, MockPWMPin
Device.pin_factory = MockFactory(pin_class=MockPWMPin)
try:
    runpy.run_path(sys.argv[1], run_name="__main__")
finally:
    # a mock pin keeps each change's time since the one before; the last change
    # was at pin._last_change, which fixes them all on time.monotonic()
    states = {}
    for pin in Device.pin_factory.pins.values():
        at, history = pin._last_change, []
        for state in reversed(pin.states):
            history.append([at, state.state])
            at -= state.timestamp
        states[pin.info.name] = history[::-1]
    print("PINS " + json.dumps(states), flush=True)
"""


def build(script: str, robot: str, folder: Path, env=None) -> Path:
    """The Python program of one script of Runtime.commonlang for robot "ev3" or
    "pi" (env: a colc environment with the Pi plug-in)."""
    folder.mkdir(parents=True, exist_ok=True)
    source = SCRIPT
    if robot == "pi":
        source = folder / SCRIPT.name
        source.write_text(SCRIPT.read_text().replace("(LegoMindstormsEV3, EV3_1)", PI_TARGET))
    config = "EV3_1" if robot == "ev3" else "ExampleRaspberryPiRobot"
    out = folder / "out"
    done = subprocess.run([colc_command(), "build", str(source), "-o", str(out),
                           "--target", f"{script}/{config}", "-D", "MQTT_HOST=127.0.0.1"],
                          capture_output=True, text=True, env=env, timeout=120, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"colc build failed:\n{done.stderr}")
    return next(out.glob(f"*/{script}{config}.py"))


def mqtt_env(port, **more):
    env = {"COLC_MQTT_HOST": "127.0.0.1", "COLC_MQTT_PORT": str(port)}
    env.update({f"COLC_MQTT_{k.upper()}": str(v) for k, v in more.items()})
    return env


def start(robot: str, program: Path, folder: Path, env: dict, seconds=60.0) -> Process:
    """The program running in real time; stop() ends it as its user would."""
    folder.mkdir(parents=True, exist_ok=True)
    if robot == "ev3":
        handle = Process([sys.executable, "-u", EV3_RUNNER, program, folder / "brick",
                          "--real-time", "--seconds", seconds, "--stop-file", folder / "stop",
                          "--writes", folder / "writes.json"], folder, env)
    else:
        handle = Process([sys.executable, "-u", "-c", PI_HARNESS, program], folder, env,
                         stop_signal=signal.SIGINT)
    handle.robot, handle.folder = robot, folder
    return handle


def motor_times(handle) -> list:
    """The time.monotonic() of every motor command of a stopped robot, in order."""
    if handle.robot == "ev3":
        record = json.loads((handle.folder / "writes.json").read_text())
        return [record["start"] + t for t, port, attribute, value in record["writes"]
                if attribute == "command" and port == "outA" and value != "reset"]
    line = next(text for text in reversed(handle.texts()) if text.startswith("PINS "))
    states = json.loads(line[len("PINS "):])
    # the left motor's enable (PWM) pin: a change is a command to the motor
    return [t for t, _ in states["GPIO12"][1:]]


def first_pass(handle) -> tuple:
    """(start, end) of the first pass's drive: its first two motor commands."""
    times = motor_times(handle)
    return times[0], times[1]
