"""What a failed ssh or scp run means: its error output read for the cause (the
host does not resolve, refuses, does not answer, refuses the login, has no space
...), with a hint each, so that `colc flash` says why a copy to an EV3 failed
instead of an exit status (README).

`explain` is pure: it takes ssh's stderr and returns a short cause and a hint, or
None when the output says nothing it knows.
"""

from __future__ import annotations

import posixpath
import re
from collections.abc import Sequence
from dataclasses import dataclass

# a table of what ssh's messages mean: (pattern, cause, hint), the last two with
# {host}, {user}, {remote_path}, {remote_dir} filled in
Causes = Sequence[tuple[str, str, str]]


@dataclass(frozen=True)
class SshFailure:
    cause: str          # "could not resolve host 'ev3dev.local'"
    hint: str


# (pattern in ssh's or scp's stderr, cause, hint); the first that matches wins,
# so the login's "Permission denied (publickey,...)" comes before a file's
_CAUSES = (
    (r"could not resolve hostname|name or service not known|temporary failure in name "
     r"resolution|nodename nor servname",
     "could not resolve host '{host}'",
     "check the name; a brick on USB or Bluetooth is often 'ev3dev.local', or give its "
     "address (ev3dev shows it at the top of the brick's screen)"),
    (r"connection refused",
     "{host} refused the connection (no SSH server listening)",
     "the brick is there but its SSH server is not (yet): wait until ev3dev has booted "
     "to its menu, and check that {host} is the brick"),
    (r"timed out|banner exchange",
     "no answer from {host} (timed out)",
     "is the brick switched on, and on the same network as this computer (Wi-Fi, USB or "
     "Bluetooth)?"),
    (r"no route to host|network is unreachable",
     "no route to {host}",
     "this computer has no network path to that address: check its connection to the "
     "brick"),
    (r"host key verification failed|remote host identification has changed",
     "the host key of {host} could not be verified",
     "connect once with 'ssh {user}@{host}' to accept it; after the brick's SD card was "
     "written again, forget the old key first: ssh-keygen -R {host}"),
    (r"permission denied \(|too many authentication failures",
     "{host} refused the login of user '{user}'",
     "ev3dev's user is 'robot' with the password 'maker'; give another with --user, or "
     "install a key with: ssh-copy-id {user}@{host}"),
    (r"no space left on device|disk quota exceeded",
     "no space left on {host}",
     "delete old programs or logs on the brick ('df -h' there shows what is free)"),
    (r"permission denied",
     "user '{user}' may not write {remote_path} on {host}",
     "choose a folder that user may write with --remote-dir (default: /home/robot)"),
    (r"no such file or directory",
     "there is no folder {remote_dir} on {host}",
     "create it on the brick, or choose another with --remote-dir"),
    (r"connection (closed|reset) by",
     "{host} closed the connection",
     "the brick may be rebooting or busy; try again"),
)

# lines that say nothing of the cause
_NOISE = re.compile(r"^(\S*scp: Connection closed|lost connection|Warning: Permanently added)",
                    re.IGNORECASE)


def explain(stderr: str, host: str, user: str, remote_path: str,
            causes: Causes | None = None) -> SshFailure | None:
    """The SshFailure that ssh's (or scp's) error output shows, or None. `causes` is a
    table like this module's own (pattern, cause, hint), for robots whose hints
    differ (a deployer's `failure_causes`)."""
    for pattern, cause, hint in causes or _CAUSES:
        if re.search(pattern, stderr, re.IGNORECASE):
            values = {"host": host, "user": user, "remote_path": remote_path,
                      "remote_dir": posixpath.dirname(remote_path) or "."}
            return SshFailure(cause.format(**values), hint.format(**values))
    return None


def telling_lines(stderr: str, limit: int = 10) -> list[str]:
    """The lines of ssh's error output worth showing, the last `limit` of them."""
    lines = [line.strip() for line in stderr.splitlines()]
    return [line for line in lines if line and not _NOISE.match(line)][-limit:]
