"""A newcomer's install, for real: a fresh virtual environment without this machine's
packages, colc's wheel installed by pip from the package index. Without extras every
command runs or, where it needs an optional dependency, says in one line which extra
to install; after `pip install 'colc[sim]'`, `colc sim --compare` simulates both
shipped robots (the Shield-Bot in simavr, a system package, the EV3 on the
python-ev3dev2 the extra brings).

One environment for the whole module (installing takes most of the time), the wheel
from the folder's shared build."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import venv
from pathlib import Path

import pytest

PIP_TIMEOUT = 900


class FreshVenv:
    def __init__(self, folder: Path, wheel: Path):
        self.folder, self.wheel = folder, wheel
        venv.create(folder, with_pip=True, system_site_packages=False, symlinks=True)
        bin_dir = folder / ("Scripts" if os.name == "nt" else "bin")
        self.python, self.colc = bin_dir / "python", bin_dir / "colc"

    def pip_install(self, requirement: str):
        done = subprocess.run([str(self.python), "-m", "pip", "install", "-q",
                               "--disable-pip-version-check", requirement],
                              capture_output=True, text=True, timeout=PIP_TIMEOUT)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]

    def colc_run(self, *args, cwd=None, timeout=300):
        return self._run([str(self.colc), *map(str, args)], cwd, timeout)

    def python_run(self, code, cwd):
        return self._run([str(self.python), "-c", code], cwd, 60)

    def _run(self, argv, cwd, timeout):
        # nothing of the checkout or of this test's environment on the path
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
        env["PATH"] = f"{self.colc.parent}{os.pathsep}{env['PATH']}"
        return subprocess.run(argv, cwd=cwd or self.folder, env=env, capture_output=True,
                              text=True, timeout=timeout)


@pytest.fixture(scope="module")
def fresh(distributions, tmp_path_factory):
    environment = FreshVenv(tmp_path_factory.mktemp("fresh") / "venv", distributions[1])
    environment.pip_install(str(environment.wheel))
    return environment


@pytest.fixture(scope="module")
def installed(fresh):
    """{'docs': Path, 'examples': Path} as `colc docs` reports them."""
    done = fresh.colc_run("docs")
    assert done.returncode == 0, done.stderr
    lines = dict(line.split(": ", 1) for line in done.stdout.splitlines()[:2])
    return {"docs": Path(lines["colc docs"]), "examples": Path(lines["colc examples"])}


def _one_line_naming(done, extra):
    assert done.returncode == 1, done.stdout + done.stderr
    assert "Traceback" not in done.stderr
    (line,) = done.stderr.strip().splitlines()
    # (colc: error: ..., or colc: error[E0711]: ... where what it stops has a code)
    assert re.match(r"colc: error(\[[EW]\d{4}\])?: ", line), line
    assert line.endswith(f"pip install 'colc[{extra}]'"), line
    return line


def test_the_docs_and_examples_are_the_installed_copies(fresh, installed, tmp_path):
    site = fresh.python_run("import commonlang; print(commonlang.__file__)",
                            tmp_path).stdout.strip()
    package = Path(site).parent
    assert installed["docs"] == package / "docs"
    assert (installed["docs"] / "getting-started.md").is_file()
    assert (installed["examples"] / "MyScript.commonlang").is_file()
    assert sys.prefix not in site and str(fresh.folder) in site


def test_every_command_takes_help_without_any_extra(fresh):
    done = fresh.colc_run("--help")
    assert done.returncode == 0
    commands = re.findall(r"^    ([a-z][a-z-]*)\b", done.stdout, re.MULTILINE)
    assert {"build", "sim", "studio", "docs", "monitor"} <= set(commands)
    for command in commands:
        helped = fresh.colc_run(command, "--help")
        assert helped.returncode == 0, f"{command}: {helped.stderr}"
        assert "Traceback" not in helped.stderr


def test_the_commands_that_need_no_extra_run(fresh, installed, tmp_path):
    examples = installed["examples"]
    runs = [("check", examples / "MyScript.commonlang"),
            ("build", examples / "MyScript.commonlang", "-o", tmp_path / "out"),
            ("robots",),
            ("doc", "-o", tmp_path / "site"),
            ("plan", examples / "Delivery.commonlang"),
            ("fmt", "--check", examples / "Patrol.commonlang"),
            ("new", "Starter"),
            ("editor", "vscode", "-o", tmp_path / "ext"),
            ("monitor", "-p", "loop://", "--duration", "200ms")]
    for args in runs:
        done = fresh.colc_run(*args, cwd=tmp_path)
        assert done.returncode == 0, f"colc {args[0]}: {done.stderr}"
        assert "Traceback" not in done.stderr
    assert (tmp_path / "site" / "index.html").is_file()
    assert str(installed["docs"] / "simulator.md") in \
        (tmp_path / "Starter" / "scenario.toml").read_text()


def test_without_the_planning_extra_goals_are_planned_by_pyperplan(fresh, installed,
                                                                   tmp_path):
    """Fast Downward is an extra: without it colc plans with pyperplan, and says so."""
    delivery = installed["examples"] / "Delivery.commonlang"
    done = fresh.colc_run("plan", delivery)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(";; planner: pyperplan; Fast Downward is not installed "
                                  "(pip install 'colc[planning]' plans by cost, and faster)\n")
    assert ";; plan (validated: 4 step(s), cost 6; search: pyperplan " in done.stdout
    assert "(goto hall kitchen)\n(pickup cup kitchen)\n(goto kitchen office)\n" \
           "(putdown cup office)\n" in done.stdout
    built = fresh.colc_run("build", delivery, "-o", tmp_path / "out")
    assert built.returncode == 0, built.stderr
    assert (tmp_path / "out" / "LegoMindstormsEV3" / "DeliveryEV3_1.py").is_file()


def test_without_the_sim_extra_the_ev3_simulation_names_it(fresh, installed):
    done = fresh.colc_run("sim", installed["examples"] / "MyScript.commonlang",
                          "--target", "EV3_1")
    assert _one_line_naming(done, "sim") == (
        "colc: error: colc sim of an ev3dev brick needs python-ev3dev2, which is not "
        "installed: pip install 'colc[sim]'")


def test_without_the_sim_extra_plots_name_it(fresh, installed, tmp_path):
    done = fresh.colc_run("sim", installed["examples"] / "MyScript.commonlang", "--target",
                          "ShieldBot1", "--plot", tmp_path / "p.png")
    assert "--plot needs matplotlib" in _one_line_naming(done, "sim")
    done = fresh.colc_run("sim", installed["examples"] / "Messages.commonlang", "--fleet",
                          "--sequence", tmp_path / "s.svg")
    assert "--sequence needs matplotlib" in _one_line_naming(done, "sim")


def test_without_the_studio_extra_the_studio_names_it(fresh, tmp_path):
    done = fresh.colc_run("studio", "--no-browser", "--http-port", "0", cwd=tmp_path,
                          timeout=60)
    assert "colc studio needs starlette" in _one_line_naming(done, "studio")


def test_with_the_sim_extra_every_shipped_robot_simulates(fresh, installed):
    fresh.pip_install(f"{fresh.wheel}[sim]")
    done = fresh.colc_run("sim", installed["examples"] / "MyScript.commonlang", "--compare")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "colc sim: EV3_1 (LegoMindstormsEV3): 10.000 s simulated" in done.stdout
    assert "colc sim: ShieldBot1 (ArduinoShieldBot): 10.000 s simulated" in done.stdout
    assert "EV3_1 (LegoMindstormsEV3) and ShieldBot1 (ArduinoShieldBot) agree" in done.stdout
