"""Putting a generated Python program on a Linux robot (an ev3dev brick, a
Raspberry Pi, ...): scp it, chmod +x, optionally
run it, all with the system's OpenSSH client.

The command lines are built by `deploy_commands`, a pure function, so they can be
checked without a brick. Host, user and remote path are checked against a plain
character set instead of being quoted: scp (SFTP mode) and the remote shell would
each read quoting differently, and an argument that starts with '-' would be taken
as an option. Copying and chmod have a timeout; running does not, because a robot
program runs until it is stopped, and its output goes straight to the user's terminal.
When copying or chmod fails, ssh's own words say why (ssh_failures.py): the error
names the cause, with a hint.
"""

from __future__ import annotations

import posixpath
import re
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.deployer import Progress
from commonlang.platform.errors import firmware_error
from commonlang.platform.ssh.failures import Causes, explain, telling_lines
from commonlang.platform.toolchain import find_tools

DEFAULT_USER = "robot"                 # ev3dev's default account (deployers set theirs)
DEFAULT_REMOTE_DIR = "/home/robot"
DEFAULT_TIMEOUT = 60.0
CONNECT_TIMEOUT = 10                   # seconds for TCP and ssh's first exchange

_HOST = re.compile(r"^[A-Za-z0-9][A-Za-z0-9.:%-]*$")
_USER = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9._-]*$")
_PATH = re.compile(r"^[A-Za-z0-9._/~+-]+$")


@dataclass(frozen=True)
class DeployPlan:
    """The commands of one deployment, in order."""

    copy: tuple[str, ...]
    chmod: tuple[str, ...]
    run: tuple[str, ...] | None
    remote_path: str


@dataclass(frozen=True)
class DeployResult:
    """Where the program went and, if it was run, how it ended."""

    remote_path: str
    ran: bool
    exit_status: int | None      # the program's, when it was run


def _check(value: str, pattern: re.Pattern[str], what: str) -> None:
    if not value or not pattern.match(value) or value.startswith("-"):
        raise firmware_error(f"{what} '{value}' is not usable",
                             notes=[(f"a {what} may use letters, digits and . _ - "
                                    f"{'/ ~ + ' if pattern is _PATH else ''}only")], code="E0806")


def deploy_commands(program_path: str | Path, host: str, user: str = DEFAULT_USER,
                    remote_dir: str = DEFAULT_REMOTE_DIR, run: bool = False,
                    ssh: str = "ssh", scp: str = "scp",
                    connect_timeout: float = CONNECT_TIMEOUT) -> DeployPlan:
    """The scp/ssh command lines that copy `program_path` to `user@host:remote_dir`,
    make it executable and, with `run`, start it there."""
    _check(host, _HOST, "host name")
    _check(user, _USER, "user name")
    _check(remote_dir, _PATH, "remote folder")
    name = Path(program_path).name
    _check(name, _PATH, "program file name")
    remote_path = posixpath.join(remote_dir, name)
    if "/" not in remote_path:
        remote_path = "./" + remote_path     # run it from the home folder, not $PATH
    destination = f"{user}@{host}"
    # scp needs an IPv6 address in brackets to tell it from the ':path' part.
    scp_host = f"[{host}]" if ":" in host else host
    options = ("-o", f"ConnectTimeout={connect_timeout:g}")
    # no -q: ssh's messages are how a failure gets its cause (scp shows no progress
    # meter when its output is not a terminal)
    copy = (scp, *options, str(program_path), f"{user}@{scp_host}:{remote_path}")
    chmod = (ssh, *options, destination, "chmod", "+x", remote_path)
    # -t: a terminal on the brick, so Ctrl-C here stops the program there.
    start = (ssh, "-t", *options, destination, remote_path) if run else None
    return DeployPlan(copy, chmod, start, remote_path)


def _run_captured(argv: Sequence[str], timeout: float, what: str, host: str, user: str,
                  remote_path: str, causes: Causes | None = None) -> None:
    try:
        result = subprocess.run(list(argv), check=False, capture_output=True, text=True,
                                errors="replace", timeout=timeout)
    except subprocess.TimeoutExpired:
        raise firmware_error(f"{what}: no answer within {timeout:g} s", code="E0806")
    except OSError as exc:
        raise firmware_error(f"{what}: cannot run {argv[0]}: {exc.strerror}", code="E0806")
    if result.returncode != 0:
        output = result.stderr + result.stdout
        failure = explain(output, host, user, remote_path, causes)
        if failure is None:
            raise firmware_error(f"{what} failed (exit status {result.returncode})",
                                 notes=telling_lines(output), code="E0806")
        raise firmware_error(f"{what} failed: {failure.cause}",
                             notes=[failure.hint] + telling_lines(output, 3), code="E0806")


def check_deploy(program_path: str | Path, host: str, user: str = DEFAULT_USER,
                 remote_dir: str = DEFAULT_REMOTE_DIR) -> None:
    """Raise CompileError now if a deployment of `program_path` (which need not exist
    yet) could not even start: an unusable host, user or folder, no ssh/scp."""
    deploy_commands(program_path, host, user, remote_dir)
    find_tools("ssh", "scp")


def login_note(host: str, user: str = DEFAULT_USER, ssh: str = "ssh",
               connect_timeout: float = CONNECT_TIMEOUT) -> str | None:
    """What a newcomer should know before scp runs, from one login that may not ask
    anything (BatchMode): None when a key lets `user` in; a note when ssh will ask
    for a password (no key is set up) or to accept an unknown host key. Any other
    failure is left to the copy, which explains it (failures.py)."""
    try:
        done = subprocess.run([ssh, "-o", "BatchMode=yes", "-o",
                               f"ConnectTimeout={connect_timeout:g}", f"{user}@{host}", "true"],
                              check=False, capture_output=True, text=True, errors="replace",
                              timeout=connect_timeout + 10, stdin=subprocess.DEVNULL)
    except (subprocess.TimeoutExpired, OSError):
        return None
    if done.returncode == 0:
        return None
    output = (done.stderr + done.stdout).lower()
    if "permission denied (" in output:
        return (f"colc: no SSH key lets {user}@{host} in: ssh will ask for its password "
                f"(set one up once: ssh-keygen -t ed25519, then ssh-copy-id {user}@{host})")
    if "host key verification failed" in output and "has changed" not in output:
        return (f"colc: the host key of {host} is not known here yet: ssh will ask you to "
                f"accept it (yes)")
    return None


def deploy_program(program_path: str | Path, host: str, user: str = DEFAULT_USER,
                   run: bool = False, remote_dir: str = DEFAULT_REMOTE_DIR,
                   timeout: float = DEFAULT_TIMEOUT, connect_timeout: float = CONNECT_TIMEOUT,
                   causes: Causes | None = None,
                   progress: Progress | None = None) -> DeployResult:
    """Copy the program to the robot at `host`, make it executable and, with `run`,
    run it there (its output on this terminal). Raises CompileError on failure, with
    its cause when ssh told it, explained by `causes` (ssh_failures.explain). Before
    copying, the login is checked (login_note) and what it finds told to `progress`."""
    program = Path(program_path).expanduser()
    if not program.is_file():
        raise firmware_error(f"no program '{program_path}' to deploy", code="E0806")
    tools = find_tools("ssh", "scp")
    plan = deploy_commands(program, host, user, remote_dir, run, tools["ssh"], tools["scp"],
                           connect_timeout)
    if progress is not None:
        note = login_note(host, user, tools["ssh"], connect_timeout)
        if note:
            progress(note)
    where = f"{user}@{host}"
    context = (host, user, plan.remote_path, causes)
    _run_captured(plan.copy, timeout, f"copying {program.name} to {where}:{plan.remote_path}",
                  *context)
    _run_captured(plan.chmod, timeout, f"making {plan.remote_path} executable on {where}",
                  *context)
    if plan.run is None:
        return DeployResult(plan.remote_path, False, None)
    try:
        status = subprocess.run(list(plan.run), check=False).returncode
    except OSError as exc:
        raise firmware_error(f"cannot run {plan.run[0]}: {exc.strerror}", code="E0806")
    if status == 255:
        raise firmware_error(f"ssh could not reach {where} to start {plan.remote_path}",
                             code="E0806")
    return DeployResult(plan.remote_path, True, status)
