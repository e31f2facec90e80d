"""The JupyterLite site (``make lite``: build/lite/) in the browser, as a student meets it.

Serves the built site from 127.0.0.1 with a plain static file server and aborts every request
to another host (and fails if there was one): the site must run with no network. For each
notebook: open it, Run All, wait until idle; then no error output, no unexpected console
errors, every widget view rendered, the checked cells' text equal to the stored outputs,
a slider moves the figure (by mouse, and by the keyboard's arrow keys), Play advances.
Each notebook's kernel-ready and Run All times go to timings.txt and the run's summary,
beside JupyterLab's.

PLANAR_ARM_LITE_DIR (default build/lite) points at another build.
"""
from __future__ import annotations

import functools
import http.server
import json
import os
import threading
import time
from pathlib import Path

import pytest

from ._harness import (REPO, ConsoleLog, checked_outputs, log_timing, needs_play, notebooks,
                       outputs_text, press_arrow_key, press_play, record_timing, try_sliders, unrendered,
                       uses_widgets)
from .test_lab import CELLS_JS, OPEN_JS, RUN_ALL_JS, wait_kernel, wait_views

LITE = Path(os.environ.get("PLANAR_ARM_LITE_DIR", REPO / "build" / "lite"))
NOTEBOOKS = notebooks()
RUN_ALL_TIMEOUT_MS = 240_000

# The text of each checked cell's outputs as the page's model holds them (the cells'
# order in the stored notebook is the order here).
CHECKED_JS = """
() => {
  const cells = window.jupyterapp.shell.currentWidget.content.model.cells;
  const out = [];
  for (let i = 0; i < cells.length; i++) {
    const c = cells.get(i);
    if (c.type !== 'code') continue;
    if (!c.sharedModel.getSource().split('\\n').some((l) => l.trim() === '# NBVAL_CHECK_OUTPUT'))
      continue;
    out.push({index: i, outputs: c.outputs.toJSON()});
  }
  return out;
}
"""

CLOSE_JS = """
async () => {
  const w = window.jupyterapp.shell.currentWidget;
  if (!w || !w.context) return;
  w.context.model.dirty = false;
  try { await w.sessionContext.shutdown(); } catch (e) { /* nothing to clean up */ }
  w.dispose();
  for (let i = 0; i < 3; i++) await new Promise((done) => requestAnimationFrame(done));
  await new Promise((done) => setTimeout(done, 300));
}
"""


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".mjs": "text/javascript",
                      ".json": "application/json"}

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def lite_site():
    if not (LITE / "lab" / "index.html").exists():
        pytest.fail(f"no JupyterLite site in {LITE}: run `make lite` first")
    handler = functools.partial(_QuietHandler, directory=str(LITE))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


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


class LiteNotebook:
    def __init__(self, path, page, console, first_entry, run_error, shots):
        self.path, self.name, self.page, self.console = path, path.stem, page, console
        self.first_entry, self.run_error, self.shots = first_entry, run_error, shots
        self.cells = page.evaluate(CELLS_JS)
        self.views = wait_views(page) if any(c["widgets"] for c in self.cells) else []

    def shot(self, tag, element=None):
        path = self.shots / f"lite-{self.name}-{tag}.png"
        try:
            el = element.as_element() if element is not None else None
            (el or self.page).screenshot(path=str(path))
        except Exception:  # scrolled away or detached: the page
            self.page.screenshot(path=str(path))


@pytest.fixture(scope="module", params=NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def nb(request, lite_page, artifacts):
    path = request.param
    page, console, _ = lite_page
    first_entry = len(console.entries)
    t0 = time.monotonic()
    page.evaluate(OPEN_JS, path.name)
    try:
        wait_kernel(page, path.name, timeout_s=120)
    except Exception:
        page.screenshot(path=str(artifacts / f"lite-{path.stem}-no-kernel.png"))
        raise
    kernel_s = time.monotonic() - t0
    run_error = None
    try:
        page.evaluate(RUN_ALL_JS, RUN_ALL_TIMEOUT_MS)
        wait_kernel(page, path.name, 60)
    except Exception as exc:  # reported by test_lite_cells_run_without_errors
        run_error = str(exc).splitlines()[0]
    run_s = time.monotonic() - t0 - kernel_s
    record_timing("lite", path.stem, kernel_s, run_s)
    opened = LiteNotebook(path, page, console, first_entry, run_error, artifacts)
    opened.shot("ran")
    yield opened
    page.evaluate(CLOSE_JS)
    console.dump(artifacts / "console.txt", f"lite {path.stem}", first_entry)


def test_lite_cells_run_without_errors(nb):
    assert nb.run_error is None, f"run-all failed: {nb.run_error}"
    errors = [f"cell {c['index']} ({c['head']!r}): {e}" for c in nb.cells for e in c["errors"]]
    assert not errors, "error outputs:\n" + "\n".join(errors)
    unrun = [f"cell {c['index']} ({c['head']!r})" for c in nb.cells
             if not c["empty"] and c["count"] is None]
    assert not unrun, "cells that never ran:\n" + "\n".join(unrun)


def test_lite_checked_outputs_as_stored(nb):
    stored = checked_outputs(nb.path)
    ran = [outputs_text(c["outputs"]) for c in nb.page.evaluate(CHECKED_JS)]
    assert len(ran) == len(stored), f"{len(stored)} checked cells stored, {len(ran)} in the page"
    differ = [f"checked cell {k}:\n--- stored\n{a}\n--- lite\n{b}"
              for k, (a, b) in enumerate(zip(stored, ran)) if a != b]
    assert not differ, "checked outputs differ from the stored ones:\n" + "\n".join(differ)


def test_lite_widgets_render(nb):
    views = sum(c["widgets"] for c in nb.cells)
    if not views and not uses_widgets(nb.path):
        pytest.skip("no widgets in this notebook")
    assert views, "the source uses widgets but no cell shows a widget view"
    bad = unrendered(nb.views)
    assert not bad, "widget views that did not render:\n" + "\n".join(bad)


def test_lite_slider_mouse_and_keyboard(nb):
    outputs = nb.page.locator(".jp-OutputArea-output:has(.widget-slider .noUi-handle)")
    with_figure = [outputs.nth(k).element_handle() for k in range(outputs.count())]
    with_figure = [o for o in with_figure if o.query_selector("canvas, img")]
    if not with_figure:
        pytest.skip("no slider beside a figure in this notebook")
    out = with_figure[0]   # the first explorer: the mouse, then the keyboard
    sliders = out.query_selector_all(".widget-slider")
    result = try_sliders(nb.page, sliders, lambda tag, el: nb.shot(f"w0-{tag}", el))
    log_timing(f"  lite {nb.name} drag: " + "; ".join(result["tried"]))
    assert result["ok"], "no slider drag changed the figure:\n  " + "\n  ".join(result["tried"])
    key = press_arrow_key(nb.page, sliders, lambda tag, el: nb.shot(f"w0-{tag}", el))
    log_timing(f"  lite {nb.name} keyboard: {key['tried']}")
    assert key["ok"], f"ArrowRight on a focused slider handle: {key['tried']}"


def test_lite_play_advances(nb):
    plays = nb.page.locator(".jupyter-widgets.widget-play")
    if plays.count() == 0:
        if needs_play(nb.path):
            pytest.fail("the notebook builds an animation, but no Play button rendered")
        pytest.skip("no Play button in this notebook")
    play = plays.nth(0).element_handle()
    res = press_play(nb.page, play, lambda tag, el: nb.shot(f"play0-{tag}", el))
    log_timing(f"  lite {nb.name} play: readouts {res['readouts']}")
    assert res["advanced"], f"Play: the iterate counter did not advance ({res['readouts']})"
    if res["has_figure"]:
        assert res["figure_changed"], "Play: counter moved, figure did not"


def test_lite_no_console_errors(nb):
    unexpected = nb.console.unexpected(nb.first_entry)
    assert not unexpected, "JavaScript errors:\n" + "\n".join(unexpected)


def test_lite_no_request_left_the_machine(nb, lite_page):
    _, _, elsewhere = lite_page  # since the site was opened
    assert not elsewhere, "requests to other hosts (aborted):\n" + "\n".join(sorted(set(elsewhere)))
