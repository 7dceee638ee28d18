"""colc sim: run the real generated programs of a script against a scenario.

    simulator   the flow: compile with trace=True, check, run every target
    scenario    scenario files (TOML): inputs over time, duration, start pose
    robot_model the <simulation> sections of robot kind and configuration files
    arduino     sketch -> firmware (real core) -> simavr, through avr.py and
                avr_harness.c (built with the system C compiler, cached)
    ev3 / ev3_runner   the Python program on python-ev3dev2, fake sysfs, virtual clock
    trace       event lines `t_ms source name detail`, metamethod calls
    compare     the call sequences of several targets, first divergence as a diff
    drive_model wheel speeds -> path; plot draws it (matplotlib, optional)

Nothing here prints; failures are commonlang.diagnostics.CompileError.
"""

# Imported on first use: ev3_runner runs as `python -m commonlang.platforms.ev3dev.runner`
# in every EV3 simulation and needs none of the compiler.
_EXPORTS = {"Agreement": "compare", "Divergence": "compare", "compare_runs": "compare",
            "load_scenario": "scenario", "parse_duration": "scenario", "SimRun": "simulator",
            "plan": "simulator", "run": "simulator", "simulate": "simulator"}
__all__ = ["Agreement", "Divergence", "SimRun", "compare_runs", "load_scenario",
           "parse_duration", "plan", "run", "simulate"]


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'commonlang.sim' has no attribute '{name}'")
    import importlib

    return getattr(importlib.import_module(f"commonlang.sim.{_EXPORTS[name]}"), name)
