"""Browser tests: JupyterLab, Voila and the static site, in Debian's chromium.

They need chromium and Playwright and take one to three minutes, so plain ``pytest tests`` (and
``make test``) does not even collect them. Select them with either

    PLANAR_ARM_BROWSER=1 pytest tests/browser
    pytest tests/browser --browser

Environment: PLANAR_ARM_NOTEBOOKS_DIR (default notebooks/) to run them on other
notebooks, PLANAR_ARM_ARTIFACTS (default artifacts/browser/) for the screenshots and
server logs, PLANAR_ARM_CHROMIUM (default /usr/bin/chromium), PLANAR_ARM_LITE_BUILD (a
command that builds the lite site, run in the background: ``make test-browser`` sets it to
``make lite``; see test_lite).
"""
from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from ._harness import (ARTIFACTS, CHROMIUM, CHROMIUM_ARGS, PLAY_RATES, TIMINGS, VIEWPORT, ConsoleLog,
                       copy_notebooks, delete_sessions, start_lab, start_voila_tree,
                       timing_table)

HERE = Path(__file__).resolve().parent
BUDGET_S = 480  # a browser run within 8 minutes (make test-browser runs two side by side: lite, the rest)
_start = time.monotonic()


def pytest_addoption(parser):
    # Registered only when this folder is on the command line (pytest tests/browser);
    # the environment variable works in every case.
    parser.addoption("--browser", action="store_true", default=False,
                     help="run the browser tests of tests/browser (chromium, Playwright)")


def _selected(config) -> bool:
    return (os.environ.get("PLANAR_ARM_BROWSER") == "1"
            or bool(config.getoption("--browser", default=False)))


def pytest_ignore_collect(collection_path, config):
    # Not selected: don't collect (nor import, e.g. under --doctest-modules) a thing here.
    path = collection_path.resolve()
    if not _selected(config) and path.suffix == ".py" and HERE in path.parents:
        return True
    return None


def pytest_sessionstart(session):
    global _start
    _start = time.monotonic()


def pytest_collection_finish(session):
    # The builds that the selected tests need (test_site's static site, test_lite's lite
    # site: kernels and pip, no browser) start at once and overlap the Lab tests, which
    # run first and mostly wait.
    if _selected(session.config) and not session.config.option.collectonly:
        building = []
        for item in session.items:
            module = item.module
            if hasattr(module, "start_build") and module not in building:
                module.start_build()
                building.append(module)
        session.config._planar_arm_builds = building


def pytest_sessionfinish(session, exitstatus):
    for module in getattr(session.config, "_planar_arm_builds", []):
        module.stop_build()


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    if not _selected(config) or config.option.collectonly:
        return
    if TIMINGS:
        terminalreporter.write_line("seconds to an idle kernel after opening, and of Run All:")
        for line in timing_table():
            terminalreporter.write_line("  " + line)
    if PLAY_RATES:
        terminalreporter.write_line("Play, frames shown per second (the canvas's changes over 3 s):")
        for line in PLAY_RATES:
            terminalreporter.write_line("  " + line)
    took = time.monotonic() - _start
    verdict = "within" if took <= BUDGET_S else "OVER"
    terminalreporter.write_line(
        f"browser run: {took:.1f} s ({verdict} the {BUDGET_S} s budget); "
        f"screenshots and server logs in {ARTIFACTS}")


@pytest.fixture(scope="session")
def artifacts() -> Path:
    # Fresh each run, so that what is there is what this run saw (only our kinds of file
    # are removed, in case PLANAR_ARM_ARTIFACTS points somewhere shared).
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    for old in ARTIFACTS.iterdir():
        if old.is_file() and old.suffix in {".png", ".log", ".txt"}:
            old.unlink()
    return ARTIFACTS


@pytest.fixture(scope="session")
def browser():
    from playwright.sync_api import sync_playwright

    if not os.path.exists(CHROMIUM):
        pytest.fail(f"{CHROMIUM} is missing: apt-get install -y chromium")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture(scope="session")
def served_root(tmp_path_factory) -> Path:
    """The one folder the run's Lab and Voila serve: a copy of notebooks/ (test_projector
    adds its one-explorer notebooks to it)."""
    return copy_notebooks(tmp_path_factory.mktemp("served-root"))


@pytest.fixture(scope="session")
def lab(served_root, tmp_path_factory, artifacts):
    """One JupyterLab for the whole run (every notebook, the projector checks)."""
    home = tmp_path_factory.mktemp("lab-home")
    server, base, token = start_lab(served_root, home, artifacts / "jupyterlab.log")
    try:
        yield {"base": base, "token": token,
               "delete_sessions": lambda: delete_sessions(base, token)}
    finally:
        server.stop()


@pytest.fixture(scope="session")
def lab_page(lab, new_context):
    """One Lab page for the whole run: Lab boots once (the costly part). Yields (page,
    console); the console log is the page's, so a test reads it from its own first entry."""
    ctx = new_context()
    page = ctx.new_page()
    console = ConsoleLog(page)
    page.goto(f"{lab['base']}/lab?token={lab['token']}&reset")
    page.wait_for_function(
        "() => window.jupyterapp && window.jupyterapp.shell && "
        "document.querySelector('#jp-main-dock-panel') !== null", timeout=90_000)
    page.evaluate("async () => { await window.jupyterapp.restored; }")
    yield page, console
    ctx.close()


@pytest.fixture(scope="session")
def voila(served_root, tmp_path_factory, artifacts) -> str:
    """One Voila (tree mode) for the whole run; its base URL:
    /voila/render/NAME.ipynb runs a notebook of `served_root` in a fresh kernel."""
    server, base = start_voila_tree(served_root, tmp_path_factory.mktemp("voila-home"),
                                    artifacts / "voila.log")
    try:
        yield base
    finally:
        server.stop()


@pytest.fixture(scope="session")
def new_context(browser):
    """Fresh browser contexts that may talk to this machine only (the pages must not
    need the network)."""
    made = []

    def make():
        ctx = browser.new_context(viewport=VIEWPORT)
        ctx.route(lambda url: not url.startswith(LOCAL), lambda route: route.abort())
        made.append(ctx)
        return ctx

    yield make
    for ctx in made:
        try:
            ctx.close()
        except Exception:
            pass


LOCAL = ("http://127.0.0.1", "ws://127.0.0.1", "file://", "data:", "blob:", "about:")
