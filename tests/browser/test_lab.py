"""Every notebook in JupyterLab, as a student meets it: run all, move a slider, press Play.

One Lab server and one Lab page for the whole run (conftest's ``lab`` and ``lab_page``);
each notebook is opened in it once and shared by the checks below (pytest runs them
notebook by notebook, in this order), then closed and its kernel shut down.
"""
from __future__ import annotations

import re
import time

import pytest

from ._harness import (PLAY_RATES, explorer_sliders, log_timing, notebooks, play_buttons, press_arrow_key,
                       press_play, record_timing, slider_outputs, try_sliders, unrendered, uses_widgets,
                       wait_changed, wait_stable)

NOTEBOOKS = notebooks()
RUN_ALL_TIMEOUT_MS = 150_000

KERNEL_READY_JS = """
(path) => {
  const app = window.jupyterapp;
  const w = app && app.shell.currentWidget;
  if (!w || !w.sessionContext || !w.context || w.context.path !== path) return false;
  const s = w.sessionContext.session;
  return !!(s && s.kernel && s.kernel.connectionStatus === 'connected'
            && s.kernel.status === 'idle');
}
"""

RUN_ALL_JS = """
async (ms) => {
  const run = window.jupyterapp.commands.execute('notebook:run-all-cells');
  const late = new Promise((_, reject) =>
    setTimeout(() => reject(new Error('run-all not done after ' + ms + ' ms')), ms));
  return await Promise.race([run, late]);
}
"""

OPEN_JS = """
async (path) => {
  const app = window.jupyterapp;
  await app.commands.execute('docmanager:open', {path, factory: 'Notebook'});
}
"""

CLOSE_JS = """
async () => {
  const w = window.jupyterapp.shell.currentWidget;
  if (!w || !w.context) return;
  w.context.model.dirty = false;  // a copy: nothing to save, no "unsaved changes" dialog
  try { await w.sessionContext.shutdown(); } catch (e) { /* the REST call cleans up */ }
  w.dispose();
  // let what the disposal schedules run now, in this notebook's time, not the next one's
  for (let i = 0; i < 3; i++) await new Promise((done) => requestAnimationFrame(done));
  await new Promise((done) => setTimeout(done, 300));
}
"""

CELLS_JS = """
() => {
  const cells = window.jupyterapp.shell.currentWidget.content.model.cells;
  const out = [];
  for (let i = 0; i < cells.length; i++) {
    const c = cells.get(i);
    if (c.type !== 'code') continue;
    const src = c.sharedModel.getSource();
    const outputs = c.outputs.toJSON();
    out.push({
      index: i, count: c.executionCount, empty: src.trim() === '',
      head: src.split('\\n')[0].slice(0, 70),
      errors: outputs.filter((o) => o.output_type === 'error')
                     .map((o) => o.ename + ': ' + o.evalue),
      stderr: outputs.filter((o) => o.output_type === 'stream' && o.name === 'stderr')
                     .map((o) => o.text).join(''),
      widgets: outputs.filter((o) => o.data &&
                              o.data['application/vnd.jupyter.widget-view+json']).length,
      checked: src.split('\\n').some((l) => l.trim() === '# NBVAL_CHECK_OUTPUT'),
    });
    if (out[out.length - 1].checked) out[out.length - 1].outputs = outputs;
  }
  return out;
}
"""


# Every widget-view output of the model and what its view shows in the page. These read
# textContent, not innerText: Lab's default windowing (content-visibility) leaves cells
# out of the viewport unrendered, and innerText skips them.
WIDGET_VIEWS_JS = """
() => {
  const MIME = 'application/vnd.jupyter.widget-view+json';
  const nb = window.jupyterapp.shell.currentWidget.content;
  const out = [];
  nb.widgets.forEach((cell, index) => {
    if (cell.model.type !== 'code') return;
    const area = cell.outputArea;
    for (let j = 0; j < area.model.length; j++) {
      if (!area.model.get(j).data[MIME]) continue;
      const node = area.widgets[j] ? area.widgets[j].node : null;
      const text = node ? node.textContent.trim() : '';
      // a box's element comes first and its children's views after it (asynchronously):
      // rendered once it shows something, text or a picture
      const shown = !!(node && node.querySelector('.jupyter-widgets')
                       && (text || node.querySelector('canvas, img')));
      out.push({cell: index, rendered: shown, text: text.slice(0, 120)});
    }
  });
  return out;
}
"""

WIDGET_ELEMENTS_JS = "() => document.querySelectorAll('.jp-OutputArea-output .jupyter-widgets').length"

OUTPUTS_SAY_JS = """
(text) => Array.from(document.querySelectorAll('.jp-Notebook .jp-OutputArea'))
               .some((n) => n.textContent.includes(text))
"""


def wait_kernel(page, name, timeout_s=90):
    """Wait for the notebook's kernel; a notebook stored without kernel metadata makes
    Lab ask which kernel to use: take the default it proposes (this env's Python)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if page.evaluate(KERNEL_READY_JS, name):
            return
        dialog = page.locator(".jp-Dialog:has-text('Select Kernel')")
        if dialog.count():
            dialog.locator(".jp-Dialog-button.jp-mod-accept").click()
        page.wait_for_timeout(200)
    raise TimeoutError(f"{name}: no idle kernel after {timeout_s} s")


def wait_views(page, timeout_s=30):
    """Wait until every widget view of the notebook has rendered (they render
    asynchronously after the kernel went idle); return what the views show."""
    deadline = time.monotonic() + timeout_s
    views = page.evaluate(WIDGET_VIEWS_JS)
    while unrendered(views) and time.monotonic() < deadline:
        page.wait_for_timeout(200)
        views = page.evaluate(WIDGET_VIEWS_JS)
    # and until they stop growing: a box's children render after it, one by one
    count, steady_since = None, time.monotonic()
    while time.monotonic() - steady_since < 1.0 and time.monotonic() < deadline:
        page.wait_for_timeout(250)
        now = page.evaluate(WIDGET_ELEMENTS_JS)
        if now != count:
            count, steady_since = now, time.monotonic()
    page.wait_for_timeout(500)  # figures draw their first frame
    return page.evaluate(WIDGET_VIEWS_JS)


class OpenNotebook:
    app = "lab"  # the screenshots' and the log lines' prefix

    def __init__(self, path, page, console, first_entry, cells, views, run_error, shots):
        self.path, self.name, self.page, self.console = path, path.stem, page, console
        self.first_entry = first_entry  # the console log is the page's, shared
        self.cells, self.views, self.run_error, self.shots = cells, views, run_error, shots

    def log(self, line):
        log_timing(f"  {self.app} {self.name} {line}")

    def console_errors(self):
        return self.console.unexpected(self.first_entry)

    def shot(self, tag, element=None):
        path = self.shots / f"{self.app}-{self.name}-{tag}.png"
        try:
            el = element.as_element() if element is not None else None
            if el is not None:
                el.screenshot(path=str(path))
            else:
                self.page.screenshot(path=str(path))
        except Exception:  # an element scrolled away or detached: take the page
            self.page.screenshot(path=str(path))


def open_and_run(page, path, app, artifacts, kernel_timeout_s=90, run_all_timeout_ms=RUN_ALL_TIMEOUT_MS,
                 mark=lambda what: None):
    """Open the notebook at `path` in the Lab-like `app` ("lab", "lite"), wait for its kernel,
    Run All and wait for the widget views; records the kernel and Run All times.
    Returns (cells, views, run_error); a failed Run All is reported, not raised."""
    t0 = time.monotonic()
    page.evaluate(OPEN_JS, path.name)
    mark("opened")
    try:
        wait_kernel(page, path.name, kernel_timeout_s)
    except Exception:
        page.screenshot(path=str(artifacts / f"{app}-{path.stem}-no-kernel.png"))
        raise
    mark("kernel")
    kernel_s = time.monotonic() - t0
    run_error = None
    try:
        page.evaluate(RUN_ALL_JS, run_all_timeout_ms)
        wait_kernel(page, path.name, 60)
    except Exception as exc:  # reported by test_cells_run_without_errors
        run_error = str(exc).splitlines()[0]
    mark("run-all")
    record_timing(app, path.stem, kernel_s, time.monotonic() - t0 - kernel_s)
    cells = page.evaluate(CELLS_JS)
    views = wait_views(page) if any(c["widgets"] for c in cells) else []
    mark("rendered")
    return cells, views, run_error


@pytest.fixture(scope="module", params=NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def nb(request, lab, lab_page, artifacts):
    path = request.param
    page, console = lab_page
    first_entry = len(console.entries)
    t0 = time.monotonic()
    marks = []
    mark = lambda what: marks.append(f"{what} {time.monotonic() - t0:.1f}s")  # noqa: E731
    cells, views, run_error = open_and_run(page, path, "lab", artifacts, mark=mark)
    opened = OpenNotebook(path, page, console, first_entry, cells, views, run_error, artifacts)
    opened.shot("ran")
    yield opened
    mark("checked")
    checked = len(console.entries)
    page.evaluate(CLOSE_JS)
    lab["delete_sessions"]()
    console.dump(artifacts / "console.txt", f"lab {path.stem}", first_entry)
    log_timing(f"lab {path.stem}: " + ", ".join(marks))
    late = console.unexpected(checked)  # reported as an error in this notebook's teardown
    assert not late, "closing the notebook logged JavaScript errors:\n" + "\n".join(late)


def test_cells_run_without_errors(nb):
    assert nb.run_error is None, f"run-all failed: {nb.run_error}"
    errors = [f"cell {c['index']} ({c['head']!r}): {e}" for c in nb.cells for e in c["errors"]]
    assert not errors, "error outputs:\n" + "\n".join(errors)
    # nor warnings (stderr): not even matplotlib's "building the font cache" in the lite site, whose
    # matplotlib came with a font list it could not read (tools/build_lite.py: own_font_list)
    warned = [f"cell {c['index']} ({c['head']!r}): {text}" for c in nb.cells if (text := c["stderr"].strip())]
    assert not warned, "output on stderr:\n" + "\n".join(warned)
    # Lab shows a failing JavaScript output in the cell, not in the console
    assert not nb.page.evaluate(OUTPUTS_SAY_JS, "Javascript Error"), \
        "a JavaScript output failed in the page"
    unrun = [f"cell {c['index']} ({c['head']!r})" for c in nb.cells
             if not c["empty"] and c["count"] is None]
    assert not unrun, "cells that never ran:\n" + "\n".join(unrun)


def test_widgets_render(nb):
    views = sum(c["widgets"] for c in nb.cells)
    if not views and not uses_widgets(nb.path):
        pytest.skip("no widgets in this notebook")
    assert views, "the source uses widgets but no cell shows a widget view"
    assert len(nb.views) == views, f"{views} widget views in the outputs, {len(nb.views)} in Lab"
    bad = unrendered(nb.views)
    assert not bad, "widget views that did not render (after 30 s):\n" + "\n".join(bad)


def test_slider_drag_changes_figure(nb):
    outputs = slider_outputs(nb.page, nb.path)
    checked = 0
    for k in range(outputs.count()):
        out = outputs.nth(k).element_handle()
        if not out.query_selector("canvas, img"):
            continue  # a control without a figure next to it: nothing to see change
        sliders = out.query_selector_all(".widget-slider")
        t0 = time.monotonic()
        result = try_sliders(nb.page, sliders, lambda tag, el, k=k: nb.shot(f"w{k}-{tag}", el))
        nb.log(f"drag in output {k} ({time.monotonic() - t0:.1f}s): " + "; ".join(result["tried"]))
        assert result["ok"], (f"widget output {k}: no slider drag changed the figure:\n  "
                              + "\n  ".join(result["tried"]))
        checked += 1
    assert checked, "sliders were found, but none has a figure in its output"


def test_slider_takes_arrow_keys(nb):
    """Keyboard users: ArrowRight on a focused slider handle moves it (settings/overrides.json
    switches off the command-mode bindings that would take the key)."""
    key = press_arrow_key(nb.page, explorer_sliders(nb.page, nb.path),
                          lambda tag, el: nb.shot(f"w0-{tag}", el))
    nb.log(f"keyboard: {key['tried']}")
    assert key["ok"], f"arrow key on a focused slider handle: {key['tried']}"


SPOKEN_JS = """(sliders) => sliders.map((s) => [
  s.querySelector('.widget-label')?.textContent.trim(),
  s.querySelector('.noUi-handle')?.getAttribute('aria-valuetext'),
  s.querySelector('.widget-readout')?.textContent.trim()])"""


def test_sliders_tell_a_screen_reader_what_their_readout_shows(nb):
    """A screen reader says a slider's aria-valuetext: it must be the readout a student sees
    (step α 0.1), not noUiSlider's own number (a log slider's exponent, −1.0), also after a key.
    A step size reads as the sheet writes it: 0.1 and 2, not 0.100 and 2.00."""
    sliders = slider_outputs(nb.page, nb.path).locator(".planar-arm .widget-slider")
    spoken = sliders.evaluate_all(SPOKEN_JS)
    assert spoken and all(said == shown for _, said, shown in spoken), spoken
    steps = [(label, shown) for label, _, shown in spoken if "α" in label and "°" not in label]   # not α1 (°)
    padded = [(label, shown) for label, shown in steps if re.search(r"\.\d*0$", shown)]
    assert not padded, f"step sizes shown with trailing zeros: {padded}"
    handle = nb.page.locator(".planar-arm .widget-slider:has-text('step α') .noUi-handle").first
    assert steps or not handle.count(), spoken
    nb.log(f"step sizes: {steps}")
    if handle.count():
        before = handle.get_attribute("aria-valuetext")
        handle.focus()
        nb.page.keyboard.press("ArrowRight")
        nb.page.wait_for_function("([h, v]) => h.getAttribute('aria-valuetext') !== v",
                                  arg=[handle.element_handle(), before], timeout=10_000)
        spoken = sliders.evaluate_all(SPOKEN_JS)
        assert all(said == shown for _, said, shown in spoken), spoken


def test_play_advances_counter(nb):
    for k, play in enumerate(play_buttons(nb.page, nb.path)):
        t0 = time.monotonic()
        res = press_play(nb.page, play, lambda tag, el, k=k: nb.shot(f"play{k}-{tag}", el))
        nb.log(f"play {k} ({time.monotonic() - t0:.1f}s): readouts {res['readouts']}")
        assert res["advanced"], f"Play {k}: the iterate counter did not advance ({res['readouts']})"
        if res["has_figure"]:
            assert res["figure_changed"], f"Play {k}: counter moved, figure did not"


def test_no_console_errors(nb):
    unexpected = nb.console_errors()
    assert not unexpected, "JavaScript errors:\n" + "\n".join(unexpected)


# Play for `ms`, then pause, sampling every animation frame: how many distinct pictures the
# figure's canvas showed, how many values the iteration slider's readout took, and how long
# after the slider's last change the picture still changed (frames that arrive late).
PLAY_RATE_JS = """
async ([root, ms, after]) => {
  const canvases = Array.from(root.querySelectorAll('canvas'));
  const canvas = canvases.sort((a, b) => b.width * b.height - a.width * a.height)[0];
  const readout = root.querySelector('.widget-play').parentElement
                      .querySelector('.widget-slider .widget-readout');
  // a quarter-size copy is enough to tell pictures apart, and cheap to read every frame
  const small = document.createElement('canvas');
  small.width = Math.ceil(canvas.width / 4);
  small.height = Math.ceil(canvas.height / 4);
  const ctx = small.getContext('2d', {willReadFrequently: true});
  const hash = () => {
    ctx.drawImage(canvas, 0, 0, small.width, small.height);
    const d = ctx.getImageData(0, 0, small.width, small.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i += 3) h = (h * 31 + d[i]) | 0;
    return h;
  };
  const [toggle, stop] = root.querySelectorAll('.widget-play button');  // play/pause, stop
  stop.click();                                              // from k = 0
  await new Promise((done) => setTimeout(done, 1000));
  let lastHash = hash(), lastRead = readout.textContent, frames = 0, values = 0;
  let lastFrameAt = 0, lastValueAt = 0, stopAt = null;
  const t0 = performance.now();
  toggle.click();
  while (performance.now() - t0 < ms + after) {
    await new Promise((done) => requestAnimationFrame(done));
    const now = performance.now() - t0;
    if (stopAt === null && now >= ms) { toggle.click(); stopAt = now; }
    const h = hash(), r = readout.textContent;
    if (h !== lastHash) { lastHash = h; lastFrameAt = now; if (stopAt === null) frames++; }
    if (r !== lastRead) { lastRead = r; lastValueAt = now; if (stopAt === null) values++; }
  }
  return {fps: 1000 * frames / ms, values_per_s: 1000 * values / ms,
          late_ms: Math.max(0, lastFrameAt - lastValueAt), readout: lastRead};
}
"""


def revisit(page, play, root, shown: list[str]) -> tuple[bool, list[str]]:
    """Step the iteration slider next to `play` one value away from the picture `shown` and
    back, with the keyboard. Returns whether the step away changed the figure, and the
    figure's fingerprint once it has settled on the value it started from."""
    handle = play.evaluate_handle(
        "(p) => p.parentElement.querySelector('.widget-slider .noUi-handle')").as_element()
    at_min = handle.evaluate(
        "(h) => h.getAttribute('aria-valuenow') === h.getAttribute('aria-valuemin')")
    away, back = ("ArrowRight", "ArrowLeft") if at_min else ("ArrowLeft", "ArrowRight")
    page.keyboard.press("Escape")  # command mode, as after Run All
    handle.focus()
    page.keyboard.press(away)
    moved = wait_changed(page, root, shown, 8000)
    page.keyboard.press(back)
    return moved, wait_stable(page, root, quiet_ms=1500)


def test_play_frame_rate(nb):
    """Frames shown per second while Play runs, how late the picture follows the slider, and
    that once Play stops the picture shows the slider's value: the same picture as when the
    slider is stepped away from that value and back."""
    plays = nb.page.locator(".jupyter-widgets.widget-play")
    if plays.count() == 0:
        pytest.skip("no Play button in this notebook")
    for k in range(plays.count()):
        play = plays.nth(k).element_handle()
        root = play.evaluate_handle("(el) => el.closest('.jp-OutputArea-output') || document.body")
        if not root.evaluate("(r) => r.querySelector('canvas') !== null"):
            continue  # a still image (no ipympl): nothing to count
        play.scroll_into_view_if_needed()
        nb.page.wait_for_timeout(500)
        res = nb.page.evaluate(PLAY_RATE_JS, [root, 3000, 1500])
        line = (f"play {k}: {res['fps']:.1f} frames/s shown, slider {res['values_per_s']:.1f} values/s, "
                f"last frame {res['late_ms']:.0f} ms after the slider's last change (at {res['readout']})")
        nb.log(line)
        PLAY_RATES.append(f"{nb.app} {nb.path.stem} {line}")
        assert res["fps"] > 0, f"Play {k}: the figure never changed while playing"
        shown = wait_stable(nb.page, root, quiet_ms=1500)
        moved, again = revisit(nb.page, play, root, shown)
        assert moved, f"Play {k}: a keyboard step of the iteration slider did not change the figure"
        assert again == shown, (
            f"Play {k}: after Play stopped at k = {res['readout']} the figure showed another iterate "
            "than the one it shows when the slider is stepped away from k and back")


# The notebook's active cell (its index) and how many cells it has.
ACTIVE_CELL_JS = """() => {
  const cells = Array.from(document.querySelectorAll('.jp-NotebookPanel:not(.lm-mod-hidden) .jp-Cell'));
  return [cells.findIndex((c) => c.classList.contains('jp-mod-active')), cells.length];
}"""


def test_keys_on_an_explorers_controls_stay_with_them(nb):
    """Lab's command-mode shortcuts must not fire from a focused control: ArrowDown on a dropdown
    moved to another cell, and 'd d' deleted the explorer's cell. Shortcuts with Ctrl still reach
    Lab: Ctrl+B (which the README gives for a small screen) did nothing from a control. Escape
    gives the focus back to the notebook."""
    selects = nb.page.locator(".planar-arm select")
    if selects.count() == 0:
        pytest.skip("no explorer with a dropdown in this notebook")
    select = selects.first
    select.scroll_into_view_if_needed()
    nb.page.keyboard.press("Escape")                    # command mode, as after Run All
    select.focus()                                      # which makes the explorer's cell the active one
    nb.page.wait_for_timeout(300)
    before = nb.page.evaluate(ACTIVE_CELL_JS)
    for key in ("ArrowDown", "ArrowUp", "b", "d", "d"):
        nb.page.keyboard.press(key)
    nb.page.wait_for_timeout(500)
    assert nb.page.evaluate(ACTIVE_CELL_JS) == before, "a key on a focused dropdown reached JupyterLab"
    assert select.evaluate("(s) => s === document.activeElement"), "the dropdown lost the focus"
    collapsed = "() => window.jupyterapp.shell.leftCollapsed"
    side_bar = nb.page.evaluate(collapsed)
    nb.page.keyboard.press("Control+b")
    nb.page.wait_for_timeout(500)
    assert nb.page.evaluate(collapsed) != side_bar, "Ctrl+B on a focused dropdown did not reach JupyterLab"
    nb.page.keyboard.press("Control+b")                 # the side bar as it was
    nb.page.wait_for_timeout(500)
    select.focus()
    nb.page.keyboard.press("Escape")                    # the way out of an explorer, by keyboard
    nb.page.wait_for_timeout(300)
    assert nb.page.evaluate("() => !document.activeElement.closest('.planar-arm')"), "Escape kept the focus"


def press_tab_on(nb, canvas):
    """Focus an ipympl canvas, press Tab: the focus must move on (the canvas takes every key)."""
    canvas.scroll_into_view_if_needed()
    canvas.focus()
    assert canvas.evaluate("(c) => c === document.activeElement")
    nb.page.keyboard.press("Tab")
    assert not canvas.evaluate("(c) => c.contains(document.activeElement)"), "Tab stayed on the figure"


def test_tab_leaves_the_figure(nb):
    """ipympl's canvas takes every key for matplotlib; Tab must still move the focus on."""
    canvases = nb.page.locator(".planar-arm .jupyter-matplotlib-canvas-div")
    if canvases.count() == 0:
        pytest.skip("no explorer with an ipympl figure in this notebook")
    press_tab_on(nb, canvases.first)


def test_tab_leaves_the_notebooks_own_figures_too(nb):
    """A figure the notebook draws itself (plt.subplots under %matplotlib widget) is an ipympl
    canvas as well: once an explorer is on the page, Tab moves past it too (it could not get past
    one before, so the explorers after it could not be reached by Tab)."""
    own = nb.page.evaluate_handle("""() => Array.from(document.querySelectorAll(
        '.jp-NotebookPanel:not(.lm-mod-hidden) .jupyter-matplotlib-canvas-div'))
        .find((c) => !c.closest('.planar-arm')) || null""").as_element()
    if own is None:
        pytest.skip("no figure outside an explorer in this notebook")
    press_tab_on(nb, own)


def test_plays_buttons_have_names(nb):
    """Play's three buttons are icons only: each has a name for a screen reader (aria-label; a
    title alone lost to the icon's glyph) and a tooltip, before any of them had the focus."""
    buttons = nb.page.locator(".planar-arm .widget-play button")
    if buttons.count() == 0:
        pytest.skip("no Play button in this notebook")
    names = [(buttons.nth(i).get_attribute("aria-label"), buttons.nth(i).get_attribute("title"))
             for i in range(3)]
    assert names == [(n, n) for n in ("play / pause", "stop", "repeat")], names


def test_status_lines_are_read_out(nb):
    """What a change did (converged, out of reach, a refused option) is a live region, read out
    by a screen reader: a blind student heard nothing after moving a slider."""
    explorers = nb.page.locator(".planar-arm")
    if explorers.count() == 0:
        pytest.skip("no explorer in this notebook")
    roles = explorers.first.locator(".planar-arm-status").evaluate_all("(s) => s.map((e) => e.role)")
    assert roles and set(roles) == {"status"}, roles


def test_a_longer_run_is_shown_at_its_last_iterate(nb):
    """Re-solving into a longer run (a smaller step, or a higher cap for a run that hit it) must
    move the iteration slider, and the figure, to the new last iterate, not leave them at the old
    end: the slider's new maximum has to reach the page before Play's new value, which the jslink
    copies into it."""
    plays = nb.page.locator(".planar-arm .widget-play")
    if plays.count() == 0:
        pytest.skip("no IK explorer in this notebook")
    play = plays.first.element_handle()
    root = play.evaluate_handle("(el) => el.closest('.planar-arm')")
    k = play.evaluate_handle(
        "(p) => p.parentElement.querySelector('.widget-slider .noUi-handle')").as_element()

    def handle(label):
        return root.evaluate_handle("""(r, label) => Array.from(r.querySelectorAll('.widget-slider'))
            .find((s) => s.textContent.trim().startsWith(label))?.querySelector('.noUi-handle')""",
                                    label).as_element()

    def press(slider, key, old_max, timeout_ms):
        slider.scroll_into_view_if_needed()
        nb.page.keyboard.press("Escape")
        slider.focus()
        nb.page.keyboard.press(key)
        try:
            nb.page.wait_for_function("([h, m]) => +h.getAttribute('aria-valuemax') !== m",
                                      arg=[k, old_max], timeout=timeout_ms)
            return True
        except Exception:  # noqa: BLE001 — Playwright's TimeoutError: the run kept its length
            return False

    step, cap = handle("step α") or handle("α Newton"), handle("cap")
    assert step is not None and cap is not None, "the explorer has no step-size or cap slider"
    for attempt in range(3):
        old_max = float(k.get_attribute("aria-valuemax"))
        ways = [(step, "ArrowLeft", old_max, 5000),                 # a smaller α: more iterations
                (cap, "ArrowRight", old_max, 15_000)]               # a run on its cap: one more
        if old_max >= float(cap.get_attribute("aria-valuenow")):   # on its cap now: α cannot lengthen it
            ways.reverse()
        longer = any(press(*way) for way in ways)
        assert longer, "neither a smaller step nor a higher cap made the run longer"
        nb.page.wait_for_timeout(800)
        now, top = (float(k.get_attribute(a)) for a in ("aria-valuenow", "aria-valuemax"))
        nb.log(f"longer run {attempt}: k max {old_max:g} -> {top:g}, k shown {now:g}")
        assert now == top, f"the run now has {top:g} iterations but the iteration slider shows k = {now:g}"
    # Home and End reach the new range's ends (noUiSlider's own keys keep the first run's length)
    k.scroll_into_view_if_needed()
    nb.page.keyboard.press("Escape")
    k.focus()
    for key, want in (("Home", 0.0), ("End", top)):
        nb.page.keyboard.press(key)
        nb.page.wait_for_timeout(800)
        now = float(k.get_attribute("aria-valuenow"))
        assert now == want, f"{key} on the iteration slider gave k = {now:g}, not {want:g}"
