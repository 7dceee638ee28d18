"""The sweep's report and tables: the same bytes under any PYTHONHASHSEED (but
for the seconds each run took), and the HTML report opening in headless
Chromium (Debian's, through Playwright) with every plot drawn and the worst
runs' pictures loaded, from the file alone."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from colc_testing import run_colc
from sweep_testing import CLASSROOM, grading, table

SCRIPTS = [CLASSROOM / "Bob.commonlang", CLASSROOM / "Carol.commonlang"]


def sweep_once(sweep, out, hash_seed):
    done = run_colc("sweep", *SCRIPTS, sweep, "-o", out, "--serial", "-q", "--worst", "2",
                    env={"PYTHONHASHSEED": hash_seed}, timeout=600)
    assert done.returncode == 0, done.stderr
    files = {p.relative_to(out): p.read_bytes() for p in sorted(out.rglob("*"))
             if p.is_file()}
    document = json.loads(files.pop(Path("results.json")))
    for row in document["runs"]:
        assert row.pop("wall_s") >= 0
    return files, document, table(out / "results.csv")


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    folder = tmp_path_factory.mktemp("report")
    sweep = grading(folder, runs=4)
    out = folder / "out"
    first = sweep_once(sweep, out, "1")
    return out, first, sweep


def test_the_same_sweep_gives_the_same_bytes_under_another_hash_seed(swept):
    out, (files, document, rows), sweep = swept
    files_again, document_again, rows_again = sweep_once(sweep, out, "4242")
    assert rows_again == rows
    assert document_again == document
    files.pop(Path("results.csv"))
    files_again.pop(Path("results.csv"))
    assert sorted(files_again) == sorted(files)
    for name in files:              # report, scenarios, worst runs' traces and pictures
        assert files_again[name] == files[name], name
    assert len([n for n in files if n.parts[0] == "worst" and n.suffix == ".png"]) == 2


def test_the_report_opens_in_chromium_with_its_plots(swept):
    # in a thread of its own: the studio's browser tests keep a session-wide
    # Playwright (and its asyncio loop) open in this one, and a second sync
    # Playwright refuses to start beside a running loop
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as pool:
        pool.submit(_check_report_in_chromium, swept).result()


def _check_report_in_chromium(swept):
    from playwright.sync_api import sync_playwright

    out, (_, _, rows), _ = swept
    problems = []
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path="/usr/bin/chromium",
                                             args=["--no-sandbox"])
        try:
            page = browser.new_page()
            page.on("pageerror", lambda error: problems.append(str(error)))
            page.on("console", lambda m: problems.append(m.text) if m.type == "error" else 0)
            page.on("requestfailed", lambda r: problems.append(f"{r.url} failed"))
            page.goto((out / "report.html").as_uri())
            page.wait_for_load_state("load")
            plots = page.locator("figure.plot svg")
            # the per-script chart and one per parameter (bump time, heading)
            assert plots.count() == 3
            for index in range(plots.count()):
                box = plots.nth(index).bounding_box()
                assert box["width"] > 200 and box["height"] > 100
                assert plots.nth(index).locator("path, line, rect").count() > 10
            pictures = page.locator("#worst ~ figure img")
            assert pictures.count() == 2
            for index in range(pictures.count()):
                assert pictures.nth(index).evaluate("i => i.complete && i.naturalWidth") > 100
            rates = page.locator("#properties ~ table").first.inner_text()
            assert "backs off" in rates and "0.0 % (0/4)" in rates   # Bob never does
            # every run's replay command is there
            assert page.locator("text=colc sim").count() >= len(rows) - 1
        finally:
            browser.close()
    assert problems == []
