"""The test suite's lanes: which tests need what, as pytest markers.

    slow       over a few seconds on a quiet machine (tests/slow_tests.txt, written
               from a measured run by tools/slow_tests.py), and the tests of a
               module not measured yet that is in one of the lanes below (a new
               module that drives a tool is kept out of the fast lane until it is
               measured); `pytest -m "not slow"` is the fast lane (README, "Tests
               and benchmarks")
    toolchain  drives a real external toolchain: avr-gcc, simavr, avrdude, the host
               C/C++ compiler, node/npm, qemu
    network    talks to a real server on loopback: mosquitto, sshd, a Dask scheduler
    realtime   waits on the wall clock (a serial line at its baud rate, a broker's
               keep-alive): its time does not shrink on a faster machine
    browser    drives the real headless Chromium

The markers are given here, by test module, rather than by a decorator on each
test, so that one table says what each part of the suite needs. A module may be
named by its path relative to tests/ or by a folder (every module below it).
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).resolve().parent

LANES = {
    "toolchain": [
        "firmware/", "fleet/", "fuzz/", "differential/", "mqtt/",
        "sim/test_sim_avr.py", "sim/test_handwritten_twins.py", "sim/test_same_behaviour.py",
        "sim/test_sim_examples.py", "sim/test_timing.py", "sim/test_fleet.py",
        "sim/test_fleet_cli.py", "sim/test_fleet_world.py", "sim/test_sim_cli.py",
        "sim/test_sim_planning.py", "sim/test_sim_teams.py",
        "sim/test_handwritten_twins_bridge.py", "sim/test_bridge_texts.py",
        "sim/test_robot_arithmetic.py", "sim/test_bridge_forms.py",
        "planning/test_goal_reader_agreement.py",
        "raspberrypi/test_pi_fleet.py", "raspberrypi/test_pi_same_behaviour.py",
        "microbit/test_microbit_firmware.py", "microbit/test_microbit_messages.py",
        "microbit/test_microbit_sim.py",
        "editor/test_textmate.py", "editor/test_vscode_extension.py",
        "editor/test_vscode_package.py", "studio/test_bundle.py",
        "studio/test_server_process.py",
        "test_arduino_names.py", "test_backend_plugins.py", "test_compat.py",
        "test_generated_code.py", "test_hostile_inputs.py", "test_migrate.py",
        "test_semantics.py", "sweep/",
        # a wheel built and installed into fresh venvs, simulated with simavr; the
        # sims of the convention checks
        "install/", "test_cli_conventions.py",
    ],
    "network": [
        "mqtt/", "fleet/", "raspberrypi/test_pi_mqtt.py", "raspberrypi/test_pi_goals.py",
        "sweep/",
        "microbit/test_microbit_messages.py", "studio/test_server_process.py",
    ],
    "realtime": [
        "mqtt/test_arduino_bridge.py", "mqtt/test_esp_host.py", "mqtt/test_network_faults.py",
        "mqtt/test_serial_noise.py", "fleet/test_fleet_monitor.py",
        "fleet/test_sim_real_broker.py",
        "microbit/test_microbit_messages.py", "raspberrypi/test_pi_goals.py",
    ],
    "browser": [
        "studio/test_browser.py", "studio/test_classroom.py", "sweep/test_report.py",
    ],
}
SLOW_LIST = HERE / "slow_tests.txt"
# the lanes of a test that needs more than Python: unmeasured, it counts as slow
TOOL_LANES = {"toolchain", "network", "realtime", "browser"}
# slow whatever a run measured: mypy's time depends on its cache (.mypy_cache), and
# a fresh clone's first run checks everything (half a minute; README)
ALWAYS_SLOW = {"architecture/test_types.py::test_mypy_finds_no_error"}


def lanes_of(path: Path) -> set[str]:
    """The lanes of the test module at `path`."""
    relative = module_name(path)
    return {lane for lane, places in LANES.items()
            if any(relative == p or (p.endswith("/") and relative.startswith(p))
                   for p in places)}


def module_name(path: Path) -> str:
    """The module's path relative to tests/, as slow_tests.txt names it."""
    return path.resolve().relative_to(HERE).as_posix()


def _sections() -> dict[str, set[str]]:
    """slow_tests.txt's sections: {"slow": node ids, "measured": modules}."""
    sections: dict[str, set[str]] = {"slow": set(), "measured": set()}
    if not SLOW_LIST.is_file():
        return sections
    current = sections["slow"]
    for line in SLOW_LIST.read_text(encoding="utf-8").splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("[") and line.endswith("]"):
            current = sections.setdefault(line[1:-1], set())
        else:
            current.add(line)
    return sections


def slow_tests() -> tuple[set[str], set[str]]:
    """(the node ids measured slow, without parameters: 'file.py::test_name', every
    parametrisation of a slow test counts as slow; the modules that were measured)."""
    sections = _sections()
    return sections["slow"], sections["measured"]


def is_slow(node: str, lanes: set[str], slow: set[str], measured: set[str]) -> bool:
    """Whether the test with node id `node` (relative to tests/, no parameters) is in
    the slow lane: measured so, or in a module not measured yet that needs a tool."""
    if node in slow or node in ALWAYS_SLOW:
        return True
    return bool(measured) and node.split("::")[0] not in measured and bool(lanes & TOOL_LANES)


def unmeasured_modules() -> list[str]:
    """The test modules below tests/ that slow_tests.txt has not measured (none when
    it lists no measured modules at all)."""
    _, measured = slow_tests()
    if not measured:
        return []
    return sorted(name for name in (module_name(p) for p in HERE.rglob("test_*.py"))
                  if name not in measured and "fixtures/" not in name)
