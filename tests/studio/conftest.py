"""The studio's browser tests: `colc studio` started as a user starts it, and
Debian's headless Chromium driven by Playwright (never a browser Playwright
downloads). Screenshots go to test-artifacts/studio/ at the top of the checkout
(git-ignored), or to $COLC_TEST_ARTIFACTS."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from colc_testing import ROOT, colc_command

CHROMIUM = Path("/usr/bin/chromium")
# a classroom's laptop and most projectors (issue 24): the page must work at this size
VIEWPORT = {"width": 1366, "height": 768}
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Mark a test whose body failed, so the page fixture keeps a screenshot."""
    outcome = yield
    if outcome.get_result().when == "call" and outcome.get_result().failed:
        item.failed = True


@pytest.fixture(scope="session")
def artifacts():
    folder = Path(os.environ.get("COLC_TEST_ARTIFACTS", ROOT / "test-artifacts")) / "studio"
    folder.mkdir(parents=True, exist_ok=True)
    started = float(os.environ.get("COLC_TEST_RUN_STARTED") or "inf")
    for old in folder.glob("failed-*.png"):      # a previous run's, not this run's
        if old.stat().st_mtime < started:
            old.unlink(missing_ok=True)
    return folder


class Studio:
    """A running `colc studio` in a folder of its own."""

    def __init__(self, folder: Path, first: str, port=0, extra=()):
        self.folder = folder
        self.process = subprocess.Popen(
            [colc_command(), "studio", first, "--no-browser", "--http-port", str(port), *extra],
            cwd=folder,
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.process.stdout.readline()
        found = re.search(r"(http://127\.0\.0\.1:(\d+)/)\?token=([A-Za-z0-9_.~-]+)", line)
        if found is None:
            self.process.kill()
            pytest.fail(f"colc studio did not start: {line}{self.process.stderr.read()}")
        # the address as printed (with its token), the server's root, the token
        self.url, self.base, self.port, self.token = (
            found.group(), found.group(1), int(found.group(2)), found.group(3))

    def stop(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


@pytest.fixture
def studio_folder(tmp_path):
    """A folder with the examples and their scenarios."""
    work = tmp_path / "work"
    shutil.copytree(ROOT / "examples", work)
    return work


@pytest.fixture
def start_studio(studio_folder):
    started = []

    def start(first="MyScript.commonlang", port=0, extra=()):
        studio = Studio(studio_folder, first, port, extra)
        started.append(studio)
        return studio
    yield start
    for studio in started:
        studio.stop()


@pytest.fixture(scope="module")
def browser_context():
    """One headless Chromium for a test module, with a fresh profile. Not for the
    session: Playwright's sync API keeps its event loop running in this thread while
    it is open, and a module the process runs next that runs a loop of its own (the
    language server's tests, under pytest -n) would find one already running."""
    if not CHROMIUM.exists():
        pytest.fail("the browser tests need Debian's chromium (tests/install-toolchain.sh)")
    from playwright.sync_api import sync_playwright

    profile = tempfile.mkdtemp(prefix="colc-studio-chromium-")
    with sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            profile, executable_path=str(CHROMIUM), args=CHROMIUM_ARGS, headless=True,
            viewport=VIEWPORT)
        try:
            yield context
        finally:
            context.close()
            shutil.rmtree(profile, ignore_errors=True)


@pytest.fixture
def page(browser_context, artifacts, request):
    page = browser_context.new_page()
    errors, elsewhere = [], []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    # offline: the page asks nothing of any host but the studio's own
    page.on("request", lambda r: None if r.url.startswith(
        ("http://127.0.0.1:", "ws://127.0.0.1:", "data:", "blob:")) else elsewhere.append(r.url))
    page.errors = errors
    yield page
    assert elsewhere == [], f"the page asked other hosts: {elsewhere}"
    if getattr(request.node, "failed", False) or errors:
        page.screenshot(path=str(artifacts / f"failed-{request.node.name}.png"))
    page.close()
    assert errors == [], f"the page raised: {errors}"
