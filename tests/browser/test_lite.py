"""The JupyterLite site (``make lite``: build/lite/) in the browser, as a student meets it.

Serves the built site from 127.0.0.1 with a plain static file server and aborts every request
to another host (and fails if there was one): the site must run with no network. For each
notebook: open it (which must leave it unchanged: no "Save changes?" on closing it unrun),
Run All, wait until idle; then no error output, no warning, no unexpected console errors,
every widget view rendered, the checked cells' text equal to the stored outputs, a slider
moves the figure (by mouse, and by the keyboard's arrow keys), Play advances.
Each notebook's kernel-ready and Run All times go to timings.txt and the run's summary,
beside JupyterLab's.

PLANAR_ARM_LITE_DIR (default build/lite) points at another build. PLANAR_ARM_LITE_BUILD, a
shell command that builds build/lite (``make test-browser`` sets it to ``make lite``), runs
in the background from the start of the run (conftest), beside any Lab tests of the same run;
the site is served once it has finished (its output goes to build_lite.log in the artifacts
folder). ``make test-browser`` runs this module in a pytest of its own, beside the others.
"""
from __future__ import annotations

import json
import os
import subprocess
import tempfile
import time
from pathlib import Path

import pytest

from ._harness import (REPO, ConsoleLog, StaticServer, checked_outputs, log_timing, notebooks,
                       outputs_text, play_buttons, press_play)
from .test_lab import CELLS_JS, CLOSE_JS, OPEN_JS, RUN_ALL_JS, OpenNotebook, open_and_run, wait_kernel
# Lab's checks, collected here too: they take this module's `nb`, a notebook in the lite site
from .test_lab import (test_cells_run_without_errors, test_keys_on_an_explorers_controls_stay_with_them,  # noqa: F401
                       test_no_console_errors, test_plays_buttons_have_names, test_slider_drag_changes_figure,
                       test_slider_takes_arrow_keys, test_status_lines_are_read_out,
                       test_tab_leaves_the_figure, test_tab_leaves_the_notebooks_own_figures_too,
                       test_widgets_render)

LITE = Path(os.environ.get("PLANAR_ARM_LITE_DIR", REPO / "build" / "lite"))
NOTEBOOKS = notebooks()
RUN_ALL_TIMEOUT_MS = 240_000
BUILD_TIMEOUT_S = 900

_BUILD: dict = {}


def start_build() -> None:
    """Start PLANAR_ARM_LITE_BUILD in the background, if it is set (and PLANAR_ARM_LITE_DIR
    is not); conftest calls this as soon as the run is collected; idempotent."""
    command = os.environ.get("PLANAR_ARM_LITE_BUILD")
    if _BUILD or not command or "PLANAR_ARM_LITE_DIR" in os.environ:
        return
    log = tempfile.TemporaryFile("w+", encoding="utf-8")
    _BUILD.update(command=command, log=log, t0=time.monotonic(),
                  proc=subprocess.Popen(command, shell=True, cwd=REPO, stdout=log,
                                        stderr=subprocess.STDOUT, start_new_session=True))


def stop_build() -> None:
    """End a build that no test waited for (a run cut short)."""
    if _BUILD and _BUILD["proc"].poll() is None:
        os.killpg(_BUILD["proc"].pid, 9)
        _BUILD["proc"].wait(timeout=10)


def await_build(artifacts) -> None:
    """Wait for the background build (if one was started); fail if it failed."""
    if not _BUILD:
        return
    if "code" not in _BUILD:
        try:
            _BUILD["code"] = _BUILD["proc"].wait(timeout=BUILD_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            stop_build()
            _BUILD["code"] = f"not done after {BUILD_TIMEOUT_S} s"
        _BUILD["log"].seek(0)
        _BUILD["output"] = _BUILD["log"].read()
        _BUILD["log"].close()
        (artifacts / "build_lite.log").write_text(_BUILD["output"], encoding="utf-8")
        lines = _BUILD["output"].strip().splitlines() or ["no output"]
        log_timing(f"lite build ({_BUILD['command']}) in the background, awaited "
                   f"{time.monotonic() - _BUILD['t0']:.1f}s after its start: {lines[-1]}")
    assert _BUILD["code"] == 0, (f"{_BUILD['command']} failed ({_BUILD['code']}):\n"
                                 + _BUILD["output"][-4000:])


@pytest.fixture(scope="module")
def lite_site(artifacts):
    await_build(artifacts)
    if not (LITE / "lab" / "index.html").exists():
        pytest.fail(f"no JupyterLite site in {LITE}: run `make lite` first")
    with StaticServer(LITE) as base:
        yield base


@pytest.fixture(scope="module")
def lite_page(lite_site, browser, artifacts):
    """One lite page for every notebook; requests to other hosts aborted and recorded."""
    ctx = browser.new_context(viewport={"width": 1400, "height": 1300})
    elsewhere = []

    def route(r):
        url = r.request.url
        if url.startswith((lite_site + "/", "data:", "blob:")):
            if url.split("?")[0].endswith("/jupyter-lite.json"):
                # the tests read the app as window.jupyterapp (JupyterLab's own option)
                resp = r.fetch()
                config = resp.json()
                config["jupyter-config-data"]["exposeAppInBrowser"] = True
                return r.fulfill(response=resp, body=json.dumps(config))
            return r.continue_()
        elsewhere.append(url)
        return r.abort()

    ctx.route("**/*", route)
    page = ctx.new_page()
    console = ConsoleLog(page)
    t0 = time.monotonic()
    page.goto(f"{lite_site}/lab/index.html")
    page.wait_for_function(
        "() => window.jupyterapp && document.querySelector('#jp-main-dock-panel') !== null",
        timeout=90_000)
    page.evaluate("async () => { await window.jupyterapp.restored; }")
    log_timing(f"lite: app loaded in {time.monotonic() - t0:.1f}s")
    yield page, console, elsewhere
    console.dump(artifacts / "console.txt", "lite")
    ctx.close()


class LiteNotebook(OpenNotebook):
    app = "lite"


# Once the kernel has told the notebook about itself (JupyterLab then writes it into the
# metadata): whether the notebook counts as changed.
CHANGED_JS = """
async () => {
  const w = window.jupyterapp.shell.currentWidget;
  await w.sessionContext.session.kernel.info;
  await new Promise((done) => setTimeout(done, 200));
  return w.context.model.dirty;
}
"""


@pytest.fixture(scope="module", params=NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def nb(request, lite_page, artifacts):
    path = request.param
    page, console, _ = lite_page
    first_entry = len(console.entries)
    changed = []

    def mark(what):
        if what == "kernel":
            changed.append(page.evaluate(CHANGED_JS))

    cells, views, run_error = open_and_run(page, path, "lite", artifacts, kernel_timeout_s=120,
                                            run_all_timeout_ms=RUN_ALL_TIMEOUT_MS, mark=mark)
    opened = LiteNotebook(path, page, console, first_entry, cells, views, run_error, artifacts)
    opened.changed_by_opening = changed[0]
    opened.shot("ran")
    yield opened
    page.evaluate(CLOSE_JS)
    console.dump(artifacts / "console.txt", f"lite {path.stem}", first_entry)


def test_lite_checked_outputs_as_stored(nb):
    stored = checked_outputs(nb.path)
    ran = [outputs_text(c["outputs"]) for c in nb.cells if c["checked"]]
    assert len(ran) == len(stored), f"{len(stored)} checked cells stored, {len(ran)} in the page"
    differ = [f"checked cell {k}:\n--- stored\n{a}\n--- lite\n{b}"
              for k, (a, b) in enumerate(zip(stored, ran)) if a != b]
    assert not differ, "checked outputs differ from the stored ones:\n" + "\n".join(differ)


def test_lite_opening_a_notebook_changes_nothing(nb):
    """The site stores its notebooks with its kernel's metadata, so a student who opens one to read
    it and closes it is not asked "Save changes?"."""
    assert nb.changed_by_opening is False, "opening the notebook (before Run All) marked it as changed"


def test_lite_play_advances(nb):
    play = play_buttons(nb.page, nb.path)[0]
    res = press_play(nb.page, play, lambda tag, el: nb.shot(f"play0-{tag}", el))
    nb.log(f"play: readouts {res['readouts']}")
    assert res["advanced"], f"Play: the iterate counter did not advance ({res['readouts']})"
    if res["has_figure"]:
        assert res["figure_changed"], "Play: counter moved, figure did not"


def test_lite_no_request_left_the_machine(nb, lite_page):
    _, _, elsewhere = lite_page  # since the site was opened
    assert not elsewhere, "requests to other hosts (aborted):\n" + "\n".join(sorted(set(elsewhere)))


def test_lite_a_new_notebook_may_start_with_the_magic_alone(lite_page, artifacts):
    """An instructor's own notebook in the site, `%matplotlib widget` alone in its first cell, runs
    as in JupyterLab (Pyodide loads a package for a cell that imports it; the magic imports none)."""
    page, _, _ = lite_page
    name = "instructor-notebook.ipynb"
    cells = [{"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [], "source": s}
             for s in ("%matplotlib widget", "from planar_arm import widgets\nwidgets.fk_explorer()")]
    content = {"cells": cells, "nbformat": 4, "nbformat_minor": 5, "metadata": {
        "kernelspec": {"name": "python", "display_name": "Python (Pyodide)", "language": "python"}}}
    page.evaluate("async ([name, content]) => { await window.jupyterapp.serviceManager.contents.save("
                  "name, {type: 'notebook', format: 'json', content}); }", [name, content])
    page.evaluate(OPEN_JS, name)
    wait_kernel(page, name, 120)
    page.evaluate(RUN_ALL_JS, RUN_ALL_TIMEOUT_MS)
    wait_kernel(page, name, 60)
    errors = [c["errors"] for c in page.evaluate(CELLS_JS) if c["errors"]]
    figures = page.evaluate("() => window.jupyterapp.shell.currentWidget.node.querySelectorAll("
                            "'.planar-arm .jupyter-matplotlib-canvas-div canvas').length")
    page.screenshot(path=str(artifacts / "lite-instructor-notebook.png"))
    page.evaluate(CLOSE_JS)
    assert not errors, f"a new notebook with the magic alone in its first cell failed: {errors}"
    assert figures, "the explorer's ipympl figure is not on the page"
