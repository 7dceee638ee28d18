"""Ending a studio: its running jobs and every process they started, then the server.

A simulation runs its robots' programs in child processes (simavr, the EV3's
Python), a build may run avr-gcc, a flash avrdude or ssh; they run in worker
threads the server cannot cancel. On SIGTERM or Ctrl+C the studio refuses new jobs
(`Jobs.stopping`), then ends the process tree below itself (SIGTERM, then SIGKILL
for what is still there after a moment), again while any job is still running (a
job between two robots may start the next one), so the worker threads return and
the server can finish. psutil walks the tree, on every system the studio runs on.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import psutil

GRACE_S = 2.0               # between SIGTERM and SIGKILL for a child
SWEEP_S = 0.2               # between two sweeps while jobs still run


class Stopping(Exception):
    """A job asked for while the studio is stopping."""


class Jobs:
    """The studio's running jobs, counted, and the switch that ends them."""

    def __init__(self) -> None:
        self.stopping = threading.Event()
        self._running = 0
        self._lock = threading.Lock()
        self._idle = threading.Condition(self._lock)

    @contextmanager
    def job(self) -> Iterator[None]:
        """Run one job (in a worker thread); Stopping once the studio is stopping."""
        with self._lock:
            if self.stopping.is_set():
                raise Stopping("the studio is stopping")
            self._running += 1
        try:
            yield
        finally:
            with self._lock:
                self._running -= 1
                self._idle.notify_all()

    def running(self) -> int:
        with self._lock:
            return self._running

    def stop(self, on_done: Callable[[], None] | None = None) -> None:
        """Refuse new jobs and end the running ones' processes, in a thread of its
        own (this is called from a signal handler); `on_done()` once none runs."""
        if self.stopping.is_set():
            return
        self.stopping.set()
        threading.Thread(target=self._end_all, args=(on_done,), name="colc-studio-stop",
                         daemon=True).start()

    def _end_all(self, on_done) -> None:
        end_children()
        with self._lock:
            while self._running:
                self._idle.wait(SWEEP_S)
                if self._running:
                    self._lock.release()
                    try:
                        end_children()
                    finally:
                        self._lock.acquire()
        end_children()
        if on_done is not None:
            on_done()


def _in_session(process, session) -> bool:
    try:
        return os.getsid(process.pid) == session
    except OSError:
        return False


def end_children(grace_s: float = GRACE_S) -> None:
    """Terminate every process below this one in its session (the whole tree,
    gathered first: a child's own children would be orphaned, not ended, by ending
    it first), then kill those still alive after `grace_s`. A browser colc opened
    runs in a session of its own (webbrowser starts it so) and is left alone."""
    try:
        session = os.getsid(0)
        tree = [p for p in psutil.Process().children(recursive=True)
                if _in_session(p, session)]
    except (psutil.Error, OSError):
        return
    for process in tree:
        try:
            process.terminate()
        except psutil.Error:
            pass                # gone already
    _, alive = psutil.wait_procs(tree, timeout=grace_s)
    for process in alive:
        try:
            process.kill()
        except psutil.Error:
            pass
    psutil.wait_procs(alive, timeout=grace_s)
