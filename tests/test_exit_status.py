"""One error-to-exit-code policy (commonlang/exit_status.py): the `colc` command line
and the studio's jobs, running the same failing command, end with the same status
and say the same thing, for each kind of failure."""

from __future__ import annotations

import errno
import importlib
import sys
import types

import pytest

from commonlang.platform.deployer import DeployUsageError
from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.exit_status import EXIT_INPUT, EXIT_USAGE, UsageError, ending
from commonlang.studio.jobs import run_command

# the module (commonlang.cli's `main` is its function)
cli_main = importlib.import_module("commonlang.cli.main")

FAILURES = {
    "usage": (UsageError("--port: no such port"), EXIT_USAGE,
              ["colc: error: --port: no such port"]),
    "deploy usage": (DeployUsageError("--host is needed"), EXIT_USAGE,
                     ["colc: error: --host is needed"]),
    "input": (CompileError([Diagnostic(Severity.ERROR, "unknown variable 'cnt'", "x.col",
                                       code="E0201")]), EXIT_INPUT,
              ["x.col: error[E0201]: unknown variable 'cnt'", "colc: 1 error; nothing"]),
    "system": (OSError(errno.ENOSPC, "No space left on device", "/tmp/cache"), EXIT_INPUT,
               ["colc: error: [Errno 28] No space left on device: '/tmp/cache'"]),
}


@pytest.fixture
def failing_command(monkeypatch):
    """A command `colc fail` that raises what the test sets, known to both."""
    raised = []
    module = types.ModuleType("commonlang.cli.fail")

    def run(args, console):
        raise raised[0]

    def register(sub):
        sub.add_parser("fail").set_defaults(func=run, failed_note="nothing")

    module.register = register
    monkeypatch.setitem(sys.modules, "commonlang.cli.fail", module)
    monkeypatch.setitem(cli_main._CORE_COMMANDS, "fail", "fail")
    return raised


@pytest.mark.parametrize("kind", sorted(FAILURES))
def test_the_command_line_and_the_studio_agree(kind, failing_command, capsys):
    exc, status, said = FAILURES[kind]
    failing_command[:] = [exc]
    assert cli_main.main(["fail"]) == status
    terminal = capsys.readouterr().err.splitlines()
    lines = []
    assert run_command(["fail"], lambda stream, line: lines.append((stream, line))) == status
    studio = [line for stream, line in lines if stream == "err"]
    assert terminal == studio
    assert [line[:len(expected)] for line, expected in zip(terminal, said)] == said
    assert len(terminal) == len(said)


def test_an_interrupt_ends_the_command_line_but_not_the_studio_server(failing_command,
                                                                      capsys):
    failing_command[:] = [KeyboardInterrupt()]
    assert cli_main.main(["fail"]) == 130
    assert capsys.readouterr().err == "colc: interrupted\n"
    # the studio's server runs the job: Ctrl-C is the server's to stop on
    with pytest.raises(KeyboardInterrupt):
        run_command(["fail"], lambda stream, line: None)


def test_a_bug_is_no_failure_the_policy_hides():
    assert ending(ZeroDivisionError()) is None
    assert ending(BrokenPipeError()).quiet
    assert ending(BrokenPipeError()).status == EXIT_INPUT
