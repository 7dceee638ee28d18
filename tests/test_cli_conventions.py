"""docs/cli.md's conventions hold for every subcommand's parser: a shared option has
one spelling, one short flag and one default; durations take a unit; old spellings
still work, with a warning, for one release."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest
from colc_testing import EXAMPLES, ROOT, run_colc

from commonlang.cli.main import UsageError, _parser
from commonlang.cli.options import DurationAction

MYSCRIPT = next(p for p in EXAMPLES if p.name == "MyScript.commonlang")


def _subparsers(parser, name="colc"):
    yield name, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for word, child in action.choices.items():
                yield from _subparsers(child, f"{name} {word}")


def _options():
    """(command, action) for every visible option of every subcommand."""
    # (--help: a start that names no command loads no command's parser)
    for name, parser in _subparsers(_parser(["--help"])):
        for action in parser._actions:
            if action.option_strings and action.help is not argparse.SUPPRESS \
                    and "--help" not in action.option_strings:
                yield name, action


def _documented():
    """docs/cli.md's table: {long flag: (every flag, expected default or ...)}."""
    text = (ROOT / "docs" / "cli.md").read_text()
    table = text.split("## Options that mean the same thing everywhere")[1].split("\n## ")[0]
    rows = {}
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 3 or not cells[0].startswith("`-"):
            continue
        flags = {word for word in re.findall(r"`([^`]+)`", cells[0])
                 for word in [word.split()[0]]}
        literal = re.fullmatch(r"`([^`]*)`", cells[2])
        default = literal.group(1) if literal else \
            (... if cells[2] == "per command" else None)
        rows[next(f for f in flags if f.startswith("--"))] = (flags, default)
    return rows


DOCUMENTED = _documented()


def test_the_page_documents_the_shared_options():
    assert {"--port", "--board", "--baud", "--duration", "--http-port", "--output",
            "--verbose"} <= set(DOCUMENTED)
    assert DOCUMENTED["--port"] == ({"-p", "--port"}, "auto")
    assert DOCUMENTED["--board"][0] == {"-b", "--board"}


@pytest.mark.parametrize("command, action", list(_options()),
                         ids=lambda x: x if isinstance(x, str) else "/".join(x.option_strings))
def test_every_option_follows_the_page(command, action):
    for flag in action.option_strings:
        if flag in DOCUMENTED:
            flags, default = DOCUMENTED[flag]
            assert set(action.option_strings) == flags, f"{command}: spell it {flags}"
            if default is ...:
                pass
            elif default is None:
                assert not action.default, f"{command} {flag}: documented without default"
            else:
                assert str(action.default) == default, f"{command} {flag}"
    for flag in action.option_strings:
        if not flag.startswith("--"):          # a short flag means one thing everywhere
            meaning = next((long for long, (flags, _) in DOCUMENTED.items()
                            if flag in flags), None)
            assert meaning in action.option_strings, \
                f"{command}: {flag} is not in docs/cli.md's table (or means another option)"
    names = " ".join(action.option_strings)
    assert not re.search(r"seconds|-ms\b|-secs?\b|millis", names), \
        f"{command} {names}: a duration is --duration TIME, with a unit"
    if action.metavar == "TIME" or action.dest == "duration":
        assert isinstance(action, DurationAction), f"{command} {names}"
    if "--port" in action.option_strings:
        assert "serial port" in action.help, f"{command}: --port is a serial port"


def test_every_command_with_a_duration_has_one():
    having = {command for command, action in _options() if action.dest == "duration"}
    assert {"colc sim", "colc bridge", "colc monitor", "colc fleet"} <= having


@pytest.mark.parametrize("command, action",
                         [(c, a) for c, a in _options() if isinstance(a, DurationAction)],
                         ids=lambda x: x if isinstance(x, str) else "/".join(x.option_strings))
def test_every_duration_takes_units_and_refuses_or_warns_on_a_bare_number(command, action,
                                                                         capsys):
    flag = action.option_strings[0]
    for text, ms in (("500ms", 500), ("10s", 10_000), ("1.5s", 1500), ("2min", 120_000)):
        values = argparse.Namespace()
        action(None, values, text, flag)
        assert getattr(values, action.dest) == ms
    values = argparse.Namespace()
    if action.legacy_unit is None:
        with pytest.raises(UsageError, match=r"'10' has no unit: write 10ms, 10s or 10min"):
            action(None, values, "10", flag)
    else:               # an old spelling, kept for one release
        action(None, values, "10", flag)
        assert getattr(values, action.dest) == 10_000
        assert "deprecated" in capsys.readouterr().err
    with pytest.raises(UsageError, match="is not a time"):
        action(None, argparse.Namespace(), "soon", flag)


def test_a_bare_number_is_refused_with_the_hint():
    done = run_colc("sim", MYSCRIPT, "--duration", "10")
    assert done.returncode == 2
    assert done.stderr.strip() == ("colc: error: --duration: '10' has no unit: write 10ms, "
                                   "10s or 10min")


def test_ten_seconds_simulate_ten_seconds_and_every_time_printed_has_its_unit():
    done = run_colc("sim", MYSCRIPT, "--target", "EV3_1", "--duration", "10s")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("colc sim: EV3_1 (LegoMindstormsEV3): 10.000 s simulated in ")
    events = lines[1:]
    assert len(events) > 100
    assert all(re.match(r"^  \d+\.\d{3} ms \S+ \S+", line) for line in events), \
        next(line for line in events if not re.match(r"^  \d+\.\d{3} ms ", line))
    assert events[-1].startswith("  10000.000 ms end ")


def test_monitor_takes_its_old_seconds_with_a_warning():
    # pyserial's loop:// stands in for a board: what is written comes back
    done = run_colc("monitor", "-p", "loop://", "--seconds", "0.3")
    assert done.returncode == 0, done.stderr
    assert "colc: warning: --seconds is deprecated and will be removed in the next " \
           "release; write --duration TIME (e.g. --duration 10s)" in done.stderr
    assert "loop:// at 115200 baud" in done.stderr
    done = run_colc("monitor", "-p", "loop://", "--duration", "300ms")
    assert done.returncode == 0 and "warning" not in done.stderr


def test_studio_takes_its_old_port_with_a_warning(capsys):
    args = _parser(["studio"]).parse_args(["studio", "--port", "0"])
    assert args.http_port == 0
    assert "--port is deprecated" in capsys.readouterr().err
    args = _parser(["studio"]).parse_args(["studio", "--http-port", "9000"])
    assert args.http_port == 9000 and capsys.readouterr().err == ""


def test_the_bridge_takes_its_old_bare_seconds_with_a_warning(capsys):
    args = _parser(["bridge"]).parse_args(["bridge", "--broker", "mqtt://h", "--duration",
                                           "2.5"])
    assert args.duration == 2500 and args.port == "auto" and args.baud == 115200
    assert "write --duration 2.5s" in capsys.readouterr().err


def test_arduino_cli_short_flags_reach_the_deployer():
    args = _parser(["flash"]).parse_args(["flash", "x.commonlang", "-p", "/dev/ttyUSB0",
                                          "-b", "nano"])
    assert (args.port, args.board) == ("/dev/ttyUSB0", "nano")


def test_a_fleets_lines_carry_their_unit_too():
    messages = next(p for p in EXAMPLES if p.name == "Messages.commonlang")
    done = run_colc("sim", messages, "--fleet", "--duration", "1s", timeout=180)
    assert done.returncode == 0, done.stderr
    events = [line for line in done.stdout.splitlines() if line.startswith("  ")]
    assert events and all(re.match(r"^  \d+\.\d{3} ms \S+/\S+ \S+", line) for line in events)


def test_the_default_baud_is_the_shipped_robots_serial_baud():
    import importlib

    from commonlang.platform.options import DEFAULT_BAUD
    from commonlang.robots.files import read_configuration

    library = importlib.import_module("commonlang.platforms.arduino.robots")
    folder = Path(library.__file__).parent
    for name in ("ShieldBot1", "ShieldBotWiFi1"):
        config = read_configuration(folder / f"{name}.xml", name)
        (baud,) = [c.value for c in config.constants if c.name == "SERIAL_BAUD"]
        assert baud == DEFAULT_BAUD, name
