"""The micro:bit's real MicroPython firmware in QEMU (`qemu-system-arm -M microbit`,
Debian's firmware-microbit-micropython): `colc sim` runs the generated program on
it, fed over the emulated UART, and it agrees with the EV3 and the Shield-Bot and
with the fast CPython simulator; `colc flash` writes a .hex that QEMU boots and
runs; the RAM estimate of `colc build` holds on the firmware from both sides.

The one stand-in: the buggy's motor driver (an I2C chip) and its sensors, which
QEMU does not emulate, observed at the program's call into them
(colc_microbit/board/colc_trace.py and colc_part.py, on the firmware)."""

from __future__ import annotations

import os
import re
import select
import subprocess
import time

import pytest
from colc_testing import run_colc
from microbit_testing import HAVE_QEMU, SCENARIOS, agreeing, with_the_microbit
from test_microbit_library import big_script


@pytest.fixture(autouse=True)
def _need_qemu():
    # a missing emulator fails, as a missing avr-gcc does: a skip would hide a lost
    # install step
    if not HAVE_QEMU:
        pytest.fail("qemu-system-arm and firmware-microbit-micropython are not installed "
                    "(tests/install-toolchain.sh installs them)")

LOGS = """\
script Hello targets (MicrobitMaqueen, Maqueen1) {
    int n = 0;
    void loop() {
        n++;
        Log("hello " + n);
        Delay(100);
    }
}
metamethodscollection {
    meta void Log(string text);
    meta void Delay(int time);
}
"""


def boot(image, until, timeout_s=30.0) -> str:
    """What the firmware image says on its UART until a line matches `until` (or
    the REPL comes back); QEMU stops then."""
    qemu = subprocess.Popen(["qemu-system-arm", "-M", "microbit", "-device",
                             f"loader,file={image}", "-nographic", "-serial", "stdio",
                             "-monitor", "none", "-icount", "shift=6,sleep=off"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT)
    said, deadline = b"", time.monotonic() + timeout_s
    try:
        while not re.search(until, said.decode("utf-8", "replace").replace("\r\n", "\n")) \
                and b">>> " not in said:
            assert time.monotonic() < deadline, said[-500:]
            ready, _, _ = select.select([qemu.stdout], [], [], 0.5)
            if ready:
                said += os.read(qemu.stdout.fileno(), 4096)
    finally:
        qemu.kill()
        qemu.wait()
    return said.decode("utf-8", "replace").replace("\r\n", "\n")


@pytest.mark.parametrize("example, scenario, seconds", [("MyScript", "whisker", 5),
                                                        ("Patrol", "obstacle", 6),
                                                        ("BumpCounter", "bumps", 5)])
def test_the_examples_on_the_firmware_agree_with_the_ev3_and_the_shieldbot(
        microbit_env, tmp_path, example, scenario, seconds):
    # the tracing builds of Patrol and BumpCounter load in pieces (program_pieces.py):
    # as one main.py the firmware's compiler ran out of heap before their first line
    script = with_the_microbit(example, tmp_path)
    done = run_colc("sim", script, "--compare", "--scenario", SCENARIOS / f"{scenario}.toml",
                    env=microbit_env, timeout=240)
    assert done.returncode == 0, done.stdout + done.stderr
    summary = f"colc sim: Maqueen1 (MicrobitMaqueen): {seconds}.000 s simulated"
    assert summary in done.stdout
    assert done.stdout.split(summary)[1].split("\n")[0].endswith("ended by time")
    assert len(agreeing(done.stdout)) == 1        # with the first target
    assert " differ " not in done.stdout


def calls(trace):
    """(t_ms, name, arguments) of every metamethod call of a trace file."""
    found = []
    for line in trace.read_text().splitlines()[1:]:
        fields = line.split(" ", 3)
        if len(fields) >= 3 and fields[1] == "meta":
            found.append((float(fields[0]), fields[2], fields[3] if len(fields) > 3 else ""))
    return found


def test_the_firmware_and_the_cpython_simulator_agree(microbit_env, tmp_path):
    script = with_the_microbit("MyScript", tmp_path)
    runs = {}
    for simulator in ("qemu", "python"):
        trace = tmp_path / f"{simulator}.trace"
        done = run_colc("sim", script, "--target", "Maqueen1", "--scenario",
                        SCENARIOS / "whisker.toml", "--trace", trace, timeout=240,
                        env=dict(microbit_env, COLC_MICROBIT_SIMULATOR=simulator))
        assert done.returncode == 0, done.stderr
        runs[simulator] = calls(trace)
    firmware, cpython = runs["qemu"], runs["python"]
    assert len(firmware) > 100 and abs(len(firmware) - len(cpython)) <= 3
    # the same calls in the same order (the bump backs the robot away on both), at
    # times within --compare's drift tolerance (10 ms + 2 %)
    for (t_a, name_a, args_a), (t_b, name_b, args_b) in zip(firmware, cpython):
        assert (name_a, args_a) == (name_b, args_b)
        assert abs(t_a - t_b) <= 10 + 0.02 * max(t_a, t_b), (t_a, t_b, name_a)
    assert ("MoveBackward", "500") in [(n, a) for _, n, a in firmware]


def test_flash_writes_a_hex_that_the_firmware_boots_and_runs(microbit_env, tmp_path):
    (tmp_path / "Hello.commonlang").write_text(LOGS)
    image = tmp_path / "hello.hex"
    done = run_colc("flash", tmp_path / "Hello.commonlang", "--target", "Maqueen1",
                    "--drive", image, cwd=tmp_path, env=microbit_env)
    assert done.returncode == 0, done.stderr
    assert f"colc: wrote {image}" in done.stdout + done.stderr
    said = boot(image, r"hello 3\n")
    # main.py runs at power-on, before the REPL's banner
    assert re.search(r"hello 1\nhello 2\nhello 3\n", said), said


def test_flash_without_a_drive_says_so(microbit_env, tmp_path):
    (tmp_path / "Hello.commonlang").write_text(LOGS)
    done = run_colc("flash", tmp_path / "Hello.commonlang", "--target", "Maqueen1",
                    cwd=tmp_path, env=microbit_env)
    assert done.returncode == 2
    assert "Maqueen1: no micro:bit drive is mounted (a micro:bit plugged in by USB shows a " \
           "drive called MICROBIT)" in done.stderr
    done = run_colc("flash", tmp_path / "Hello.commonlang", "--target", "Maqueen1",
                    "--drive", tmp_path / "nowhere" / "x.hex", cwd=tmp_path, env=microbit_env)
    assert done.returncode == 1
    assert "the folder" in done.stderr and "does not exist" in done.stderr


def test_the_ram_estimate_holds_on_the_firmware(microbit_env, tmp_path):
    # the largest script the build lets through loads and runs on the firmware; the
    # same program grown by a third of its size (which the build refuses) does not
    fits = None
    for logs in range(150, 40, -10):
        (tmp_path / "Big.commonlang").write_text(big_script(logs))
        done = run_colc("flash", tmp_path / "Big.commonlang", "--target", "Maqueen1",
                        "--drive", tmp_path / "big.hex", cwd=tmp_path, env=microbit_env)
        if done.returncode == 0:
            fits = logs
            break
        assert "bytes of RAM to load" in done.stderr, done.stderr
    assert fits is not None
    said = boot(tmp_path / "big.hex", rf"line {fits - 1} of a long start-up\n")
    assert "MemoryError" not in said and f"line {fits - 1} of" in said
    program = (tmp_path / "build" / "MicrobitMaqueen" / "BigMaqueen1.py").read_text()
    first = program.index('    Log("line 0 of')
    more = "".join(f'    Log("line {n} of a long start-up")\n'
                   for n in range(fits, fits + fits // 3))
    grown = program[:first] + more + program[first:]
    grown_hex = tmp_path / "grown.hex"
    write_hex(microbit_env, grown, grown_hex)
    said = boot(grown_hex, r"MemoryError")
    assert "MemoryError" in said


def write_hex(env, program, image):
    """The .hex of a program text, by the plug-in's own hex writer (the build would
    refuse the program)."""
    code = ("import sys, pathlib\nfrom colc_microbit.hex_image import program_hex\n"
            "from colc_microbit.qemu_board import firmware_path\n"
            "pathlib.Path(sys.argv[2]).write_text(program_hex(firmware_path(), "
            "pathlib.Path(sys.argv[1]).read_text()))\n")
    source = image.with_suffix(".py")
    source.write_text(program)
    done = subprocess.run([os.sys.executable, "-c", code, str(source), str(image)],
                          env=dict(os.environ, **env), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_a_tracing_build_too_big_for_the_stand_in_says_what_to_do(microbit_env, tmp_path):
    # a program that fits the micro:bit (colc flash's .hex runs it) but whose tracing
    # build and the stand-in together do not: a setup of 90 logs is one function,
    # one piece too big for what the stand-in leaves of the heap; the run says so
    script = tmp_path / "Big.commonlang"
    script.write_text(big_script(90))
    done = run_colc("sim", script, "--target", "Maqueen1", "--duration", "1s",
                    env=microbit_env, timeout=120)
    assert done.returncode == 1
    assert re.search(r"BigMaqueen1\.py:\d+: error(\[E\d+\])?: the micro:bit program "
                     r"stopped at 0 ms of simulated time: MemoryError", done.stderr), done.stderr
    assert "note: run it on CPython instead: COLC_MICROBIT_SIMULATOR=python colc sim" \
        in done.stderr
    assert "Traceback" not in done.stderr
    image = tmp_path / "big.hex"
    done = run_colc("flash", script, "--target", "Maqueen1", "--drive", image, cwd=tmp_path,
                    env=microbit_env)
    assert done.returncode == 0, done.stderr
    # on the firmware, the program alone runs: its last start-up line, no error
    said = boot(image, r"line 89 of a long start-up\n")
    assert "line 89 of" in said and "Error" not in said, said


def test_flash_takes_a_drive_or_a_serial_port_not_both(microbit_env, tmp_path):
    script = with_the_microbit("MyScript", tmp_path)
    done = run_colc("flash", script, "--target", "Maqueen1", "--drive", tmp_path / "x.hex",
                    "--serial", "/dev/ttyACM0", cwd=tmp_path, env=microbit_env)
    assert done.returncode == 2
    assert "give --drive or --serial, not both" in done.stderr
    assert not (tmp_path / "x.hex").exists()
