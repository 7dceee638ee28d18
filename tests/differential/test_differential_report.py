"""bench/differential.py stopped by a time limit: the report of what was done is on
disk, whole, and says that the run was stopped."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_a_run_stopped_by_sigterm_leaves_its_partial_report(tmp_path):
    report = tmp_path / "report.md"
    # a session of its own, signalled as a whole, as `timeout` signals its command
    run = subprocess.Popen(
        [sys.executable, str(ROOT / "bench" / "differential.py"), "--programs", "100000",
         "--jobs", "1", "--avr-every", "0", "--report", str(report), "--report-every", "1"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=tmp_path,
        start_new_session=True)
    seen = 0
    try:
        for line in run.stdout:
            found = re.match(r"\s*\[report\] (\d+) of 100000 programs", line)
            if found and int(found.group(1)) >= 2:
                seen = int(found.group(1))
                # what is on disk now is a whole report of the run so far
                text = report.read_text()
                assert f"- programs tried: {seen} " in text
                assert "- still running" in text
                break
        assert seen, "the run never reported progress"
        os.killpg(run.pid, signal.SIGTERM)
        run.stdout.read()
        assert run.wait(timeout=120) == 128 + signal.SIGTERM
    finally:
        if run.poll() is None:
            os.killpg(run.pid, signal.SIGKILL)
            run.wait()
    text = report.read_text()
    tried = int(re.search(r"- programs tried: (\d+) ", text).group(1))
    assert tried >= seen
    assert "- stopped by SIGTERM after " in text and f"{tried} of 100000 programs tried" in text
    assert "still running" not in text
    assert not list(tmp_path.glob(".report.md.*"))      # no temporary file left behind
