"""The types and the lint, checked as CI runs them: `mypy` (pyproject.toml's
[tool.mypy]: colc at mypy's defaults, the plug-in SDK strict, the plug-ins too) and
`ruff check` with the broad rule set of [tool.ruff.lint], on colc, the plug-ins in
plugins/ and tools/. A finding fails the test with the tool's own report.

Both run as the installed tools do (`python -m`), from the repository root so that
they read its pyproject.toml. mypy keeps its cache in .mypy_cache (gitignored): a
fresh clone checks everything once, a checkout that has run it before only what
changed."""

from __future__ import annotations

import subprocess
import sys

from colc_testing import ROOT

LINTED = ["commonlang", "plugins", "tools"]


def _run(args: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=600)


def test_mypy_finds_no_error():
    done = _run(["mypy", "--no-error-summary", "--no-color-output"])
    assert done.returncode == 0, (done.stdout + done.stderr)[-20000:]


def test_ruff_finds_nothing():
    done = _run(["ruff", "check", "--no-cache", "--output-format", "concise", *LINTED])
    assert done.returncode == 0, (done.stdout + done.stderr)[-20000:]


def test_the_sdk_is_held_to_every_strict_check():
    # an override cannot say `strict = true` (mypy takes it for the whole run), so
    # pyproject.toml lists the flags; dropping one would weaken the SDK's check quietly
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["mypy"]
    (sdk,) = [o for o in config["overrides"] if "commonlang.platform" in o["module"]]
    strict = {"disallow_any_generics", "disallow_subclassing_any", "disallow_untyped_calls",
              "disallow_untyped_defs", "disallow_incomplete_defs", "check_untyped_defs",
              "disallow_untyped_decorators", "warn_return_any", "no_implicit_reexport",
              "strict_equality", "extra_checks"}
    assert {flag for flag in strict if sdk.get(flag) is True} == strict
    assert config["warn_unused_ignores"] and config["warn_redundant_casts"]
