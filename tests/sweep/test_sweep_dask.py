"""colc sweep on real Dask: the same table serially, on LocalClusters of one and
two workers, and on a scheduler and two workers started separately on loopback;
a worker killed mid-sweep loses no run. The classroom example (EV3 runs on
python-ev3dev2) keeps it to seconds; the Relay fleet (simavr and python-ev3dev2
through the virtual broker) runs a few runs once on two workers."""

from __future__ import annotations

import subprocess

import pytest
from colc_testing import colc_command, run_colc
from sweep_testing import CLASSROOM, EXAMPLES, LoopbackCluster, grading, sweep_file, table, wait_for

SCRIPTS = [CLASSROOM / f"{name}.commonlang" for name in ("Alice", "Bob", "Carol")]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The classroom sweep (3 scripts x 6 runs) run serially: the reference table."""
    folder = tmp_path_factory.mktemp("serial")
    sweep = grading(folder, runs=6)
    done = run_colc("sweep", *SCRIPTS, sweep, "-o", folder / "out", "--serial", "-q",
                    timeout=600)
    assert done.returncode == 0, done.stderr
    return sweep, table(folder / "out" / "results.csv")


def test_the_reference_grades_the_scripts_apart(reference):
    _, rows = reference
    header, body = rows[0], rows[1:]
    assert len(body) == 18
    backs_off = header.index("backs off")
    by_script = {}
    for row in body:
        by_script.setdefault(row[1].rsplit("/", 1)[-1], []).append(row[backs_off])
    assert set(by_script["Alice.commonlang"]) == {"pass"}
    assert set(by_script["Bob.commonlang"]) == {"fail"}          # it never backs off


@pytest.mark.parametrize("workers", [1, 2])
def test_a_local_cluster_gives_the_serial_table(reference, tmp_path, workers):
    sweep, rows = reference
    done = run_colc("sweep", *SCRIPTS, sweep, "-o", tmp_path, "--workers", workers,
                    timeout=600)
    assert done.returncode == 0, done.stderr
    assert f"on a LocalCluster with {workers} worker" in done.stdout
    # progress: a line per run as it finishes
    assert sum(1 for line in done.stdout.splitlines() if line.startswith("colc sweep: [")) \
        == 18
    assert table(tmp_path / "results.csv") == rows


def test_a_separate_scheduler_and_workers_give_the_serial_table(reference, tmp_path):
    sweep, rows = reference
    cluster = LoopbackCluster(2, tmp_path)
    try:
        done = run_colc("sweep", *SCRIPTS, sweep, "-o", tmp_path / "out", "--scheduler",
                        cluster.address, timeout=600)
    finally:
        cluster.close()
    assert done.returncode == 0, done.stderr
    assert f"on scheduler {cluster.address} with 2 workers" in done.stdout
    assert table(tmp_path / "out" / "results.csv") == rows


def test_a_worker_killed_mid_sweep_loses_no_run(reference, tmp_path):
    from distributed import Client

    sweep, rows = reference
    cluster = LoopbackCluster(2, tmp_path)
    try:
        with Client(cluster.address, timeout="60s") as client:
            sweep_process = subprocess.Popen(
                [colc_command(), "sweep", *map(str, SCRIPTS), str(sweep), "-o",
                 str(tmp_path / "out"), "--scheduler", cluster.address],
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            victim = next(iter(sorted(client.scheduler_info()["workers"])))

            def running_a_run():
                busy = client.processing().get(victim, ())
                return any(str(key).startswith("colc-run-") for key in busy)
            # the first worker is in the middle of a run: kill it there
            wait_for(running_a_run, 300, "a run on the first worker")
            names = {w: info["name"] for w, info in client.scheduler_info()["workers"].items()}
            cluster.kill_worker(int(names[victim][1:]))
            wait_for(lambda: victim not in client.scheduler_info()["workers"], 120,
                     "the scheduler to notice the lost worker")
            _, err = sweep_process.communicate(timeout=600)
    finally:
        cluster.close()
    assert sweep_process.returncode == 0, err
    assert table(tmp_path / "out" / "results.csv") == rows


def test_relay_fleet_runs_on_two_workers_as_serially(tmp_path):
    """The relay's sweep (examples/sweeps/relay-loss.toml), four runs: the fleet runs
    (the Shield-Bot in simavr behind its bridge, the EV3 on python-ev3dev2) come
    out the same on a LocalCluster of two as one after the other."""
    text = (EXAMPLES / "sweeps" / "relay-loss.toml").read_text(encoding="utf-8")
    sweep = sweep_file(tmp_path, text.replace('"../scenarios/', '"SCENARIOS/')
                       .replace("runs = 200", "runs = 4"))
    relay = EXAMPLES / "Relay.commonlang"
    serial = run_colc("sweep", relay, sweep, "-o", tmp_path / "serial", "--serial",
                      timeout=900)
    assert serial.returncode == 0, serial.stderr
    two = run_colc("sweep", relay, sweep, "-o", tmp_path / "two", "--workers", 2,
                   timeout=900)
    assert two.returncode == 0, two.stderr
    rows = table(tmp_path / "serial" / "results.csv")
    assert table(tmp_path / "two" / "results.csv") == rows
    header = rows[0]
    loss = header.index("network.loss")
    assert [row[loss] for row in rows[1:]] == ["0.0", "0.1", "0.2", "0.3"]
    # the first run, without loss, hands the cup over and has it acknowledged
    first = dict(zip(header, rows[1]))
    assert first["cup in the office"] == "pass"
    assert first["hand-over acknowledged"] == "pass"
