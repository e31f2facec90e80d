"""Projector mode as the lecture hall sees it: every explorer fits one screen.

Each explorer factory of :mod:`planar_arm.widgets` is built with ``projector=True`` in a
one-cell notebook and shown in Voilà (code hidden, as ``make present`` serves it) and in
JupyterLab (side panel collapsed), at 1280×720 and then, in the same page, 1920×1080 (so
the figure must also follow a resized window). With the explorer's top scrolled to the
top of the screen, the test asserts:

* the run controls (every slider and dropdown), the figure, the status line and the
  player are all inside the viewport, with no horizontal overflow (the table of iterates
  may sit below the fold);
* the explorer's height, from its top to the lowest of those parts, is within the
  viewport's (what lies below them, the table of iterates or the FK's matrices, is not);
* no text in it is smaller than 18 px.

The run's one Voilà server (tree mode) and one Lab page (conftest's) serve every explorer.
The measurements go to ``projector.txt`` and the screenshots to ``projector-*.png`` in the
artifacts folder.
A last check opens one explorer on a HiDPI screen (device scale factor 2): the canvas must
carry twice as many pixels as it takes CSS pixels, i.e. stay sharp.
"""
from __future__ import annotations

import base64
import importlib.util
import json
import time

import pytest
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from ._harness import (ARTIFACTS, REPO, VIEWPORT, ConsoleLog, kernel_caught_up, log_timing,
                       wait_stable)

EXPLORERS = ["fk_explorer", "jacobian_explorer", "ik_explorer", "race", "family_explorer",
             "basin_explorer"]
# What each must show besides its controls (the FK explorer has no status line: its
# numbers sit among the controls).
SHOWS = {"fk_explorer": {"figure"}, "jacobian_explorer": {"figure", "status"},
         "basin_explorer": {"figure", "status"}}
IK_SHOWS = {"figure", "status", "player"}
VIEWPORTS = [(1280, 720), (1920, 1080)]
# Values with the widest readouts ("−179.9", "0.00123"): at 20 px a readout clipped them ("0.0010(").
ARGUMENTS = {"fk_explorer": ", q0_deg=(-179.9, 0, 8)", "basin_explorer": ', method="gradient", alpha=0.00123'}
# A 1280×720 projector at 150 % browser zoom: the race's controls fill the screen above its figure.
ZOOMED = (853, 480)
ZOOMED_EXPLORERS = ("ik_explorer", "race")     # controls above the figure, and beside it
MIN_FONT_PX = 18
LOCAL = ("http://127.0.0.1", "ws://127.0.0.1", "data:", "blob:", "about:")  # as conftest's
SLACK_PX = 1  # sub-pixel rounding of the boxes

# Everything the test needs to know about one explorer on screen. `scroller` is the
# element that scrolls the page (Lab's notebook panel; Voilà's document).
MEASURE_JS = """
() => {
  const root = document.querySelector('.planar-arm');
  if (!root) return null;
  let scroller = root.parentElement;
  while (scroller && scroller !== document.body) {
    const oy = getComputedStyle(scroller).overflowY;
    if ((oy === 'auto' || oy === 'scroll') && scroller.scrollHeight > scroller.clientHeight) break;
    scroller = scroller.parentElement;
  }
  if (!scroller || scroller === document.body) scroller = document.scrollingElement;
  root.scrollIntoView({block: 'start'});
  const s = scroller === document.scrollingElement
    ? {left: 0, top: 0, right: window.innerWidth, bottom: window.innerHeight}
    : scroller.getBoundingClientRect();
  const vp = {left: Math.max(0, s.left), top: Math.max(0, s.top),
              right: Math.min(window.innerWidth, s.right),
              bottom: Math.min(window.innerHeight, s.bottom)};
  const box = (el) => { const r = el.getBoundingClientRect();
                        return {left: r.left, top: r.top, right: r.right, bottom: r.bottom,
                                width: r.width, height: r.height}; };
  const shown = (el) => el.getClientRects().length > 0 &&
                        getComputedStyle(el).visibility !== 'hidden';
  const fig = root.querySelector('.jupyter-matplotlib-canvas-div, .widget-image');
  const canvas = root.querySelector('.jupyter-matplotlib-canvas-div canvas');
  const status = Array.from(root.querySelectorAll('.widget-html-content > div'))
                      .find((d) => /^\\s*[\\u2713\\u26a0\\u2717]/.test(d.textContent));
  const parts = {figure: fig, status: status, player: root.querySelector('.widget-play')};
  root.querySelectorAll('.widget-slider, .widget-dropdown').forEach((c, i) => {
    if (!c.closest('.widget-play') && shown(c)) parts['control ' + i + ' ' +
      (c.querySelector('.widget-label') || c).textContent.trim()] = c;
  });
  const outside = [], missing = [];
  let bottom = root.getBoundingClientRect().top;
  for (const [name, el] of Object.entries(parts)) {
    if (!el) { missing.push(name); continue; }
    const b = box(el);
    bottom = Math.max(bottom, b.bottom);
    if (b.left < vp.left - %(slack)d || b.right > vp.right + %(slack)d ||
        b.top < vp.top - %(slack)d || b.bottom > vp.bottom + %(slack)d)
      outside.push(name + ': ' + [b.left, b.top, b.right, b.bottom].map(Math.round).join(','));
  }
  // the smallest text: every element with its own visible text
  let minFont = Infinity, minWhat = '';
  const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const el = n.parentElement;
    if (!n.textContent.trim() || !shown(el)) continue;
    const px = parseFloat(getComputedStyle(el).fontSize);
    if (px < minFont) { minFont = px; minWhat = n.textContent.trim().slice(0, 30); }
  }
  const clipped = Array.from(root.querySelectorAll('.widget-readout')).filter(
    (r) => shown(r) && r.scrollWidth > r.clientWidth + %(slack)d).map((r) => r.textContent);
  const room = root.querySelector('.planar-arm-room input');
  // ipympl draws its resize handle into the bottom right corner of its top canvas
  const top = root.querySelectorAll('.jupyter-matplotlib-canvas-div canvas')[1];
  const handle = top && top.getContext('2d').getImageData(top.width - 4, top.height - 4, 1, 1).data[3] > 0;
  const area = root.closest('.jp-OutputArea-output') || document.documentElement;
  const column = root.querySelector('.planar-arm-figure');   // scrolls on its own (4 px did, under Play)
  const ex = box(root);
  ex.shown = bottom - ex.top;  // down to the lowest part that must be seen
  return {vp, explorer: ex, figure: fig ? box(fig) : null, outside, missing,
          canvasPixels: canvas ? [canvas.width, canvas.height] : null,
          hOverflow: Math.max(0, area.scrollWidth - area.clientWidth,
                              column ? column.scrollWidth - column.clientWidth : 0,
                              document.documentElement.scrollWidth - window.innerWidth),
          minFont, minWhat, clipped, dpr: window.devicePixelRatio, room: room && room.value,
          figureText: room ? parseFloat(room.placeholder) : null, handle: !!handle};
}
""" % {"slack": SLACK_PX}


def write_notebooks(folder):
    """One notebook per explorer: the call, in projector mode, and nothing else."""
    for name in EXPLORERS:
        nb = {"nbformat": 4, "nbformat_minor": 5,
              "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3",
                                          "language": "python"}},
              "cells": [{"cell_type": "code", "id": "explorer", "metadata": {},
                         "execution_count": None, "outputs": [],
                         "source": "%matplotlib widget\nfrom planar_arm import widgets\n"
                                   f"widgets.{name}(projector=True{ARGUMENTS.get(name, '')})"}]}
        (folder / f"{name}.ipynb").write_text(json.dumps(nb), encoding="utf-8")
    return folder


def write_presenter_page(folder, nb="05"):
    """What ``make present NB=05`` serves, written into `folder`; returns its name."""
    spec = importlib.util.spec_from_file_location("present", REPO / "tools" / "present.py")
    present = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(present)
    path = present.find_notebook(nb)
    import nbformat
    nbformat.write(present.presenter_page(path), folder / f"{path.stem}-present.ipynb")
    return f"{path.stem}-present.ipynb"


RESULTS: list[dict] = []


def record(app, name, size, m):
    missing = sorted(SHOWS.get(name, IK_SHOWS) & set(m["missing"]))
    row = {"app": app, "explorer": name, "viewport": f"{size[0]}x{size[1]}",
           "height": round(m["explorer"]["shown"]), "full_height": round(m["explorer"]["height"]),
           "room": round(m["vp"]["bottom"] - m["vp"]["top"]),
           "figure_right": round(m["figure"]["right"]) if m["figure"] else None,
           "fits": not m["outside"] and m["hOverflow"] == 0 and not missing,
           "min_font": m["minFont"], "figure_text": m["figureText"], "room_css": m["room"],
           "corner_handle": m["handle"], "missing": missing,
           "outside": m["outside"], "h_overflow": m["hOverflow"], "smallest": m["minWhat"],
           "clipped": m["clipped"]}
    RESULTS.append(row)
    with open(ARTIFACTS / "projector.txt", "a", encoding="utf-8") as out:
        out.write(json.dumps(row, ensure_ascii=False) + "\n")
    return row


# Whether the figure is no wider than the room the page last reported (the kernel has
# resized it: under load that can take longer than the figure stays still).
FOLLOWED_JS = """() => { const root = document.querySelector('.planar-arm');
  const room = root && root.querySelector('.planar-arm-room input');
  const fig = root && root.querySelector('.jupyter-matplotlib-canvas-div, .widget-image');
  return !room || !room.value || !fig
    || fig.getBoundingClientRect().width <= parseFloat(room.value) + 6; }"""


def settle(page):
    """Let the figure follow the window: wait until the explorer's figure stops changing."""
    page.wait_for_timeout(300)
    kernel_caught_up(page)  # in Lab: the kernel has resized the figure, however slow it is
    try:
        page.wait_for_function(FOLLOWED_JS, timeout=8000)
    except PlaywrightTimeout:
        pass                        # measured as it is: the check reports it
    wait_stable(page, page.locator(".planar-arm").first.element_handle(), quiet_ms=700,
                timeout_ms=8000)


# Headless chromium can keep compositing a canvas's old texture, stretched to its new size,
# after the canvas was resized and redrawn (its pixels, read back, are the new ones); a
# style change makes it paint the canvas again before the picture is taken.
REPAINT_JS = """() => document.querySelectorAll('.planar-arm canvas').forEach((c) => {
  c.style.opacity = c.style.opacity === '0.999' ? '1' : '0.999'; })"""


# What the figure's canvas holds, read back (to tell a stale composite from a wrong picture).
CANVAS_JS = """() => { const c = document.querySelector('.planar-arm .jupyter-matplotlib-canvas-div canvas');
  return c ? c.toDataURL('image/png') : null; }"""


def shoot(page, path):
    page.evaluate(REPAINT_JS)
    page.wait_for_timeout(250)
    page.screenshot(path=str(path))
    url = page.evaluate(CANVAS_JS)
    if url:
        path.with_name(path.stem + "-canvas.png").write_bytes(base64.b64decode(url.split(",", 1)[1]))


def measure_both(page, app, name):
    rows = []
    for size in VIEWPORTS:
        page.set_viewport_size({"width": size[0], "height": size[1]})
        settle(page)
        m = page.evaluate(MEASURE_JS)
        assert m is not None, f"{app} {name}: no explorer on the page"
        shoot(page, ARTIFACTS / f"projector-{app}-{name}-{size[0]}x{size[1]}.png")
        rows.append(record(app, name, size, m))
    return rows


def measure_with_file_browser(page, name, size=(1400, 1000)):
    page.evaluate("() => window.jupyterapp.shell.expandLeft('filebrowser')")
    page.set_viewport_size({"width": size[0], "height": size[1]})
    try:
        settle(page)
        m = page.evaluate(MEASURE_JS)
        shoot(page, ARTIFACTS / f"projector-lab-{name}-{size[0]}x{size[1]}-file-browser.png")
    finally:
        page.evaluate("() => window.jupyterapp.shell.collapseLeft()")
    return record("lab, file browser open", name, size, m)


def measure_zoomed(page, name):
    """The explorer at :data:`ZOOMED`, where its controls leave no room below them on screen."""
    page.set_viewport_size({"width": ZOOMED[0], "height": ZOOMED[1]})
    settle(page)
    m = page.evaluate(MEASURE_JS)
    shoot(page, ARTIFACTS / f"projector-lab-{name}-{ZOOMED[0]}x{ZOOMED[1]}.png")
    page.set_viewport_size({"width": VIEWPORTS[0][0], "height": VIEWPORTS[0][1]})
    return record("lab, zoomed", name, ZOOMED, m)


def check(rows):
    bad = []
    for r in rows:
        where = f"{r['app']} {r['explorer']} at {r['viewport']}"
        if r["missing"]:
            bad.append(f"{where}: not on the page: {', '.join(r['missing'])}")
        if r["outside"]:
            bad.append(f"{where}: outside the screen: {'; '.join(r['outside'])}")
        if r["h_overflow"]:
            bad.append(f"{where}: {r['h_overflow']} px of horizontal overflow")
        if r["clipped"]:
            bad.append(f"{where}: readouts too narrow for their values: {r['clipped']}")
        if r["height"] > r["room"] + SLACK_PX:
            bad.append(f"{where}: {r['height']} px tall in {r['room']} px of screen")
        if r["min_font"] < MIN_FONT_PX:
            bad.append(f"{where}: text of {r['min_font']} px ({r['smallest']!r})")
        if not r["figure_text"] >= MIN_FONT_PX:
            bad.append(f"{where}: figure text of {r['figure_text']} px")
        if r["corner_handle"]:
            bad.append(f"{where}: the canvas shows its resize handle (the room sizes the figure)")
    assert not bad, "\n".join(bad)


@pytest.fixture(scope="module")
def explorer_notebooks(served_root):
    """The explorers' notebooks and the presenter's page, in the folder that the run's
    one Lab and one Voila serve (conftest)."""
    folder = write_notebooks(served_root)
    write_presenter_page(folder)
    return folder


@pytest.fixture(scope="module")
def voila(voila, explorer_notebooks):
    """The run's Voila (conftest's), once it has the explorers' notebooks to serve."""
    return voila


def open_voila(ctx, base, name):
    page = ctx.new_page()
    console = ConsoleLog(page)
    page.set_viewport_size({"width": VIEWPORTS[0][0], "height": VIEWPORTS[0][1]})
    page.goto(f"{base}/voila/render/{name}.ipynb", timeout=120_000)
    page.wait_for_selector(".planar-arm .jupyter-matplotlib-canvas-div canvas, .planar-arm img",
                           timeout=120_000)
    return ctx, page, console


@pytest.mark.parametrize("name", EXPLORERS)
def test_voila_projector_fits(name, voila, new_context):
    t0 = time.monotonic()
    ctx, page, console = open_voila(new_context(), voila, name)
    try:
        rows = measure_both(page, "voila", name)
        assert not console.unexpected(), "JavaScript errors:\n" + "\n".join(console.unexpected())
    finally:
        ctx.close()
    log_timing(f"projector voila {name}: {time.monotonic() - t0:.1f}s")
    check(rows)


@pytest.fixture(scope="module")
def lab_projector(explorer_notebooks, lab_page):
    """The run's Lab page (conftest's), at the first viewport with the side panel
    collapsed; given back as it was."""
    page, console = lab_page
    page.set_viewport_size({"width": VIEWPORTS[0][0], "height": VIEWPORTS[0][1]})
    page.evaluate("() => window.jupyterapp.shell.collapseLeft()")
    yield page, console
    page.evaluate("() => window.jupyterapp.shell.expandLeft()")
    page.set_viewport_size(VIEWPORT)


RUN_JS = """
async (path) => {
  const app = window.jupyterapp;
  const panel = await app.commands.execute('docmanager:open', {path, factory: 'Notebook'});
  await panel.sessionContext.ready;
  await app.commands.execute('notebook:run-all-cells');
}
"""

CLOSE_JS = """
async () => {
  const w = window.jupyterapp.shell.currentWidget;
  w.context.model.dirty = false;
  try { await w.sessionContext.shutdown(); } catch (e) { }
  w.dispose();
  await new Promise((done) => setTimeout(done, 300));
}
"""


@pytest.mark.parametrize("name", EXPLORERS)
def test_lab_projector_fits(name, lab_projector):
    page, console = lab_projector
    first = len(console.entries)
    t0 = time.monotonic()
    page.set_viewport_size({"width": VIEWPORTS[0][0], "height": VIEWPORTS[0][1]})
    page.evaluate(RUN_JS, f"{name}.ipynb")
    page.wait_for_selector(".planar-arm .jupyter-matplotlib-canvas-div canvas, .planar-arm img",
                           timeout=120_000)
    try:
        rows = measure_both(page, "lab", name)
        if name == "race":  # as the issue measured it: 1400×1000 with the file browser open
            rows.append(measure_with_file_browser(page, name))
        if name in ZOOMED_EXPLORERS:
            zoomed = measure_zoomed(page, name)
    finally:
        page.evaluate(CLOSE_JS)
    log_timing(f"projector lab {name}: {time.monotonic() - t0:.1f}s")
    unexpected = console.unexpected(first)
    assert not unexpected, "JavaScript errors:\n" + "\n".join(unexpected)
    check(rows)
    if name in ZOOMED_EXPLORERS:    # the figure fits the width (the race's kept its first 1334 px;
        assert zoomed["h_overflow"] == 0 and zoomed["room_css"], zoomed   # ik_explorer's was cut off)


def test_voila_projector_sharp_on_hidpi(voila, browser):
    """On a screen with two device pixels per CSS pixel the canvas carries both."""
    ctx = browser.new_context(viewport={"width": 1280, "height": 720}, device_scale_factor=2)
    ctx.route(lambda url: not url.startswith(LOCAL), lambda route: route.abort())
    ctx, page, _ = open_voila(ctx, voila, "ik_explorer")
    try:
        settle(page)
        m = page.evaluate(MEASURE_JS)
        shoot(page, ARTIFACTS / "projector-voila-ik_explorer-hidpi.png")
    finally:
        ctx.close()
    w, h = m["canvasPixels"]
    assert m["dpr"] == 2
    assert abs(w - 2 * m["figure"]["width"]) <= 6 and abs(h - 2 * m["figure"]["height"]) <= 6, m


def test_presenter_page_opens_on_the_explorer(voila, explorer_notebooks, new_context):
    """``make present NB=05``: the race on screen at once, the notes one click below."""
    page_name = next(p.name for p in explorer_notebooks.glob("*-present.ipynb"))
    ctx = new_context()
    try:
        _, page, console = open_voila(ctx, voila, page_name[:-len(".ipynb")])
        settle(page)
        m = page.evaluate(MEASURE_JS)
        page.evaluate("() => window.scrollTo(0, 0)")
        shoot(page, ARTIFACTS / "projector-voila-presenter-05.png")
        top = page.evaluate("() => document.querySelector('.planar-arm').getBoundingClientRect().top")
        row = record("voila", "presenter 05 (race)", VIEWPORTS[0], m)
        page.get_by_text("the notebook's notes").click()
        page.wait_for_timeout(500)
        heading = page.evaluate("() => document.getElementById('The-notebook').getBoundingClientRect().top")
        shoot(page, ARTIFACTS / "projector-voila-presenter-05-notes.png")
        assert not console.unexpected(), "JavaScript errors:\n" + "\n".join(console.unexpected())
    finally:
        ctx.close()
    assert top < 100, f"the explorer starts {top:.0f} px down the presenter's page"
    check([row])
    assert abs(heading) < 40, f"after the click the notes' heading is at {heading:.0f} px"


OWN_PLOT = ("%matplotlib widget\nfrom planar_arm import plotting\nplotting.set_projector(True)\n"
            "fig, axes = plotting.subplots(1, 2, figsize=(9, 3.8))")
OWN_PLOT_JS = """() => {
  const out = document.querySelector('.jp-NotebookPanel:not(.lm-mod-hidden) .jp-OutputArea-output:has(canvas)');
  return out && [out.scrollWidth - out.clientWidth, out.querySelector('canvas').getBoundingClientRect().width];
}"""


def test_lab_projector_a_notebooks_own_plot_fits_its_output(explorer_notebooks, lab_projector):
    """A notebook's own plot grows in projector mode (plotting.subplots), but no wider than a
    cell's output at 1280×720 with the side bar collapsed: at 1150 px it scrolled sideways. (Here
    the scroll bars overlay; a desktop's 15 px one narrows the output to 1085 px, which WIDEST
    leaves room for.)"""
    page, console = lab_projector
    nb = {"nbformat": 4, "nbformat_minor": 5, "metadata": {"kernelspec": {
          "name": "python3", "display_name": "Python 3", "language": "python"}},
          "cells": [{"cell_type": "code", "id": "plot", "metadata": {}, "execution_count": None,
                     "outputs": [], "source": OWN_PLOT}]}
    (explorer_notebooks / "own_plot.ipynb").write_text(json.dumps(nb), encoding="utf-8")
    page.set_viewport_size({"width": VIEWPORTS[0][0], "height": VIEWPORTS[0][1]})
    page.evaluate(RUN_JS, "own_plot.ipynb")
    try:
        page.wait_for_function(OWN_PLOT_JS, timeout=120_000)
        page.wait_for_timeout(2000)                     # ipympl's first picture, at its size
        overflow, width = page.evaluate(OWN_PLOT_JS)
    finally:
        page.evaluate(CLOSE_JS)
    assert width > 1000 and overflow == 0, f"the plot is {width} px wide, {overflow} px wider than its output"
