"""Benchmark of `colc sim` on the Raspberry Pi plug-in beside the EV3, in one run:
simulated seconds per wall-clock second of each robot's program on the same
example and scenario (the Pi on gpiozero's mock pins, the EV3 on python-ev3dev2's
fake sysfs; both on a virtual clock, each in its own process).

    python bench/bench_sim_pi.py [--seconds 60] [--repeat 3]

plugins/colc-raspberrypi is pip-installed into a temporary folder first (no network),
as tests/raspberrypi does. The median of --repeat runs counts; the figure is the
one `colc sim` prints (the program's run, its process start included).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = {"MyScript": "whisker.toml", "BumpCounter": "bumps.toml", "Patrol": "obstacle.toml"}
ROBOTS = ("EV3_1", "ExampleRaspberryPiRobot")
_RUN = re.compile(r"^colc sim: (\S+) \(\w+\): ([\d.]+) s simulated in ([\d.]+) s", re.MULTILINE)


def install_plugin(folder: Path) -> Path:
    """pip install a copy of the plug-in (building it leaves build/ behind)."""
    source = shutil.copytree(ROOT / "plugins" / "colc-raspberrypi", folder / "src",
                             ignore=shutil.ignore_patterns("build", "*.egg-info"))
    site = folder / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                    "--no-build-isolation", "--no-index", "--target", str(site),
                    str(source)], check=True)
    return site


def with_the_pi(example: str, folder: Path) -> Path:
    text = (ROOT / "examples" / f"{example}.commonlang").read_text()
    text = re.sub(r"(script \w+ targets [^{]*?)\s*\{",
                  r"\1, (RaspberryPi, ExampleRaspberryPiRobot) {", text, count=1)
    path = folder / f"{example}.commonlang"
    path.write_text(text)
    return path


def simulated_per_wall(script, scenario, robot, seconds, env) -> float:
    done = subprocess.run(["colc", "sim", str(script), "--target", robot, "--scenario",
                           str(scenario), "--duration", f"{seconds:g}s", "-q"], env=env,
                          capture_output=True, text=True, check=True)
    (_, simulated, wall), = _RUN.findall(done.stdout)
    return float(simulated) / float(wall)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench-pi-") as tmp:
        folder = Path(tmp)
        env = dict(os.environ, PYTHONPATH=str(install_plugin(folder)))
        print(f"{'example':<12} " + " ".join(f"{robot:>24}" for robot in ROBOTS)
              + "   (simulated s per wall s, median of "
              f"{args.repeat}, {args.seconds:g} s each)")
        for example, scenario in EXAMPLES.items():
            script = with_the_pi(example, folder)
            figures = [statistics.median(
                simulated_per_wall(script, ROOT / "examples" / "scenarios" / scenario, robot,
                                   args.seconds, env) for _ in range(args.repeat))
                for robot in ROBOTS]
            print(f"{example:<12} " + " ".join(f"{f:>23.1f}x" for f in figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
