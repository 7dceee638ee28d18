"""A sweep's runs on dask.distributed: a LocalCluster on this machine's cores, or
the cluster whose scheduler is given (`dask scheduler` + `dask worker`s).

Each script's compile (sim.simulator.compile_script, done once here) goes to the
cluster as a task of its own that every run of that script depends on: a worker
fetches it once and keeps it, and if the worker holding it is lost the
scheduler makes it again from the task, as it does the runs that were on that
worker (a run is a pure function of its spec, so a run made twice is the same
run). The results come back as they finish, in any order; the table sorts them.
"""

from __future__ import annotations

import logging
import uuid
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.sweep.runs import ATTEMPTS, execute_run, unsimulated

if TYPE_CHECKING:
    from distributed import Client
    from distributed import as_completed as AsCompleted

    from commonlang.sim.simulator import CompiledScript
    from commonlang.sweep.properties import Property
    from commonlang.sweep.runs import RunResult, RunSpec


def _held(compiled: CompiledScript) -> CompiledScript:
    """A task whose result is the compiled script it was given."""
    return compiled


def run_serial(specs: Sequence[RunSpec], compiled: Mapping[str, CompiledScript],
               properties: Mapping[str, Sequence[Property]],
               on_result: Callable[[RunResult, int, int], None] | None = None
               ) -> list[RunResult]:
    """Every run in this process, one after the other: the reference a cluster's
    results must equal. `properties` is {script: its properties}."""
    results = []
    for spec in specs:
        for attempt in range(1, ATTEMPTS + 1):
            try:
                result = execute_run(spec, compiled[spec.script], properties[spec.script])
                break
            except CompileError as exc:
                # a simulator that failed (not the program: that is in the row)
                if attempt == ATTEMPTS:
                    result = unsimulated(spec, properties[spec.script], exc, attempt)
        results.append(result)
        if on_result:
            on_result(result, len(results), len(specs))
    return results


def run_on_dask(specs: Sequence[RunSpec], compiled: Mapping[str, CompiledScript],
                properties: Mapping[str, Sequence[Property]], workers: int | None = None,
                scheduler: str | None = None,
                on_result: Callable[[RunResult, int, int], None] | None = None,
                on_cluster: Callable[[str], None] | None = None) -> list[RunResult]:
    """Every run on a Dask cluster: a LocalCluster of `workers` processes (one
    thread each: a run is a simulator process of its own to keep busy) or the
    scheduler at `scheduler` (tcp://HOST:PORT). `on_result(result, done, total)`
    hears of each run as it finishes, `on_cluster(text)` what was started."""
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise CompileError([Diagnostic(
            Severity.ERROR, "colc sweep runs on Dask, which is not installed",
            notes=("install colc's sweep extra: pip install 'colc[sweep]' "
                   "(or: pip install 'dask[distributed]')",), code="E1106")])
    cluster = None
    try:
        if scheduler:
            try:
                client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError) as exc:
                raise CompileError([Diagnostic(
                    Severity.ERROR, f"cannot reach the Dask scheduler {scheduler}: {exc}",
                    notes=("start one with: dask scheduler --port PORT, and workers with: "
                           "dask worker tcp://HOST:PORT",), code="E1106")])
        else:
            # the scheduler of a LocalCluster runs here and logs at INFO: every
            # worker's arrival and departure would drown the progress lines
            logging.getLogger("distributed").setLevel(logging.WARNING)
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=logging.WARNING)
            client = Client(cluster)
        with client:
            if on_cluster:
                count = len(client.scheduler_info().get("workers", {}))
                on_cluster(f"{'scheduler ' + scheduler if scheduler else 'a LocalCluster'}"
                           f" with {count} worker{'s' if count != 1 else ''}")
            return _submit_all(client, as_completed, specs, compiled, properties,
                               on_result)
    finally:
        if cluster is not None:
            cluster.close()


def _submit_all(client: Client, as_completed: type[AsCompleted], specs: Sequence[RunSpec],
                compiled: Mapping[str, CompiledScript],
                properties: Mapping[str, Sequence[Property]],
                on_result: Callable[[RunResult, int, int], None] | None) -> list[RunResult]:
    sweep = uuid.uuid4().hex[:12]           # keys of this sweep only, on a shared cluster
    held = {script: client.submit(_held, ready, key=f"colc-compiled-{index}-{sweep}",
                                  pure=False)
            for index, (script, ready) in enumerate(compiled.items())}
    # retries: a run whose simulator failed (a runner that missed its deadline on a
    # busy machine) is made again, as a serial sweep does
    futures = [client.submit(execute_run, spec, held[spec.script], properties[spec.script],
                             key=f"colc-run-{index}-{sweep}", pure=False,
                             retries=ATTEMPTS - 1)
               for index, spec in enumerate(specs)]
    from distributed import KilledWorker

    spec_of = {future.key: spec for future, spec in zip(futures, specs)}
    results = []
    for future in as_completed(futures):
        try:
            result = future.result()
        except CompileError as exc:
            spec = spec_of[future.key]
            result = unsimulated(spec, properties[spec.script], exc, ATTEMPTS)
        except KilledWorker as exc:
            # the scheduler gives up on a task whose workers died under it again
            # and again (distributed.scheduler.allowed-failures): a run that kills
            # its worker, not a worker that happened to go
            spec = spec_of[future.key]
            raise CompileError([Diagnostic(
                Severity.ERROR, f"run {spec.number} of {spec.script} was lost with every "
                f"worker that ran it ({exc})", spec.scenario_file,
                notes=(f"run it alone: {spec.replay()}",), code="E1106")]) from None
        results.append(result)
        if on_result:
            on_result(result, len(results), len(specs))
        future.release()
    return results
