"""Benchmark of `colc sweep`: runs per second on a LocalCluster of 1 and 2 workers,
beside the shell loop a sweep replaces (one `colc sim` process per run), and
whether every way gives the same table.

    python bench/bench_sweep.py [--runs 20] [--scheduler] [--keep DIR]
    python bench/bench_sweep.py --runs 200 --scheduler     # the issue's figure

The sweep is examples/sweeps/relay-loss.toml (the relay fleet against message loss
and the EV3's start pose) cut to --runs. Each figure is the whole command's wall
time, its start, compile, cluster and report included: `colc sweep --workers 1`,
`--workers 2`, with --scheduler also `dask scheduler` + two `dask worker`s started
beforehand on loopback (their start not counted), and the serial loop of
`colc sim --fleet --seed S --scenario run-N.toml -q` over the same run scenarios.
The tables (results.csv without its wall_s column) of the sweeps must be equal;
the exit status is 1 if they are not.
"""

from __future__ import annotations

import argparse
import csv
import io
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RELAY = ROOT / "examples" / "Relay.commonlang"
SWEEP = ROOT / "examples" / "sweeps" / "relay-loss.toml"
COLC = shutil.which("colc") or "colc"


def sweep_file(folder: Path, runs: int) -> Path:
    text = SWEEP.read_text(encoding="utf-8")
    text = text.replace('"../scenarios/', f'"{ROOT / "examples" / "scenarios"}/')
    path = folder / "relay-loss.toml"
    path.write_text(text.replace("runs = 200", f"runs = {runs}"), encoding="utf-8")
    return path


def table(folder: Path) -> list:
    rows = list(csv.reader(io.StringIO((folder / "results.csv").read_text())))
    wall = rows[0].index("wall_s")
    return [row[:wall] + row[wall + 1:] for row in rows]


def timed(command) -> float:
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - started
    if done.returncode != 0:
        sys.exit(f"{shlex.join(map(str, command))} failed:\n{done.stderr}")
    return seconds


def start_cluster(folder: Path, workers: int):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    log = open(folder / "cluster.log", "w")       # noqa: SIM115 -- lives with the cluster
    processes = [subprocess.Popen([sys.executable, "-m", "dask", "scheduler", "--host",
                                   "127.0.0.1", "--port", str(port), "--no-dashboard"],
                                  stdout=log, stderr=subprocess.STDOUT,
                                  start_new_session=True)]
    processes += [subprocess.Popen([sys.executable, "-m", "dask", "worker", address,
                                    "--nworkers", "1", "--nthreads", "1", "--no-dashboard"],
                                   stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True) for _ in range(workers)]
    from distributed import Client

    with Client(address, timeout="60s") as client:
        client.wait_for_workers(workers, timeout=120)
    return address, processes


def stop_cluster(processes):
    for process in processes:
        os.killpg(process.pid, signal.SIGTERM)
    for process in processes:
        process.wait(timeout=60)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--scheduler", action="store_true",
                        help="also a scheduler and two workers started separately")
    parser.add_argument("--keep", metavar="DIR", help="keep the results in DIR")
    parser.add_argument("--modes", default="workers1,workers2,scheduler,loop",
                        help="which to measure (comma-separated; default all); a sweep "
                             "left out is compared by its table in --keep DIR, if there")
    parser.add_argument("--loop-runs", type=int, metavar="N",
                        help="time the colc sim loop on the first N runs only")
    args = parser.parse_args(argv)
    modes = set(args.modes.split(","))
    folder = Path(args.keep or tempfile.mkdtemp(prefix="colc-bench-sweep-"))
    folder.mkdir(parents=True, exist_ok=True)
    sweep = sweep_file(folder, args.runs)
    figures, tables = {}, {}
    print(f"{args.runs} runs of {RELAY.name} ({SWEEP.name}) on {os.cpu_count()} cores; "
          f"load average at the start {os.getloadavg()[0]:.1f}", flush=True)
    print(f"  {'how':44} {'wall s':>8} {'runs/s':>8}", flush=True)

    def measured(how, seconds):
        figures[how] = seconds
        print(f"  {how:44} {seconds:8.1f} {args.runs / seconds:8.2f}", flush=True)

    for workers in (1, 2):
        out = folder / f"workers{workers}"
        if f"workers{workers}" not in modes:
            if (out / "results.csv").exists():
                tables[workers] = table(out)
                print(f"  colc sweep --workers {workers}: not measured, its table from "
                      f"{out}", flush=True)
            continue
        measured(f"colc sweep --workers {workers}", timed(
            [COLC, "sweep", RELAY, sweep, "-o", out, "--workers", str(workers), "-q"]))
        tables[workers] = table(out)
    if args.scheduler and "scheduler" in modes:
        address, processes = start_cluster(folder, 2)
        try:
            out = folder / "scheduler"
            measured("colc sweep --scheduler (2 dask workers)", timed(
                [COLC, "sweep", RELAY, sweep, "-o", out, "--scheduler", address, "-q"]))
            tables["scheduler"] = table(out)
        finally:
            stop_cluster(processes)
    reference = next(iter(tables.values()))
    if "loop" in modes:
        loop(folder, reference, args, figures)
    print(f"load average at the end {os.getloadavg()[0]:.1f}")
    same = all(t == reference for t in tables.values())
    print(f"same table from every sweep ({', '.join(map(str, tables))}): "
          f"{'yes' if same else 'NO'}; results in {folder}")
    return 0 if same else 1


def loop(folder, reference, args, figures):
    """The shell loop a sweep replaces: one colc sim process per run, the same
    scenarios and seeds."""
    source = next(f for f in ("workers1", "workers2", "scheduler")
                  if (folder / f / "scenarios").is_dir())
    scenarios = sorted((folder / source / "scenarios").glob("run-*.toml"))
    scenarios = scenarios[:args.loop_runs] if args.loop_runs else scenarios
    seeds = {row[0]: row[2] for row in reference[1:]}
    started = time.perf_counter()
    for scenario in scenarios:
        number = str(int(scenario.stem.split("-")[1]))
        done = subprocess.run([COLC, "sim", RELAY, "--fleet", "--seed", seeds[number],
                               "--scenario", scenario, "-q"], capture_output=True)
        if done.returncode != 0:
            sys.exit(f"colc sim of {scenario} failed:\n{done.stderr.decode()}")
    seconds = time.perf_counter() - started
    how = "serial loop of colc sim processes"
    figures[how] = seconds
    print(f"  {how + f' ({len(scenarios)} runs)':44} {seconds:8.1f} "
          f"{len(scenarios) / seconds:8.2f}", flush=True)


if __name__ == "__main__":
    sys.exit(main())
