"""The core cache: built once, reused, rebuilt when its inputs change, written atomically."""

from __future__ import annotations

import dataclasses
import os
import threading

from firmware_testing import BLINK

from commonlang.platforms.arduino import board_profile, compile_sketch
from commonlang.platforms.arduino.firmware.build_flags import build_flags
from commonlang.platforms.arduino.firmware.core_cache import cache_root, core_build, core_key
from commonlang.platforms.arduino.firmware.avr_toolchain import avr_toolchain


def entries(cache):
    return sorted(p.name for p in (cache / "core").iterdir() if not p.name.startswith("."))


def test_second_compile_reuses_the_core(make_sketch, tmp_path):
    cache = tmp_path / "cache"
    folder = make_sketch("Blink", BLINK)
    first = compile_sketch(folder, cache_dir=cache)
    archive = next((cache / "core").glob("uno-*/core.a"))
    stat = archive.stat()
    second = compile_sketch(folder, cache_dir=cache)
    assert first.core_built is True and second.core_built is False
    assert archive.stat().st_mtime_ns == stat.st_mtime_ns and archive.stat().st_ino == stat.st_ino
    assert len(entries(cache)) == 1
    assert first.hex.read_bytes() == second.hex.read_bytes()


def test_changed_flags_or_board_build_a_new_core(make_sketch, tmp_path):
    cache = tmp_path / "cache"
    folder = make_sketch("Blink", BLINK)
    compile_sketch(folder, cache_dir=cache)
    flagged = compile_sketch(folder, cache_dir=cache, extra_flags=["-DSERIAL_RX_BUFFER_SIZE=16"])
    assert flagged.core_built is True
    nano = compile_sketch(folder, "nano", cache_dir=cache)
    assert nano.core_built is True
    assert len(entries(cache)) == 3
    again = compile_sketch(folder, cache_dir=cache, extra_flags=["-DSERIAL_RX_BUFFER_SIZE=16"])
    assert again.core_built is False


def test_key_follows_compiler_identity_and_core_files(tmp_path):
    profile = board_profile("uno")
    tools = avr_toolchain()
    flags = build_flags(profile, tools.major_version)
    key = core_key(profile, flags, tools)
    assert core_key(profile, flags, tools) == key
    other_compiler = dataclasses.replace(tools, identity="avr-gcc 7.3.0")
    assert core_key(profile, flags, other_compiler) != key
    # A core in another folder (same files) is another key too.
    moved = dataclasses.replace(profile, platform=tmp_path)
    assert core_key(moved, flags, tools) != key


def test_concurrent_builds_of_one_entry_leave_one_complete_entry(tmp_path):
    cache = tmp_path / "cache"
    profile = board_profile("uno")
    tools = avr_toolchain()
    flags = build_flags(profile, tools.major_version)
    results, failures = [], []

    def build():
        try:
            results.append(core_build(profile, flags, tools, cache))
        except Exception as exc:  # noqa: BLE001 - the assertion below reports it
            failures.append(exc)

    threads = [threading.Thread(target=build) for _ in range(3)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert failures == []
    assert len({r.archive for r in results}) == 1 and results[0].archive.is_file()
    # No half-built scratch folders are left behind.
    assert entries(cache) == [results[0].folder.name]


def test_cache_location_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_root() == tmp_path / "xdg" / "colc"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/ignored")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache_root() == tmp_path / "home" / ".cache" / "colc"
    assert cache_root(tmp_path / "given") == tmp_path / "given"


def test_abandoned_scratch_folders_are_removed(make_sketch, tmp_path):
    cache = tmp_path / "cache"
    old = cache / "core" / ".uno-abc.killed"
    recent = cache / "core" / ".uno-abc.running"
    old.mkdir(parents=True)
    recent.mkdir()
    os.utime(old, (0, 0))
    compile_sketch(make_sketch("Blink", BLINK), cache_dir=cache)
    assert not old.exists() and recent.exists()
