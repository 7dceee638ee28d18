"""colc sweep: one behaviour against a family of scenarios, on Dask when asked.

    sweep_file    the SWEEP.toml: base scenario, parameters, properties, runs
    parameters    what a parameter sets in a scenario and how it is drawn
    scenario_toml a run's scenario written back as TOML (the file `colc sim` replays)
    properties    what is checked on each run's trace, and the line that decided it
    runs          the runs of a sweep and one run on colc's own simulator functions
    dask_runner   the runs on a dask.distributed cluster (local or given)
    results       the CSV and JSON tables, one row per run
    plots         the report's plots, inline SVG
    report        the static HTML report

Only commonlang/cli/sweep.py prints; everything here raises CompileError.
"""
