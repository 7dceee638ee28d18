"""The micro:bit robot, installed from outside colc (plugins/colc-microbit): `colc
robots`, `colc doc` and `colc new` know it; `colc build` writes MicroPython held to
what the firmware has, as the target declares it: the language level (no
f-strings), the modules, the RAM (a program too big is refused with the figures
before anything is written); and colc's own package names no micro:bit."""

from __future__ import annotations

import ast
import re

from colc_testing import ROOT, run_colc
from microbit_testing import PLUGIN, with_the_microbit

KIND = PLUGIN / "colc_microbit" / "robots" / "MicrobitMaqueen.xml"

DRIVE = """\
script Drive targets (MicrobitMaqueen, Maqueen1) {
    void loop() {
        ReadSensors();
        if (Touching()) { Log("touched"); }
        MoveForward(100);
    }
}
metamethodscollection {
    meta void ReadSensors();
    meta boolean Touching();
    meta void MoveForward(int time);
    meta void Log(string text);
}
"""


def test_nothing_in_commonlang_names_the_microbit():
    named = []
    for path in sorted((ROOT / "commonlang").rglob("*")):
        if path.is_file() and path.suffix in (".py", ".toml", ".jinja", ".xml", ".txt", ".c"):
            for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                if re.search(r"microbit|micro:bit", line, re.IGNORECASE):
                    named.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert named == []


def test_robots_lists_the_maqueen_with_its_package(microbit_env):
    done = run_colc("robots", env=microbit_env)
    assert done.returncode == 0, done.stderr
    assert "robot kind MicrobitMaqueen  (target micropython_microbit; from " \
           "colc_microbit.robots)" in done.stdout
    assert "robot configuration Maqueen1  (of MicrobitMaqueen; from colc_microbit.robots)" \
        in done.stdout
    for signature in ("void MoveForward(int time)", "boolean OnLine()", "int Distance()",
                      "void RadioSend(string message)", "boolean GoTo(int origin, int destination)"):
        assert signature in done.stdout


def test_build_writes_micropython_of_the_firmwares_language(microbit_env, tmp_path):
    (tmp_path / "Drive.commonlang").write_text(DRIVE)
    done = run_colc("build", tmp_path / "Drive.commonlang", "-o", tmp_path / "out",
                    env=microbit_env)
    assert done.returncode == 0, done.stderr
    text = (tmp_path / "out" / "MicrobitMaqueen" / "DriveMaqueen1.py").read_text()
    tree = ast.parse(text, feature_version=(3, 4))
    imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)} | \
        {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    assert imported == {"microbit", "utime"}
    assert not any(isinstance(n, ast.JoinedStr) for n in ast.walk(tree))
    # only what the program's robot code uses of the configuration: RAM is scarce
    assert "MOTOR_DRIVER_ADDRESS = 16\n" in text and "RADIO_GROUP" not in text
    assert "colc_trace" not in text          # the tracing build's, not this one's


def test_an_fstring_in_robot_code_is_refused_where_it_is(microbit_env, tmp_path):
    (tmp_path / "Drive.commonlang").write_text(DRIVE)
    kind = KIND.read_text().replace("<body>print(text)</body>",
                                    '<body>print(f"{text}")</body>')
    (tmp_path / "MicrobitMaqueen.xml").write_text(kind)
    done = run_colc("build", tmp_path / "Drive.commonlang", "-o", tmp_path / "out",
                    env=microbit_env)
    assert done.returncode == 1
    # at the robot file's line, which the program's line came from
    line = next(n for n, text in enumerate(kind.splitlines(), 1) if 'print(f"' in text)
    match = re.search(rf"^\S*MicrobitMaqueen\.xml:{line}:\d+: error\[E0418\]: "
                      r"MicroPython 1\.9\.2 .* "
                      r"cannot run this: Format strings are only supported in Python 3\.6",
                      done.stderr, re.MULTILINE)
    assert match, done.stderr
    assert re.search(r"note: in the program colc writes, DriveMaqueen1\.py:\d+", done.stderr)
    assert "Traceback" not in done.stderr
    assert not (tmp_path / "out").exists()


def test_a_module_the_firmware_lacks_is_refused(microbit_env, tmp_path):
    (tmp_path / "Drive.commonlang").write_text(DRIVE)
    kind = KIND.read_text().replace("<import>radio</import>", "<import>time</import>")
    kind = kind.replace("<body>print(text)</body>", "<body>print(time.time(), text)</body>")
    (tmp_path / "MicrobitMaqueen.xml").write_text(kind)
    done = run_colc("build", tmp_path / "Drive.commonlang", "-o", tmp_path / "out",
                    env=microbit_env)
    assert done.returncode == 1
    assert re.search(r"DriveMaqueen1\.py:\d+:1: error\[E0419\]: the module 'time' is not part of "
                     r"MicroPython 1\.9\.2", done.stderr), done.stderr
    assert "note: the firmware has: antigravity, array" in done.stderr


def big_script(logs: int) -> str:
    """A script whose setup logs `logs` distinct lines: a program of any size."""
    lines = "\n".join(f'        Log("line {n} of a long start-up");' for n in range(logs))
    return ("script Big targets (MicrobitMaqueen, Maqueen1) {\n    void setup() {\n"
            f"{lines}\n    }}\n    void loop() {{ Delay(1000); }}\n}}\n"
            "metamethodscollection {\n    meta void Log(string text);\n"
            "    meta void Delay(int time);\n}\n")


def test_a_program_too_big_for_the_ram_is_refused_with_the_figures(microbit_env, tmp_path):
    (tmp_path / "Big.commonlang").write_text(big_script(250))
    done = run_colc("build", tmp_path / "Big.commonlang", "-o", tmp_path / "out",
                    env=microbit_env)
    assert done.returncode == 1
    match = re.search(r"BigMaqueen1\.py: error\[E0808\]: the program needs about (\d+) bytes "
                      r"of RAM "
                      r"to load \((\d+) tokens\), and MicroPython 1\.9\.2 for the BBC micro:bit "
                      r"v1 \(nRF51822\) has 9280 bytes free for it \(10048 bytes of heap in 16 "
                      r"KB of RAM, less 768 the firmware takes before main\.py\)", done.stderr)
    assert match, done.stderr
    assert int(match.group(1)) > 9280
    assert "MemoryError before its first line" in done.stderr
    assert not (tmp_path / "out").exists()      # refused before writing


def test_the_examples_build_for_the_microbit_but_delivery_is_too_big(microbit_env, tmp_path):
    for example in ("MyScript", "Patrol", "BumpCounter"):
        script = with_the_microbit(example, tmp_path)
        done = run_colc("build", script, "-o", tmp_path / "out", env=microbit_env)
        assert done.returncode == 0, done.stderr
    assert len(list((tmp_path / "out" / "MicrobitMaqueen").glob("*.py"))) == 3
    # the Maqueen has the goal actions, but Delivery's program (its plans and the
    # replanning on the robot) is some four times what the micro:bit's RAM takes
    done = run_colc("build", with_the_microbit("Delivery", tmp_path), "-o", tmp_path / "out",
                    env=microbit_env)
    assert done.returncode == 1
    assert re.search(r"DeliveryMaqueen1\.py: error\[E0808\]: "
                     r"the program needs about \d{5} bytes of "
                     r"RAM to load", done.stderr), done.stderr


def test_doc_and_new_know_the_maqueen(microbit_env, tmp_path):
    done = run_colc("doc", "-o", tmp_path / "site", env=microbit_env)
    assert done.returncode == 0, done.stderr
    kind = (tmp_path / "site" / "kind-MicrobitMaqueen.html").read_text()
    assert "<code>meta boolean RadioReceived(string message);</code>" in kind
    done = run_colc("new", "Buggy", "--robots", "MicrobitMaqueen:Maqueen1", cwd=tmp_path,
                    env=microbit_env)
    assert done.returncode == 0, done.stderr
    script = next((tmp_path / "Buggy").glob("*.commonlang")).read_text()
    assert "(MicrobitMaqueen, Maqueen1)" in script


def test_a_str_method_the_firmware_lacks_is_refused_where_it_is(microbit_env, tmp_path):
    # MicroPython 1.9's str on the micro:bit has no encode() or partition(): robot code
    # that calls one would fail on the board at its first run
    (tmp_path / "Drive.commonlang").write_text(DRIVE)
    kind = KIND.read_text().replace("<body>print(text)</body>",
                                    "<body>print(text.partition(' ')[0])</body>")
    (tmp_path / "MicrobitMaqueen.xml").write_text(kind)
    done = run_colc("build", tmp_path / "Drive.commonlang", "-o", tmp_path / "out",
                    env=microbit_env)
    assert done.returncode == 1
    line = next(n for n, text in enumerate(kind.splitlines(), 1) if "partition" in text)
    column = kind.splitlines()[line - 1].index("partition") + 1
    assert f"MicrobitMaqueen.xml:{line}:{column}: error[E0419]: the str of MicroPython 1.9.2 for " \
           f"the BBC micro:bit v1 (nRF51822) has no method 'partition'" in done.stderr, \
        done.stderr


def test_a_program_in_pieces_keeps_its_line_numbers_and_its_run_in_main(microbit_site,
                                                                         monkeypatch):
    # colc sim loads a tracing build's definitions piece by piece (program_pieces.py)
    monkeypatch.syspath_prepend(str(microbit_site))
    from colc_microbit.program_pieces import split

    program = "\n".join(["# a comment", "import colc_trace", "X = 1"] +
                        [f"def f{n}():\n    return X + {n}\n" for n in range(40)] +
                        ['_colc_hardware("start", None)', "print(f39())", "1 / 0", ""])
    pieces, main = split(program, limit=200)
    assert len(pieces) > 5
    lines = program.split("\n")
    for piece in pieces:                 # every line stands where it stood
        for number, line in enumerate(piece.split("\n"), 1):
            assert not line or lines[number - 1] == line
    main_lines = main.split("\n")
    run = lines.index('_colc_hardware("start", None)')
    assert main_lines[run:] == lines[run:]
    assert main_lines[0] == "import colc_trace"          # the stand-in at main's level
    assert "exec(" in main and "exec(" not in "\n".join(main_lines[run:])
