"""Runs one generated EV3 program against the real python-ev3dev2, in its own process
(`python -m commonlang.platforms.ev3dev.runner < spec.json`), on a fake sysfs tree and a
virtual clock.

The spec (JSON on stdin, written by simulator.py) names the program, the simulated
duration, the sensors (port, driver, and per mode the value0 timeline) and the
motors. The runner builds the tree (every attribute file mode 0664, or the library
opens it read-only), points `Device.DEVICE_ROOT_PATH` at it, and wraps the two
attribute accessors of `Device`: reads of live attributes (a sensor's value0 in its
current mode, a motor's position/speed/state) are answered from the models below,
and every write is truncated (the library rewrites through a cached handle without
truncating), applied to the model and logged. `time.sleep`, `time.time`,
`time.monotonic` and `select.poll` run on the virtual clock: a sleep advances
simulated time at once, so a minute of simulated driving takes a fraction of a
second. Each attribute access and each printed line also costs ACCESS_COST_MS, so
a loop that only polls a sensor still moves time on.

The program, generated with trace=True, reports its metamethod calls through the
hooks this runner defines in its globals (`_colc_trace` ...; commonlang/platform/python_runner.py).

Results go to the original stdout as JSON arrays, one a line:
    ["meta", t_ms, name, [args]]            a metamethod call
    ["absent", t_ms, name, "default"|"skipped"]  a call to a metamethod it lacks
    ["fault", t_ms, line]                   a fault (division by zero) at a script line
    ["line", t_ms, text, stream]            a line the program printed (stdout|stderr)
    ["write", t_ms, port, attribute, value] an attribute the program wrote
    ["speed", t_ms, port, counts_per_s]     a motor's actual speed changed
    ["end", t_ms, reason, message, file, line]   reason: time | exit | error
Anything else the program writes to file descriptor 1 goes to stderr instead.

In a fleet (`colc sim --fleet`, commonlang/sim/fleet.py) the spec also holds "fleet":
{"step_ms", "seed"}, and the runner runs in lockstep with the coordinator: the
virtual clock stops at every multiple of step_ms, the runner writes
    ["sync", t_ms]                          everything before t_ms is written
and waits on stdin for the coordinator's line
    ["go", [[t_ms, "connack"], [t_ms, "message", topic, payload], [t_ms, "disconnect"]],
     [[t_ms, ...input change]]]
with what reaches this robot in the next step and, in an arena, what its sensors
see from t_ms on (the EV3's: [t_ms, port, mode, value0]). The program's paho-mqtt is the
stand-in commonlang/platform/paho_standin.py, whose traffic goes out as
    ["mqtt", t_ms, "connect" | "subscribe" | "unsubscribe" | "publish" | "disconnect", args...]
"""

from __future__ import annotations

import bisect
import json
import os
import select
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from typing import Any

from commonlang.platform.python_runner import Output, TimeUp, join_fleet, run_program

ACCESS_COST_MS = 0.1


class Clock:
    """Simulated milliseconds since the program started."""

    def __init__(self, end_ms, motors, lockstep=None) -> None:
        self.now = 0.0
        self.end = end_ms
        self.motors = motors
        self.over = False
        self.lockstep = lockstep      # a FleetLink in a fleet, else None

    def advance(self, ms: float) -> None:
        if self.over:
            return                    # the program's cleanup after the end costs nothing
        target = self.now + max(0.0, ms)
        if self.lockstep is not None:
            self.lockstep.reach(min(target, self.end), self._move_to)
        if target >= self.end:
            self._move_to(self.end)
            self.over = True
            raise TimeUp()
        self._move_to(target)

    def _move_to(self, target) -> None:
        # motors may finish a timed run or reach a position on the way
        while True:
            due = [m.next_change() for m in self.motors]
            due = [t for t in due if t is not None and t <= target]
            if not due:
                break
            step = max(min(due), self.now)
            for motor in self.motors:
                motor.advance(self.now, step)
            self.now = step
            for motor in self.motors:
                motor.settle(step)
        for motor in self.motors:
            motor.advance(self.now, target)
        self.now = target

    def next_motor_change(self) -> float | None:
        due = [t for t in (m.next_change() for m in self.motors) if t is not None]
        return min(due) if due else None


class Motor:
    """A tacho motor: what its attributes say and how it turns."""

    RUNNING = ("run-forever", "run-timed", "run-direct", "run-to-abs-pos", "run-to-rel-pos")

    def __init__(self, spec, output) -> None:
        self.port = spec["port"]
        self.max_speed = spec["max_speed"]
        self.count_per_rot = spec["count_per_rot"]
        self.output = output
        self.clock: Clock | None = None       # the run's, set before the program starts
        self.reset()
        self.reported_speed = 0.0

    def reset(self) -> None:
        self.attrs = {"speed_sp": "0", "duty_cycle_sp": "0", "time_sp": "0",
                      "position_sp": "0", "stop_action": "coast", "polarity": "normal",
                      "ramp_up_sp": "0", "ramp_down_sp": "0"}
        self.position = 0.0
        self.command = None
        self.speed = 0.0          # counts/s, in the motor's own (polarity) sense
        self.started = 0.0
        self.target: float | None = None      # where a run-to command stops
        self.holding = False

    def files(self, driver: str) -> dict[str, str]:
        return dict(self.attrs, address=self.port, driver_name=driver,
                    count_per_rot=str(self.count_per_rot), max_speed=str(self.max_speed),
                    commands=" ".join(self.RUNNING + ("stop", "reset")),
                    stop_actions="coast brake hold", state="", position="0", speed="0",
                    duty_cycle="0", command="")

    def _int(self, name):
        try:
            return int(self.attrs.get(name, "0"))
        except ValueError:
            return 0

    def read(self, name: str) -> str | None:
        if name == "position":
            return str(round(self.position))
        if name == "speed":
            return str(round(self.speed))
        if name == "duty_cycle":
            return str(round(100.0 * self.speed / self.max_speed))
        if name == "state":
            return "running" if self.command else ("holding" if self.holding else "")
        return self.attrs.get(name)

    def write(self, name: str, value: str, now: float) -> None:
        if name == "command":
            self._command(value, now)
        else:
            self.attrs[name] = value
            # these take effect at once while the motor runs
            if self.command == "run-direct" and name == "duty_cycle_sp":
                self._set_speed(self._int("duty_cycle_sp") / 100.0 * self.max_speed, now)
            elif self.command == "run-forever" and name == "speed_sp":
                self._set_speed(self._clamped_speed(), now)

    def _clamped_speed(self):
        return max(-self.max_speed, min(self.max_speed, self._int("speed_sp")))

    def _command(self, value, now) -> None:
        self.started = now
        self.holding = False
        if value == "reset":
            self.reset()
            self._report(now)
        elif value == "stop":
            self._stop(now)
        elif value in ("run-forever", "run-timed"):
            self.command = value
            self._set_speed(self._clamped_speed(), now)
        elif value == "run-direct":
            self.command = value
            self._set_speed(self._int("duty_cycle_sp") / 100.0 * self.max_speed, now)
        elif value in ("run-to-abs-pos", "run-to-rel-pos"):
            goal = self._int("position_sp")
            target = goal if value == "run-to-abs-pos" else self.position + goal
            self.target = target
            self.command = value
            speed = abs(self._clamped_speed())
            self._set_speed(speed if target >= self.position else -speed, now)

    def _stop(self, now) -> None:
        self.command = None
        self.target = None
        self.holding = self.attrs.get("stop_action") == "hold"
        self._set_speed(0.0, now)

    def _set_speed(self, speed, now) -> None:
        self.speed = float(speed)
        self._report(now)

    def _report(self, now) -> None:
        sign = -1.0 if self.attrs.get("polarity") == "inversed" else 1.0
        physical = self.speed * sign
        if physical != self.reported_speed:
            self.reported_speed = physical
            self.output.record("speed", now, self.port, physical)

    def next_change(self):
        """When a timed run ends or a position is reached, at the current speed."""
        if self.command == "run-timed":
            return self.started + self._int("time_sp")
        if self.command in ("run-to-abs-pos", "run-to-rel-pos"):
            if self.speed == 0:
                return self.clock.now
            return self.clock.now + max(0.0, (self.target - self.position) / self.speed * 1000)
        return None

    def advance(self, start: float, end: float) -> None:
        self.position += self.speed * (end - start) / 1000.0

    def settle(self, now: float) -> None:
        if self.command == "run-timed" and now >= self.started + self._int("time_sp"):
            self._stop(now)
        elif self.command in ("run-to-abs-pos", "run-to-rel-pos") and self.target is not None \
                and (self.speed == 0 or (self.target - self.position) * self.speed <= 1e-6):
            self.position = float(self.target)
            self._stop(now)


class Sensor:
    """A lego-sensor: its mode, and value0 of that mode over time."""

    def __init__(self, spec) -> None:
        self.port = spec["port"]
        self.driver = spec["driver"]
        self.modes = spec["modes"]
        self.mode = self.modes[0]
        self.values = {mode: (entry["decimals"], [p[0] for p in entry["points"]],
                              [p[1] for p in entry["points"]])
                       for mode, entry in spec["values"].items()}
        self.clock: Clock | None = None       # the run's, set before the program starts

    def files(self) -> dict[str, str]:
        return {"address": self.port, "driver_name": self.driver, "mode": self.mode,
                "modes": " ".join(self.modes), "num_values": "1", "decimals": "0",
                "value0": "0", "units": "", "commands": "", "poll_ms": "10",
                "bin_data_format": "s32", "command": ""}

    def read(self, name):
        if name == "mode":
            return self.mode
        if name == "decimals":
            return str(self.values.get(self.mode, (0,))[0])
        if name == "value0":
            if self.mode not in self.values:
                return "0"
            _, times, values = self.values[self.mode]
            index = bisect.bisect_right(times, self.clock.now) - 1
            return str(values[max(index, 0)])
        return None

    def write(self, name: str, value: str, now: float) -> None:
        if name == "mode":
            self.mode = value

    def change(self, t_ms: float, mode: str, value: int) -> None:
        """value0 of `mode` is `value` from t_ms on (the fleet's arena)."""
        if mode not in self.values:
            return
        _, times, values = self.values[mode]
        index = bisect.bisect_right(times, t_ms)
        times.insert(index, t_ms)
        values.insert(index, value)


def sensor_changes(sensors: Iterable[Sensor]
                   ) -> Callable[[Iterable[tuple[float, str, str, int]]], None]:
    """The FleetLink's on_inputs: [t_ms, port, mode, value0] changes to the sensors."""
    by_port = {sensor.port: sensor for sensor in sensors}

    def apply(changes) -> None:
        for t_ms, port, mode, value in changes:
            if port in by_port:
                by_port[port].change(t_ms, mode, value)
    return apply


def build_tree(root: str, motors: Iterable[Motor], motor_specs: Iterable[dict[str, Any]],
               sensors: Iterable[Sensor]) -> dict[str, Motor | Sensor]:
    """The fake sysfs: tacho-motor/motorN and lego-sensor/sensorN, files mode 0664."""
    paths: dict[str, Motor | Sensor] = {}
    for index, (motor, spec) in enumerate(zip(motors, motor_specs)):
        folder = os.path.join(root, "tacho-motor", f"motor{index}")
        _write_files(folder, motor.files(spec["driver"]))
        paths[folder] = motor
    for index, sensor in enumerate(sensors):
        folder = os.path.join(root, "lego-sensor", f"sensor{index}")
        _write_files(folder, sensor.files())
        paths[folder] = sensor
    return paths


def _write_files(folder, files) -> None:
    os.makedirs(folder)
    for name, text in files.items():
        path = os.path.join(folder, name)
        with open(path, "w") as handle:
            handle.write(text + "\n")
        os.chmod(path, 0o664)


class VirtualPoll:
    """select.poll for the library's motor waits: a poll waits on the virtual clock,
    returning early when a motor's state changes."""

    def __init__(self, clock) -> None:
        self.clock = clock

    def register(self, *args: object) -> None:
        pass

    def unregister(self, *args: object) -> None:
        pass

    def poll(self, timeout: float | None = None) -> list[tuple[int, int]]:
        wait = 100.0 if timeout is None or timeout < 0 else float(timeout)
        change = self.clock.next_motor_change()
        if change is not None:
            wait = min(wait, max(change - self.clock.now, 0.0))
        self.clock.advance(max(wait, ACCESS_COST_MS))
        return []


def install(clock: Clock, devices: dict[str, Motor | Sensor], output: Output, root: str) -> None:
    """Point python-ev3dev2 at the fake tree and put it and `time` on the clock."""
    os.environ["FAKE_SYS"] = "1"
    import ev3dev2

    ev3dev2.Device.DEVICE_ROOT_PATH = root
    # Off the brick, some modules warn on stderr that a library of the brick's is
    # missing (evdev); imported here, before the program's console is captured, the
    # warning stays out of its output.
    for module in ("ev3dev2.button", "ev3dev2.sound", "ev3dev2.display", "ev3dev2.led",
                   "ev3dev2.console"):
        try:
            __import__(module)
        except Exception:          # the program will meet the same failure itself
            pass
    original_get = ev3dev2.Device._get_attribute
    original_set = ev3dev2.Device._set_attribute

    def get_attribute(self, attribute, name):
        attribute, value = original_get(self, attribute, name)
        model = devices.get(self._path)
        if model is not None:
            live = model.read(name)
            if live is not None:
                value = live
        clock.advance(ACCESS_COST_MS)
        return attribute, value

    def set_attribute(self, attribute, name, value):
        attribute = original_set(self, attribute, name, value)
        attribute.truncate()
        text = value.decode() if isinstance(value, bytes) else str(value)
        model = devices.get(self._path)
        if model is not None:
            model.write(name, text, clock.now)
            output.record("write", clock.now, model.port, name, text)
        clock.advance(ACCESS_COST_MS)
        return attribute

    ev3dev2.Device._get_attribute = get_attribute
    ev3dev2.Device._set_attribute = set_attribute
    start = time.time()
    time.sleep = lambda seconds: clock.advance(float(seconds) * 1000.0)
    time.time = lambda: start + clock.now / 1000.0
    time.monotonic = lambda: clock.now / 1000.0
    time.perf_counter = time.monotonic
    # (a stand-in with the register/poll the library's waits call, not a select.poll)
    select.poll = lambda: VirtualPoll(clock)  # type: ignore[misc,assignment,return-value]


def main() -> None:
    spec = json.loads(sys.stdin.readline())
    # keep the real stdout for the records; the program's fd 1 goes to stderr
    results = os.fdopen(os.dup(1), "w", buffering=1 << 16)
    os.dup2(2, 1)
    output = Output(results)
    motors = [Motor(m, output) for m in spec["motors"]]
    sensors = [Sensor(s) for s in spec["sensors"]]
    link = join_fleet(spec, output)
    clock = Clock(float(spec["duration_ms"]), motors, link)
    if link is not None:
        link.clock = clock
        link.on_inputs = sensor_changes(sensors)
    for device in motors + sensors:
        device.clock = clock
    program = os.path.abspath(spec["program"])
    with tempfile.TemporaryDirectory(prefix="colc-ev3-sysfs-") as root:
        devices = build_tree(root, motors, spec["motors"], sensors)
        install(clock, devices, output, root)
        reason, message, file, line = run_program(program, clock, output, ACCESS_COST_MS)
    output.record("end", clock.now, reason, message, file, line)
    results.flush()


if __name__ == "__main__":
    main()
