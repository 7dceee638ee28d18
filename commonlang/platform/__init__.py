"""The plug-in SDK: everything a platform may build on, and nothing else of colc.

A platform (colc's own `commonlang.platforms.arduino` and `.ev3dev`, the Raspberry
Pi plug-in, any package installed with pip) brings robot files, a target folder, a
deployer and a simulator, registers them at colc's entry points (docs/plugins.md),
and imports only this package and its modules. What is here is kept stable within
a major SDK_VERSION; anything else of colc may change without notice.

    errors          firmware_error (the one way to fail), UsageError
    diagnostics     CompileError, Diagnostic, Severity: what a failure holds
    cache           cache_root: colc's cache folder
    deployer        the Deployer protocol: Deployer, Option, Deployed, DeployUsageError
    ssh             SshDeployer and the scp/ssh deployment behind it (ssh.deploy),
                    ssh failures explained (ssh.failures)
    toolchain       find_tools, run_tool, tool_environment, install_hint
    simulator       the Simulator protocol: Simulator, FleetMember, Lockstep,
                    ProgramFailed; input_events, program_event, finished
    sim_robot       the robot a simulator runs: SimRobot, SimInput, Wheel, raw_value
    trace           trace events (Event) and their text
    drive_model     wheel speeds: motor_speeds, pwm_speeds, servo_speed
    python_runner   the child-process runner of Python programs on a virtual clock
                    (runs without the compiler: imports nothing of it)
    paho_standin    the program's paho-mqtt inside a simulated fleet
    runner_member   RunnerFleetMember: a runner child process in a fleet's lockstep
    serial_line     the serial line protocol of boards behind `colc bridge`
    bridge          Bridge: that line to an MQTT broker; parse_broker
    textx           target_generator: a target's `textx generate` generator
    backend         a language: Backend, the Writer base, the IR (ir) it writes from;
                    colc's Python back end and writer to extend (since 1.1)
    options         the command-line options every command spells alike (durations
                    with units, -p/--port, --baud; docs/cli.md)
    extras          require: an optional dependency, or one line naming the extra
                    that brings it (MissingExtra)

Import the module you need (`from commonlang.platform.simulator import Simulator`);
the names below are also importable from this package itself, loaded on first use
so that a runner child process stays free of the compiler.
"""

SDK_VERSION = "1.1"

_EXPORTS = {
    "firmware_error": "errors", "UsageError": "errors",
    "CompileError": "diagnostics", "Diagnostic": "diagnostics", "Severity": "diagnostics",
    "cache_root": "cache", "Bridge": "bridge", "parse_broker": "bridge",
    "Deployer": "deployer", "Deployed": "deployer", "Option": "deployer",
    "DeployUsageError": "deployer",
    "SshDeployer": "ssh.deployer", "SSH_OPTIONS": "ssh.deployer",
    "find_tools": "toolchain", "run_tool": "toolchain", "tool_environment": "toolchain",
    "install_hint": "toolchain",
    "Simulator": "simulator", "FleetMember": "simulator", "Lockstep": "simulator",
    "ProgramFailed": "simulator", "input_events": "simulator",
    "program_event": "simulator", "finished": "simulator",
    "SimRobot": "sim_robot", "SimInput": "sim_robot", "Wheel": "sim_robot",
    "raw_value": "sim_robot",
    "Event": "trace",
    "motor_speeds": "drive_model", "pwm_speeds": "drive_model", "servo_speed": "drive_model",
    "RunnerFleetMember": "runner_member",
    "target_generator": "textx", "Backend": "backend", "Writer": "backend",
    "PythonBackend": "backend", "PythonWriter": "backend",
    "require": "extras", "MissingExtra": "extras",
}
__all__ = ["SDK_VERSION", *sorted(_EXPORTS)]


def __getattr__(name: str) -> object:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'commonlang.platform' has no attribute '{name}'")
    import importlib

    return getattr(importlib.import_module(f"commonlang.platform.{_EXPORTS[name]}"), name)
