"""The static course site (``make html``), read in the browser with no kernel, offline.

Builds the site with tools/build_site.py -- every notebook, plus a tiny notebook of our
own whose live control has no static form -- in the background while the Lab tests run,
serves it from 127.0.0.1 with every other address blocked, and checks: the index links
every page; each jshtml player holds more than one frame and plays; the note stands in
the cell where the widget was; no JavaScript errors. PLANAR_ARM_SITE_SUBSET=1 builds
only the first notebook and the 04 (or first animated) one.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from ._harness import REPO, ConsoleLog, StaticServer, log_timing, needs_play, notebooks

BUILD = REPO / "tools" / "build_site.py"
NOTE_CLASS = "planar-arm-kernel-note"


def chosen_notebooks():
    nbs = notebooks()
    if os.environ.get("PLANAR_ARM_SITE_SUBSET") != "1":
        return nbs
    picked = nbs[:1]
    animated = ([p for p in nbs if p.name.startswith("04")]
                or [p for p in nbs if needs_play(p)])
    if animated and animated[0] not in picked:
        picked.append(animated[0])
    return picked


def note_notebook(folder):
    """A live control with no static form: the site must show the note in its place."""
    nb = new_notebook(cells=[
        new_markdown_cell("# Kernel note check\n\nA slider that only works with a kernel."),
        new_code_cell("import ipywidgets as W\nW.IntSlider(3, description='k')"),
        new_code_cell("print('after the widget')"),
    ], metadata={"kernelspec": {"name": "python3", "display_name": "Python 3",
                                "language": "python"}})
    path = folder / "zz_kernel_note_check.ipynb"
    nbformat.write(nb, path)
    return path


_BUILD: dict = {}


def start_build() -> dict:
    """Start the site build in the background (conftest calls this as soon as the run
    is collected, so it overlaps the Lab tests); idempotent."""
    if not _BUILD:
        work = Path(tempfile.mkdtemp(prefix="planar-arm-site-"))
        sources = chosen_notebooks() + [note_notebook(work)]
        log = open(work / "build_site.log", "w+", encoding="utf-8")
        argv = [sys.executable, str(BUILD), "--out", str(work / "html"), "--jobs", "1",
                *map(str, sources)]
        _BUILD.update(work=work, sources=sources, log=log, t0=time.monotonic(),
                      proc=subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT))
    return _BUILD


def stop_build() -> None:
    """End a build that no test waited for (a run cut short); remove its files."""
    if _BUILD:
        if _BUILD["proc"].poll() is None:
            _BUILD["proc"].kill()
            _BUILD["proc"].wait(timeout=10)
        _BUILD["log"].close()
        shutil.rmtree(_BUILD["work"], ignore_errors=True)


@pytest.fixture(scope="module")
def site(artifacts):
    build = start_build()
    try:
        code = build["proc"].wait(timeout=900)
    finally:
        if build["proc"].poll() is None:
            build["proc"].kill()
    took = time.monotonic() - build["t0"]
    build["log"].seek(0)
    output = build["log"].read()
    build["log"].close()
    (artifacts / "build_site.log").write_text(output, encoding="utf-8")
    last = output.strip().splitlines()[-1] if output.strip() else "no output"
    log_timing(f"site build of {len(build['sources'])} notebook(s) in the background, "
               f"awaited {took:.1f}s after its start: {last}")
    assert code == 0, f"build_site failed:\n{output}"
    out = build["work"] / "html"
    manifest = json.loads((out / "site.json").read_text(encoding="utf-8"))
    with StaticServer(out) as base:
        yield {"out": out, "manifest": manifest, "sources": build["sources"], "base": base}


@pytest.fixture(scope="module")
def site_page(site, new_context, artifacts):
    ctx = new_context()
    page = ctx.new_page()
    console = ConsoleLog(page)
    yield page, console
    console.dump(artifacts / "console.txt", "static site")
    ctx.close()


def test_build_covers_every_notebook(site):
    """Every chosen notebook built; no widget view, require.js or Font Awesome left."""
    built = {e["name"] for e in site["manifest"]["notebooks"]}
    assert built == {p.stem for p in site["sources"]}
    assert not site["manifest"]["failed"]
    for e in site["manifest"]["notebooks"]:
        html = (site["out"] / e["page"]).read_text(encoding="utf-8")
        assert "application/vnd.jupyter.widget-view+json" not in html, \
            f"{e['page']}: a widget view was left in the page"
        assert "require.min.js" not in html and "font-awesome" not in html, \
            f"{e['page']}: the page still loads require.js / Font Awesome from a CDN"


# An element's text with each formula that MathJax typeset put back as its $TeX$ source.
TEX_SOURCE_JS = """
(el) => {
  const c = el.cloneNode(true);
  c.querySelectorAll('.MathJax_Preview, .mjx-chtml, .MathJax_CHTML, .MJX_Assistive_MathML')
   .forEach((n) => n.remove());
  c.querySelectorAll('script[type^="math/tex"]')
   .forEach((n) => n.replaceWith('$' + n.textContent + '$'));
  return c.textContent;
}
"""


def test_index_links_every_page(site, site_page, artifacts):
    page, _ = site_page
    page.goto(site["base"] + "/index.html")
    page.screenshot(path=str(artifacts / "site-index.png"), full_page=True)
    links = page.locator("ol.notebooks li a.title")
    hrefs = [links.nth(i).get_attribute("href") for i in range(links.count())]
    titles = [links.nth(i).evaluate(TEX_SOURCE_JS) for i in range(links.count())]
    expected = site["manifest"]["notebooks"]
    assert hrefs == [e["page"] for e in expected]
    # the titles' Markdown rendered: "reach a point *and* point" shows its emphasis, not asterisks
    assert titles == [re.sub(r"\*+([^*]+)\*+", r"\1", e["title"]) for e in expected]
    for e in expected:  # the first paragraph is shown under the title
        if e["summary"]:
            item = page.locator("ol.notebooks li", has=page.locator(f"a[href='{e['page']}']"))
            assert item.locator(".summary").inner_text().strip(), f"{e['page']}: no summary"
    links.nth(len(hrefs) - 1).click()  # and a link leads to its page
    page.wait_for_load_state("load")
    assert page.url.endswith("/" + hrefs[-1])


def test_animations_have_frames_and_play(site, site_page, artifacts):
    page, _ = site_page
    animated = [e for e in site["manifest"]["notebooks"] if e["animations"]]
    wanted = {p.stem for p in site["sources"] if needs_play(p)}
    if not animated and not wanted:
        pytest.skip("no notebook here builds an animation")
    missing = sorted(wanted - {e["name"] for e in animated})
    assert not missing, (f"{missing}: these notebooks animate iterates (Play), but their "
                         "pages hold no to_jshtml player: under PLANAR_ARM_STATIC=1 the "
                         "widget factories must show one")
    for e in animated:
        page.goto(f"{site['base']}/{e['page']}")
        page.wait_for_load_state("load")
        players = page.locator(".animation")
        assert players.count() == e["animations"], f"{e['page']}: players missing"
        for k in range(players.count()):
            player = players.nth(k)
            img_id = player.locator("img").first.get_attribute("id")  # _anim_img<id>
            anim = "anim" + img_id[len("_anim_img"):]
            page.wait_for_function(f"() => window['{anim}'] !== undefined", timeout=10_000)
            frames = page.evaluate(
                f"() => window['{anim}'].frames.map((f) => f.src.slice(0, 22))")
            assert len(frames) > 1, f"{e['page']} player {k}: {len(frames)} frame(s)"
            assert all(f.startswith("data:image/") for f in frames), \
                f"{e['page']} player {k}: frames are not embedded images"
            player.scroll_into_view_if_needed()
            img = player.locator("img").first
            before = img.get_attribute("src")
            player.screenshot(path=str(artifacts / f"site-{e['name']}-anim{k}-before.png"))
            player.locator("button[title='Play']").click()
            page.wait_for_function(
                "([id, src]) => document.getElementById(id).src !== src",
                arg=[img_id, before], timeout=10_000)
            page.wait_for_timeout(700)
            player.screenshot(path=str(artifacts / f"site-{e['name']}-anim{k}-after.png"))
            player.locator("button[title='Pause']").click()


def test_kernel_note_where_the_widget_was(site, site_page, artifacts):
    page, _ = site_page
    noted = [e for e in site["manifest"]["notebooks"] if e["note_cells"]]
    assert any(e["name"] == "zz_kernel_note_check" for e in noted), \
        "the live slider of the check notebook was not replaced by the note"
    for e in noted:
        page.goto(f"{site['base']}/{e['page']}")
        page.wait_for_load_state("load")
        cells = page.locator("main > .jp-Cell")
        for index, cell_id in zip(e["note_cells"], e["note_cell_ids"]):
            # the cell is found by its id (the lab template's anchor), else by position
            cell = (page.locator(f"[id='cell-id={cell_id}']") if cell_id
                    else cells.nth(index))
            note = cell.locator(f".{NOTE_CLASS}")
            assert note.count() >= 1, f"{e['page']}: no note in cell {index} ({cell_id})"
            assert "needs a running kernel" in note.first.inner_text()
            assert note.first.is_visible()
        assert page.locator(f".{NOTE_CLASS}").count() == len(e["note_cells"])
        page.locator(f".{NOTE_CLASS}").first.scroll_into_view_if_needed()
        page.screenshot(path=str(artifacts / f"site-{e['name']}-note.png"))


def test_site_no_console_errors(site_page):
    _, console = site_page
    unexpected = console.unexpected()
    assert not unexpected, "JavaScript errors:\n" + "\n".join(unexpected)


def test_formulas_render_from_the_local_mathjax(site, site_page, artifacts):
    """MathJax comes from the site's own mathjax/ (no CDN): every page's formulas render."""
    page, _ = site_page
    for e in site["manifest"]["notebooks"]:
        html = (site["out"] / e["page"]).read_text(encoding="utf-8")
        assert '<script src="mathjax/MathJax.js' in html, f"{e['page']}: MathJax not local"
    first = site["manifest"]["notebooks"][0]
    page.goto(f"{site['base']}/{first['page']}")
    page.wait_for_function("() => window.MathJax && window.MathJax.isReady", timeout=20_000)
    page.wait_for_function("() => document.querySelectorAll('.mjx-chtml').length > 0",
                           timeout=20_000)
    page.locator(".mjx-chtml").first.scroll_into_view_if_needed()
    page.screenshot(path=str(artifacts / f"site-{first['name']}-formulas.png"))


def test_pages_link_to_the_live_notebook(site, site_page):
    """Each page and its index entry open the same notebook in the lite site."""
    page, _ = site_page
    page.goto(site["base"] + "/index.html")
    for e in site["manifest"]["notebooks"]:
        want = f"lite/lab/index.html?path={e['name']}.ipynb"
        item = page.locator("ol.notebooks li", has=page.locator(f"a[href='{e['page']}']"))
        assert item.locator("a.live").get_attribute("href") == want, f"index: {e['name']}"
        html = (site["out"] / e["page"]).read_text(encoding="utf-8")
        assert f'class="planar-arm-live" href="{want}"' in html, f"{e['page']}: no live link"
