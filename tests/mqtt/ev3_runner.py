"""Run a generated EV3 program as the brick would, but on a PC: python-ev3dev2 on
a fake sysfs (tests/fixtures/fake_ev3_sysfs.py), setup() once, then loop() until
the stop file appears or the time is up; the exit status is 0 then.

    python ev3_runner.py PROGRAM.py FOLDER [--seconds N] [--stop-file PATH]

The broker comes from the program's environment (COLC_MQTT_HOST, COLC_MQTT_PORT,
COLC_MQTT_USERNAME, ...), as on the brick. The fake brick's sleep only advances
a virtual clock, so movements take no time; after every loop() the runner
sleeps one real millisecond, so an idle robot does not keep a CPU core busy
(the network, paho and the broker run in real time). With --real-time the
brick's clock is the real one (drives last their time: the runtime's tests),
and --writes FILE keeps every attribute write with its time. A PYTHONPATH holding
paho-mqtt 1.x runs the program on the brick's paho.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "fixtures"))

from fake_ev3_sysfs import FakeBrick, load_program  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("program")
    parser.add_argument("folder", help="where the fake sysfs tree is made")
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--stop-file")
    parser.add_argument("--real-time", action="store_true",
                        help="the brick's clock is the real one: drives take their time")
    parser.add_argument("--writes", help="write the motor writes here as JSON at the end")
    args = parser.parse_args()
    real_sleep = time.sleep
    brick = FakeBrick(Path(args.folder) / "sys", real_time=args.real_time)
    deadline = time.monotonic() + args.seconds
    with brick.installed():
        program = load_program(args.program, "ev3_program")
        program.setup()
        while time.monotonic() < deadline:
            if args.stop_file and os.path.exists(args.stop_file):
                break
            program.loop()
            if not args.real_time:
                real_sleep(0.001)
    sys.stdout.flush()
    if args.writes:
        # times on the brick's clock; with --real-time "start" is the
        # time.monotonic() (system-wide) at which that clock read 0
        Path(args.writes).write_text(json.dumps({
            "start": getattr(brick.clock, "start", None),
            "writes": [[w.time, w.port, w.attribute, w.value] for w in brick.writes]}))


if __name__ == "__main__":
    main()
