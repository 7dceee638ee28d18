"""`colc flash --host`: before it copies, colc checks the SSH login with a real
OpenSSH server (ssh_host.py) standing in for the brick, and says when no key lets
the user in (ssh would ask for the brick's password) and how to set one up."""

from __future__ import annotations

import subprocess

from colc_testing import ROOT, run_colc

MYSCRIPT = ROOT / "examples" / "MyScript.commonlang"


def _flash(ssh_host, tmp_path):
    return run_colc("flash", MYSCRIPT, "--target", "EV3_1", "-o", tmp_path / "out",
                    "--host", "ev3-a.test", "--user", ssh_host.user,
                    "--remote-dir", str(tmp_path / "brick"), timeout=120)


def test_with_a_key_it_copies_without_a_word_about_keys(ssh_host, tmp_path):
    (tmp_path / "brick").mkdir()
    done = _flash(ssh_host, tmp_path)
    assert done.returncode == 0, done.stderr
    assert "no SSH key" not in done.stdout + done.stderr
    assert (tmp_path / "brick" / "MyScriptEV3_1.py").is_file()


def test_without_a_key_it_says_so_before_ssh_asks(ssh_host, tmp_path):
    (tmp_path / "brick").mkdir()
    # the brick now knows another key only: ours no longer lets us in
    other = ssh_host.folder / "other_key"
    subprocess.run(["ssh-keygen", "-q", "-t", "ed25519", "-N", "", "-f", str(other)],
                   check=True)
    (ssh_host.folder / "authorized_keys").write_text((other.with_suffix(".pub")).read_text())
    done = _flash(ssh_host, tmp_path)
    assert f"colc: no SSH key lets {ssh_host.user}@ev3-a.test in: ssh will ask for its " \
           f"password (set one up once: ssh-keygen -t ed25519, then ssh-copy-id " \
           f"{ssh_host.user}@ev3-a.test)" in done.stdout
    # this server takes no passwords either, so the copy then fails, explained
    assert done.returncode == 1
    assert f"ev3-a.test refused the login of user '{ssh_host.user}'" in done.stderr
    assert not (tmp_path / "brick" / "MyScriptEV3_1.py").exists()
