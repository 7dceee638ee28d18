"""Issue 26's budget, kept: the firmware colc generates for an example is at most
1.05x the flash and the RAM of its hand-written twin in bench/handwritten/ (the
pairs bench/bench_firmware.py compares; tests/sim/test_handwritten_twins*.py show
that each pair behaves the same), Relay's Shield-Bot part among them (1.042x its
flash, docs/runtime.md).

And what a program does not use is not in it: a program that talks but does not
log has no dropped-output report (the bridge's lines are the protocol's), one that
logs has one, and neither links the core's Print machinery for Log."""

from __future__ import annotations

import subprocess

import pytest
from colc_testing import ROOT

from commonlang.driver import CompileOptions, build
from commonlang.platforms.arduino import compile_sketch

BUDGET = 1.05
# example -> (its ShieldBot1 sketch, its twin)
PAIRS = {"MyScript": ("MyScriptShieldBot1", "MyScriptByHand"),
         "BumpCounter": ("BumpCounterShieldBot1", "BumpCounterByHand"),
         "Patrol": ("PatrolShieldBot1", "PatrolByHand"),
         "Messages": ("FollowerShieldBot1", "MessagesByHand"),
         # (its team program: the sends go as their pieces, the queue keeps forms)
         "Relay": ("Relay_ShieldBot1ShieldBot1", "RelayByHand")}


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """example -> the FirmwareResult of its ShieldBot1 sketch (built once)."""
    out = tmp_path_factory.mktemp("twin-budget")
    cache = out / "core"
    results = {}
    for example, (sketch, _) in PAIRS.items():
        build(ROOT / "examples" / f"{example}.commonlang", out, CompileOptions(only="ShieldBot1"))
        results[example] = compile_sketch(out / "ArduinoShieldBot" / sketch, cache_dir=cache)
    return results


@pytest.mark.parametrize("example", PAIRS)
def test_generated_firmware_is_within_the_budget_of_its_twin(example, generated, handwritten,
                                                             core_cache):
    gen = generated[example]
    twin = compile_sketch(handwritten(PAIRS[example][1]), cache_dir=core_cache)
    assert gen.flash_used <= BUDGET * twin.flash_used, (gen.flash_used, twin.flash_used)
    assert gen.ram_used <= BUDGET * twin.ram_used, (gen.ram_used, twin.ram_used)


def symbols(elf) -> str:
    return subprocess.run(["avr-nm", "-C", str(elf)], capture_output=True, text=True,
                          check=True).stdout


def test_only_a_program_that_logs_reports_dropped_output(generated):
    follower, bumps = generated["Messages"], generated["BumpCounter"]
    assert b"serial output too fast" not in follower.elf.read_bytes()
    assert "serialDrain" not in symbols(follower.elf)
    assert b"serial output too fast" in bumps.elf.read_bytes()


def test_log_prints_without_the_core_print_class(generated):
    names = symbols(generated["BumpCounter"].elf)
    assert "SerialRing::write" in names
    assert "vtable for" not in names and "Print::" not in names
