"""Benchmark of the micro:bit plug-in's two simulators beside the EV3's: simulated
seconds per wall-clock second of MyScript's program with a Maqueen pair, on the
real MicroPython firmware in QEMU (the program and the stand-in over the emulated
UART included) and on CPython over the stand-in modules; and the heap the
examples' programs need on the firmware, as `colc build` estimates it.

    python bench/bench_sim_microbit.py [--seconds 20]

plugins/colc-microbit is pip-installed into a temporary folder first (no network),
as tests/microbit does. QEMU and firmware-microbit-micropython must be installed.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
_RUN = re.compile(r"^colc sim: (\S+) \(\w+\): ([\d.]+) s simulated in ([\d.]+) s", re.MULTILINE)
PAIR = "(MicrobitMaqueen, Maqueen1)"


def with_pair(example: str, folder: Path) -> Path:
    text = (ROOT / "examples" / f"{example}.commonlang").read_text()
    text = re.sub(r"(script \w+ targets [^{]*?)\s*\{", rf"\1, {PAIR} {{", text, count=1)
    path = folder / f"{example}.commonlang"
    path.write_text(text)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        site = folder / "site"
        subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                        "--no-build-isolation", "--no-index", "--target", str(site),
                        str(ROOT / "plugins" / "colc-microbit")], check=True)
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(
            [str(site), os.environ.get("PYTHONPATH", "")]))
        script = with_pair("MyScript", folder)
        print(f"MyScript, {args.seconds:g} s of the whisker scenario:")
        for label, target, simulator in (("EV3 (python-ev3dev2)", "EV3_1", "qemu"),
                                         ("micro:bit on the firmware in QEMU", "Maqueen1", "qemu"),
                                         ("micro:bit on CPython", "Maqueen1", "python")):
            done = subprocess.run(["colc", "sim", str(script), "--target", target,
                                   "--scenario", str(ROOT / "examples/scenarios/whisker.toml"),
                                   "--duration", f"{args.seconds:g}s", "-q"],
                                  capture_output=True, text=True, cwd=folder,
                                  env=dict(env, COLC_MICROBIT_SIMULATOR=simulator))
            found = _RUN.search(done.stdout)
            if not found:
                print(f"  {label}: failed: {done.stderr.strip()[-300:]}")
                continue
            simulated, wall = float(found.group(2)), float(found.group(3))
            print(f"  {label:36} {simulated:6.1f} s in {wall:6.2f} s: "
                  f"{simulated / wall:5.1f} simulated s a second")
        print("heap needed to load (estimate; 9280 bytes free on the firmware):")
        for example in ("MyScript", "Patrol", "BumpCounter", "Messages", "Delivery"):
            path = with_pair(example, folder)
            done = subprocess.run(["colc", "build", str(path), "--target", "Maqueen1", "-o",
                                   str(folder / "out"), "-D", "MQTT_HOST=x"],
                                  capture_output=True, text=True, env=env)
            needed = re.search(r"needs about (\d+) bytes", done.stderr)
            print(f"  {example:12} " + (f"{needed.group(1)} bytes: refused" if needed else
                                        "fits"))


if __name__ == "__main__":
    main()
