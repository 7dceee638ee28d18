"""Helpers of the sweep tests: sweep files written next to the test, the results
table without its one column that is not a function of the inputs (wall_s), and
a Dask scheduler with workers started as separate processes on loopback."""

from __future__ import annotations

import csv
import io
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
CLASSROOM = EXAMPLES / "classroom"


def sweep_file(folder: Path, text: str, name="sweep.toml") -> Path:
    """A sweep file in `folder` whose relative paths are the examples'."""
    path = folder / name
    path.write_text(text.replace("SCENARIOS/", str(EXAMPLES / "scenarios") + "/"),
                    encoding="utf-8")
    return path


def grading(folder: Path, runs: int, seed: int = 7) -> Path:
    """The classroom example's sweep with fewer runs (each an EV3 run of about
    half a second)."""
    text = (CLASSROOM / "grading.toml").read_text(encoding="utf-8")
    text = text.replace('"../scenarios/', '"SCENARIOS/').replace("runs = 12", f"runs = {runs}")
    return sweep_file(folder, text.replace("seed = 7", f"seed = {seed}"))


def table(csv_path: Path) -> list:
    """The CSV rows without wall_s (the seconds each run took here)."""
    rows = list(csv.reader(io.StringIO(csv_path.read_text(encoding="utf-8"))))
    wall = rows[0].index("wall_s")
    return [row[:wall] + row[wall + 1:] for row in rows]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LoopbackCluster:
    """`dask scheduler` and `dask worker`s as processes of their own (no nanny: a
    killed worker stays dead, its runs must go elsewhere)."""

    def __init__(self, workers: int, log_folder: Path):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.logs = log_folder
        self.scheduler = self._start("scheduler", "scheduler", "--host", "127.0.0.1",
                                     "--port", str(self.port), "--no-dashboard")
        self.workers = [self._start(f"worker{n}", "worker", self.address, "--nworkers", "1",
                                    "--nthreads", "1", "--no-nanny", "--no-dashboard",
                                    "--name", f"w{n}")
                        for n in range(workers)]
        from distributed import Client

        with Client(self.address, timeout="60s") as client:
            client.wait_for_workers(workers, timeout=120)

    def _start(self, log, *args):
        handle = open(self.logs / f"{log}.log", "w")    # noqa: SIM115 -- the process's
        return subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=handle,
                                stderr=subprocess.STDOUT, start_new_session=True)

    def kill_worker(self, index: int):
        os.killpg(self.workers[index].pid, signal.SIGKILL)
        self.workers[index].wait(timeout=30)

    def close(self):
        # the workers first, then the scheduler: a worker told to stop while the
        # scheduler goes away under it may hang on the broken connection (seen with
        # distributed 2026.11: one worker of two, until the SIGKILL 30 s later)
        for group in (self.workers, [self.scheduler]):
            for process in group:
                if process.poll() is None:
                    os.killpg(process.pid, signal.SIGTERM)
            for process in group:
                try:
                    process.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    os.killpg(process.pid, signal.SIGKILL)
                    process.wait(timeout=30)


def wait_for(condition, timeout: float, what: str):
    """Wait until condition() is true (an event of another process); fail after
    `timeout` seconds naming `what`."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")
