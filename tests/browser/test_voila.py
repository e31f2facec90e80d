"""One notebook served by Voila as a lecture app: widgets render, a slider moves the figure.

The notebook is 04_* (``make present NB=04``), or the first widget notebook if there is
no 04; a copy of it is served (by the run's one Voila, conftest's ``voila``), never the
stored one.
"""
from __future__ import annotations

import time

import pytest

from ._harness import (ConsoleLog, first_widget_notebook, press_play, WIDGET_TROUBLE,
                       log_timing, try_sliders)

NOTEBOOK = first_widget_notebook()
pytestmark = pytest.mark.skipif(NOTEBOOK is None, reason="no widget notebook yet")

# Voila prints this in place of a failing cell's output (tracebacks are off by default).
VOILA_CELL_ERROR = "There was an error when executing cell"


@pytest.fixture(scope="module")
def voila_page(voila, new_context, artifacts):
    ctx = new_context()
    page = ctx.new_page()
    console = ConsoleLog(page)
    t0 = time.monotonic()
    page.goto(f"{voila}/voila/render/{NOTEBOOK.name}", timeout=120_000)
    try:
        # Voila streams the outputs while the kernel runs the notebook, then the
        # widget manager renders the views.
        page.wait_for_selector(".widget-slider .noUi-handle", timeout=120_000)
        page.wait_for_function(
            "() => !document.body.innerText.includes('Loading widget')",
            timeout=30_000)
        page.wait_for_load_state("load")
        page.wait_for_timeout(800)
    finally:
        page.screenshot(path=str(artifacts / f"voila-{NOTEBOOK.stem}-loaded.png"),
                        full_page=True)
    log_timing(f"voila {NOTEBOOK.stem}: rendered {time.monotonic() - t0:.1f}s")
    yield page, console
    console.dump(artifacts / "console.txt", f"voila {NOTEBOOK.stem}")
    ctx.close()


def shooter(page, artifacts, prefix):
    def shot(tag, scope):
        path = str(artifacts / f"{prefix}-{tag}.png")
        el = scope.as_element() if scope is not None else None
        (el or page).screenshot(path=path)
    return shot


def test_voila_renders_without_errors(voila_page):
    page, _ = voila_page
    text = page.locator("body").inner_text()
    assert VOILA_CELL_ERROR not in text, "Voila reports a failing cell"
    assert "Traceback" not in text
    for bad in WIDGET_TROUBLE:
        assert bad not in text, f"the page says {bad!r}"
    assert page.locator(".jupyter-widgets").count(), "no widget rendered"


def test_voila_slider_drag_changes_figure(voila_page, artifacts):
    page, _ = voila_page
    outputs = page.locator(".jp-OutputArea-output:has(.widget-slider .noUi-handle)")
    with_figure = [outputs.nth(k).element_handle() for k in range(outputs.count())]
    with_figure = [o for o in with_figure if o.query_selector("canvas, img")]
    assert with_figure, "no slider with a figure next to it"
    out = with_figure[0]
    result = try_sliders(page, out.query_selector_all(".widget-slider"),
                         shooter(page, artifacts, f"voila-{NOTEBOOK.stem}"))
    assert result["ok"], "no slider drag changed the figure:\n  " + "\n  ".join(result["tried"])


def test_voila_play_advances_counter(voila_page, artifacts):
    page, _ = voila_page
    plays = page.locator(".jupyter-widgets.widget-play")
    if plays.count() == 0:
        pytest.skip("no Play button in this notebook")
    res = press_play(page, plays.first.element_handle(),
                     shooter(page, artifacts, f"voila-{NOTEBOOK.stem}"))
    assert res["advanced"], f"the iterate counter did not advance ({res['readouts']})"


def test_voila_no_console_errors(voila_page):
    _, console = voila_page
    unexpected = console.unexpected()
    assert not unexpected, "JavaScript errors:\n" + "\n".join(unexpected)
