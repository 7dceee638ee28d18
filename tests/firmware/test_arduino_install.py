"""Beyond Debian: the Arduino core, avr-gcc and avrdude found where an Arduino IDE 2 or
arduino-cli installs them (an Arduino data folder, docs/getting-started.md), with
none of them on PATH.

The installation is made here by relocating Debian's own core, compiler and avrdude
into that layout (hard links, so nothing large is copied):

    DATA/packages/arduino/hardware/avr/1.8.6/             the core
    DATA/packages/arduino/tools/avr-gcc/5.4.0-relocated/  bin/, lib/gcc/avr, lib/avr
    DATA/packages/arduino/tools/avrdude/7.1-relocated/    bin/avrdude, etc/avrdude.conf

gcc finds its own parts relative to the driver, so the relocated compiler really
compiles from there; the fake bootloader (fake_stk500.py) stands in for a board."""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest
from fake_stk500 import FakeBootloader
from firmware_testing import read_hex

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from colc_testing import run_colc  # noqa: E402

MYSCRIPT = ROOT / "examples" / "MyScript.commonlang"
DEBIAN_CORE = Path("/usr/share/arduino/hardware/arduino/avr")
HEX = Path("ArduinoShieldBot/MyScriptShieldBot1/MyScriptShieldBot1.ino.hex")


def _link_or_copy(source, destination):
    try:
        os.link(source, destination)
    except OSError:                     # another file system: a real copy
        shutil.copy2(source, destination)


def _relocate(source: Path, destination: Path):
    shutil.copytree(source, destination, symlinks=True, copy_function=_link_or_copy)


@pytest.fixture(scope="module")
def arduino_data(tmp_path_factory):
    for needed in (DEBIAN_CORE, Path("/usr/lib/gcc/avr"), Path("/usr/lib/avr"),
                   Path("/usr/bin/avrdude")):
        assert needed.exists(), f"{needed}: tests/install-toolchain.sh installs it"
    data = tmp_path_factory.mktemp("arduino15")
    packages = data / "packages" / "arduino"
    _relocate(DEBIAN_CORE, packages / "hardware" / "avr" / "1.8.6")
    gcc = packages / "tools" / "avr-gcc" / "5.4.0-relocated"
    (gcc / "bin").mkdir(parents=True)
    for tool in Path("/usr/bin").glob("avr-*"):
        if tool.is_symlink():           # avr-objcopy -> ../lib/avr/bin/objcopy
            (gcc / "bin" / tool.name).symlink_to(os.readlink(tool))
        else:
            _link_or_copy(tool, gcc / "bin" / tool.name)
    _relocate(Path("/usr/lib/gcc/avr"), gcc / "lib" / "gcc" / "avr")
    _relocate(Path("/usr/lib/avr"), gcc / "lib" / "avr")
    avrdude = packages / "tools" / "avrdude" / "7.1-relocated"
    (avrdude / "bin").mkdir(parents=True)
    (avrdude / "etc").mkdir()
    _link_or_copy(Path("/usr/bin/avrdude"), avrdude / "bin" / "avrdude")
    shutil.copy(Path("/etc/avrdude.conf"), avrdude / "etc" / "avrdude.conf")
    return data


@pytest.fixture
def no_avr_tools_on_path(tmp_path):
    """A PATH with colc and nothing of the AVR toolchain (Debian's is in /usr/bin)."""
    empty = tmp_path / "bin"
    empty.mkdir()
    path = f"{Path(sys.executable).parent}{os.pathsep}{empty}"
    assert shutil.which("avr-gcc", path=path) is None
    assert shutil.which("avrdude", path=path) is None
    return {"PATH": path, "XDG_CACHE_HOME": str(tmp_path / "cache")}


def test_the_relocated_compiler_uses_its_own_parts(arduino_data):
    """(gcc would fall back to its configured /usr/lib/gcc/avr: the relocated tree
    must come first, or the tests below would prove nothing.)"""
    import subprocess

    gcc = arduino_data / "packages/arduino/tools/avr-gcc/5.4.0-relocated/bin/avr-gcc"
    for query in ("-print-prog-name=cc1", "-print-file-name=libc.a",
                  "-print-prog-name=ld"):
        found = subprocess.run([str(gcc), query], capture_output=True, text=True,
                               check=True).stdout.strip()
        assert Path(found).resolve().is_relative_to(arduino_data.resolve()), (query, found)


def test_a_relocated_core_and_compiler_build_the_same_firmware(arduino_data,
                                                                no_avr_tools_on_path,
                                                                tmp_path):
    relocated = run_colc("build", MYSCRIPT, "--compile", "--arduino-core", arduino_data,
                         "-o", tmp_path / "relocated", env=no_avr_tools_on_path, timeout=300)
    assert relocated.returncode == 0, relocated.stderr
    assert "Sketch uses" in relocated.stdout
    debian = run_colc("build", MYSCRIPT, "--compile", "-o", tmp_path / "debian",
                      env={"XDG_CACHE_HOME": str(tmp_path / "cache-debian")}, timeout=300)
    assert debian.returncode == 0, debian.stderr
    # the same compiler and core, moved: byte for byte the same firmware
    assert (tmp_path / "relocated" / HEX).read_bytes() == (tmp_path / "debian" / HEX).read_bytes()


def test_the_core_is_found_through_colc_arduino_dir_too(arduino_data, no_avr_tools_on_path):
    done = run_colc("boards", env={**no_avr_tools_on_path, "COLC_ARDUINO_DIR": str(arduino_data)})
    assert done.returncode == 0, done.stderr
    core = arduino_data / "packages" / "arduino" / "hardware" / "avr" / "1.8.6"
    assert done.stdout.splitlines()[-1] == f"core: {core.resolve()}"


def test_flash_uses_the_avrdude_installed_with_the_core(arduino_data, no_avr_tools_on_path,
                                                        tmp_path):
    with FakeBootloader() as fake:
        done = run_colc("flash", MYSCRIPT, "--target", "ShieldBot1", "-o", tmp_path,
                        "--arduino-core", arduino_data, "-p", fake.address,
                        env=no_avr_tools_on_path, timeout=300)
    assert done.returncode == 0, done.stderr
    image = read_hex(tmp_path / HEX)
    assert bytes(fake.flash[:len(image)]) == image


def test_a_core_without_its_compiler_says_what_is_missing(arduino_data, no_avr_tools_on_path,
                                                          tmp_path):
    core_only = tmp_path / "ide"
    _relocate(arduino_data / "packages" / "arduino" / "hardware" / "avr" / "1.8.6",
              core_only / "hardware" / "arduino" / "avr")
    env = {**no_avr_tools_on_path, "HOME": str(tmp_path / "home")}   # no ~/.arduino15
    done = run_colc("build", MYSCRIPT, "--compile", "--arduino-core", core_only,
                    "-o", tmp_path / "out", env=env, timeout=120)
    assert done.returncode == 1
    assert "error[E0803]: avr-gcc, avr-g++, avr-gcc-ar, avr-objcopy, avr-size not found on " \
        "PATH" in done.stderr
    assert "Traceback" not in done.stderr and not (tmp_path / "out").exists()


def test_an_ide_1_folder_brings_its_own_compiler(arduino_data, no_avr_tools_on_path,
                                                  tmp_path):
    """Arduino IDE 1.x: the core in hardware/arduino/avr, the compiler in
    hardware/tools/avr/bin."""
    ide = tmp_path / "arduino-1.8.19"
    _relocate(arduino_data / "packages" / "arduino" / "hardware" / "avr" / "1.8.6",
              ide / "hardware" / "arduino" / "avr")
    _relocate(arduino_data / "packages" / "arduino" / "tools" / "avr-gcc" / "5.4.0-relocated",
              ide / "hardware" / "tools" / "avr")
    done = run_colc("build", MYSCRIPT, "--compile", "--arduino-core", ide,
                    "-o", tmp_path / "out", env=no_avr_tools_on_path, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "out" / HEX).is_file()
