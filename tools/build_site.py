#!/usr/bin/env python3
"""Build the static course site: every notebook executed, exported to HTML, one index page.

    python tools/build_site.py                      # notebooks/*.ipynb -> build/html/
    python tools/build_site.py notebooks/04_newton_ik.ipynb --out /tmp/site

Each notebook is executed with nbclient on a kernel running this very interpreter
(``sys.executable``), with ``PLANAR_ARM_STATIC=1`` in the kernel's environment. That is the
contract with ``planar_arm.widgets``: under it, a widget factory shows a
``FuncAnimation.to_jshtml()`` player (HTML that plays offline, no kernel) instead of a
live widget. A widget view still left in the outputs keeps its static picture if it has
one (an ipympl figure does); any other needs a kernel and is replaced by a short note. The
widget state is not embedded, so the pages load nothing from a widget CDN.

Written next to the pages:
  index.html   title and first paragraph of each notebook, with links
  site.json    per notebook: title, page, animations (jshtml players), note_cells
               and note_cell_ids (the cells whose widget was replaced by the note),
               static_figures (ipympl figures kept as pictures), seconds
  ipynb/       the source notebooks as stored, for download

  mathjax/     a local MathJax 2.7.9 (npm ``mathjax@2.7.9``, hash-checked, cached in
               build/cache/), which renders the formulas of every page

Each page links to the same notebook live in the browser: ``--lite-url`` (default
``lite/``, where ``make site`` puts the JupyterLite site of ``make lite``).

Offline: the animations, the formulas, the pages and the index need nothing from the
network.
"""
from __future__ import annotations

import argparse
import html
import json
import os
import re
import shutil
import sys
import time
import tarfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from build_lite import npm_tarball

REPO = Path(__file__).resolve().parent.parent
# (spec, tarball, sha256 of the tarball); MathJax 2, which nbconvert's templates configure
MATHJAX_NPM = ("mathjax@2.7.9", "mathjax-2.7.9.tgz",
               "7131e739848edc14aa661a5516995866b81a477fab8b039d7cc324930e71f786")
# The parts of the package that TeX-AMS_CHTML-full loads (the rest is other outputs and fonts)
MATHJAX_PARTS = ("MathJax.js", "LICENSE", "config/TeX-AMS_CHTML-full.js", "config/Safe.js",
                 "extensions/", "jax/input/TeX/", "jax/element/", "jax/output/CommonHTML/",
                 "jax/output/PreviewHTML/", "localization/en/", "fonts/HTML-CSS/TeX/woff/")
MATHJAX_URL = "mathjax/MathJax.js?config=TeX-AMS_CHTML-full,Safe"
LITE_URL = "lite/"
STATIC_ENV = {"PLANAR_ARM_STATIC": "1"}
WIDGET_MIME = "application/vnd.jupyter.widget-view+json"
NOTE_CLASS = "planar-arm-kernel-note"
NOTE_TEXT = ("This control needs a running kernel \u2014 open the notebook live in the "
             "browser, or in JupyterLab.")

# The jshtml player links Font Awesome from a CDN for its button icons. Offline the
# buttons would be blank, so the link is removed and the icons drawn with plain glyphs.
FONT_AWESOME_LINK = re.compile(r"<link[^>]*font-awesome[^>]*>\s*", re.IGNORECASE)
ANIMATION_MARK = re.compile(r"new Animation\(")

SITE_CSS = """
.planar-arm-kernel-note {
  margin: 6px 0; padding: 8px 12px; border-left: 4px solid #e0a800;
  background: #fff8e1; color: #5d4300; font-family: var(--jp-ui-font-family, sans-serif);
  font-size: 13px;
}
.planar-arm-nav { padding: 8px 0 4px 0; font-family: var(--jp-ui-font-family, sans-serif); }
.anim-buttons i.fa { font-style: normal; font-size: 14px; line-height: 22px; }
.anim-buttons i.fa-minus::before { content: "\\2212"; }
.anim-buttons i.fa-plus::before { content: "+"; }
.anim-buttons i.fa-fast-backward::before { content: "\\21E4"; }
.anim-buttons i.fa-step-backward::before { content: "\\2759\\25C0\\FE0E"; font-size: 11px; }
.anim-buttons i.fa-play::before { content: "\\25B6\\FE0E"; }
.anim-buttons i.fa-flip-horizontal { display: inline-block; transform: scaleX(-1); }
.anim-buttons i.fa-pause::before { content: "\\2759\\2759"; }
.anim-buttons i.fa-step-forward::before { content: "\\25B6\\FE0E\\2759"; font-size: 11px; }
.anim-buttons i.fa-fast-forward::before { content: "\\21E5"; }
"""

# Lab template, minus require.js (nothing here needs it: no embedded widgets, and the
# jshtml player is plain JavaScript), plus the site's CSS and a link back to the index.
PAGE_TEMPLATE = """{%- extends 'index.html.j2' -%}
{%- block html_head_js_requirejs -%}{%- endblock html_head_js_requirejs -%}
{% block extra_css %}<style type="text/css">""" + SITE_CSS + """</style>{% endblock extra_css %}
{%- block body_header -%}
{{ super() }}
<nav class="planar-arm-nav"><a href="index.html">&larr; all notebooks</a>
 &middot; <a class="planar-arm-live" href="{{ resources['live_url'] }}">open it live in the browser</a>
 &middot; <a href="ipynb/{{ resources['metadata']['name'] }}.ipynb">download the notebook</a></nav>
{%- endblock body_header -%}
"""

INDEX_TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>{title}</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 52rem; margin: 2rem auto;
       padding: 0 1rem; line-height: 1.5; color: #222; }}
h1 {{ font-size: 1.6rem; }}
ol.notebooks {{ padding-left: 1.4rem; }}
ol.notebooks li {{ margin-bottom: 1.1rem; }}
ol.notebooks a.title {{ font-size: 1.1rem; font-weight: 600; }}
.summary p {{ margin: .2rem 0; }}
.meta {{ font-size: .85rem; color: #666; }}
</style>
<script type="text/x-mathjax-config">
MathJax.Hub.Config({{tex2jax: {{inlineMath: [['$', '$'], ['\\\\(', '\\\\)']], processEscapes: true}},
                    messageStyle: 'none'}});
</script>
<script src="{mathjax_url}"></script>
</head>
<body>
<h1>{title}</h1>
<p>Worked notebooks for the planar 3-DoF arm (Newton and gradient-descent inverse
kinematics). Each page was executed when the site was built; the iterate animations play
in the browser without a kernel. The sliders need one: open a notebook <em>live</em>, and
it runs in your browser, with nothing to install.</p>
<ol class="notebooks">
{items}
</ol>
</body>
</html>
"""

INDEX_ITEM = """<li class="notebook"><a class="title" href="{page}">{title}</a>
<div class="summary">{summary}</div>
<div class="meta"><a class="live" href="{live}">open it live</a> &middot;
<a href="ipynb/{name}.ipynb">{name}.ipynb</a>{extra}</div></li>"""


def live_url(lite_url: str, name: str) -> str:
    """The notebook in the JupyterLite site (JupyterLab's ?path= opens it)."""
    return f"{lite_url}lab/index.html?path={name}.ipynb"


def note_html(cell_index: int, name: str, lite_url: str) -> str:
    return (f'<div class="{NOTE_CLASS}" data-cell-index="{cell_index}">'
            f"{html.escape(NOTE_TEXT)} "
            f'(<a href="{html.escape(live_url(lite_url, name))}">live</a>, '
            f'<a href="ipynb/{html.escape(name)}.ipynb">download</a>)</div>')


def whole_sentences(block: str) -> str:
    """`block` up to its last full stop (or ? or !): a paragraph that leads into a list or a
    formula would otherwise end the summary in mid-sentence."""
    return block if re.search(r"[.?!]\W*$", block) else (re.findall(r"(?s).*[.?!](?=\s)", block) or [""])[0]


def title_and_summary(nb) -> tuple[str | None, str | None]:
    """First markdown heading, and the whole sentences of the first markdown paragraph that
    is not a heading."""
    title = summary = None
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            continue
        for block in re.split(r"\n\s*\n", cell.source.strip()):
            block = block.strip()
            if not block:
                continue
            if block.startswith("#"):
                first, _, rest = block.partition("\n")
                if title is None:
                    title = first.lstrip("#").strip()
                block = rest.strip()
                if not block:
                    continue
            if summary is None and not block.startswith(("<", "!", "|", "```", "$$")):
                summary = whole_sentences(block) or None
            if title is not None and summary is not None:
                return title, summary
    return title, summary


def strip_widgets(nb, name: str, lite_url: str) -> tuple[list[int], list[str], int]:
    """Drop widget views from the outputs.

    A view that carries its own static picture (an ipympl figure brings a PNG and an
    HTML ``<img>``) keeps the picture: it is a figure, not a control. Any other view needs
    a kernel and is replaced by the note. Returns (indices and ids of the cells that got
    a note, number of views kept as pictures).
    """
    from nbformat.v4 import new_output

    note_cells, note_ids, pictures = [], [], 0
    for index, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        outputs = []
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if WIDGET_MIME not in data:
                outputs.append(out)
            elif "image/png" in data or "text/html" in data:
                del data[WIDGET_MIME]
                outputs.append(out)
                pictures += 1
            else:
                outputs.append(new_output(
                    "display_data",
                    data={"text/html": note_html(index, name, lite_url),
                          "text/plain": NOTE_TEXT}))
                note_cells.append(index)
                note_ids.append(cell.get("id", ""))
        cell.outputs = outputs
    nb.metadata.pop("widgets", None)
    return note_cells, note_ids, pictures


def offline_animations(nb) -> int:
    """Drop the jshtml player's CDN link; return how many players the notebook has."""
    count = 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            text = data.get("text/html")
            if not text:
                continue
            if isinstance(text, list):
                text = "".join(text)
            found = len(ANIMATION_MARK.findall(text))
            if found:
                count += found
                data["text/html"] = FONT_AWESOME_LINK.sub("", text)
    return count


def _kernel_manager():
    from jupyter_client.kernelspec import KernelSpec, KernelSpecManager
    from jupyter_client.manager import KernelManager

    class CurrentEnv(KernelSpecManager):
        """Every kernel name resolves to this interpreter, with the static switch on."""

        def get_kernel_spec(self, kernel_name):
            return KernelSpec(
                argv=[sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}",
                      # the kernel's own start-up warnings are noise here; cell
                      # warnings still reach the outputs
                      "--IPKernelApp.log_level=ERROR"],
                display_name=f"Python ({sys.executable})", language="python",
                env=dict(STATIC_ENV))

    return KernelManager(kernel_name="python3", kernel_spec_manager=CurrentEnv())


def build_one(path: str, timeout: int, lite_url: str = LITE_URL) -> dict:
    """Execute one notebook and export it; returns its page and its manifest entry."""
    import nbformat
    from jinja2 import DictLoader
    from nbclient import NotebookClient
    from nbconvert import HTMLExporter

    os.environ.pop("MPLBACKEND", None)   # the kernel inherits this process's environment (+ STATIC_ENV)
    src = Path(path)
    name = src.stem
    start = time.perf_counter()
    nb = nbformat.read(src, as_version=4)
    title, summary = title_and_summary(nb)
    km = _kernel_manager()
    client = NotebookClient(
        nb, km=km, timeout=timeout, kernel_name="python3",
        resources={"metadata": {"path": str(src.parent)}}, store_widget_state=False)
    try:
        client.execute()
    except Exception as exc:  # CellExecutionError, timeouts, dead kernels
        return {"name": name, "error": re.sub(r"\x1b\[[0-9;]*m", "", f"{type(exc).__name__}: {exc}")}
    finally:  # nbclient leaves a kernel it was handed running
        if km.has_kernel:
            km.shutdown_kernel(now=True)
    note_cells, note_ids, pictures = strip_widgets(nb, name, lite_url)
    animations = offline_animations(nb)
    exporter = HTMLExporter(
        template_name="lab", template_file="planar_arm_site.html.j2", mathjax_url=MATHJAX_URL,
        extra_loaders=[DictLoader({"planar_arm_site.html.j2": PAGE_TEMPLATE})])
    body, _ = exporter.from_notebook_node(
        nb, resources={"metadata": {"name": name}, "live_url": live_url(lite_url, name)})
    return {
        "name": name, "title": title or name, "summary": summary or "",
        "page": f"{name}.html", "animations": animations, "note_cells": note_cells,
        "note_cell_ids": note_ids, "static_figures": pictures,
        "seconds": round(time.perf_counter() - start, 2), "html": body,
        "mathjax_url": exporter.mathjax_url,
    }


def install_mathjax(out: Path, cache: Path) -> None:
    """The parts of npm's mathjax@2.7.9 that the pages use, into out/mathjax/."""
    with tarfile.open(npm_tarball(*MATHJAX_NPM, cache)) as tar:
        members = [m for m in tar.getmembers() if m.isfile() and any(
            m.name.removeprefix("package/").startswith(part) for part in MATHJAX_PARTS)]
        for m in members:
            dest = out / "mathjax" / m.name.removeprefix("package/")
            dest.parent.mkdir(parents=True, exist_ok=True)
            with tar.extractfile(m) as src, open(dest, "wb") as f:
                shutil.copyfileobj(src, f)


def write_index(out: Path, entries: list[dict], title: str, mathjax_url: str,
                lite_url: str) -> None:
    from nbconvert.filters.markdown_mistune import markdown2html_mistune

    items = []
    for e in entries:
        extra = ""
        if e["animations"]:
            n = e["animations"]
            extra = f" &middot; {n} animation{'s' if n > 1 else ''}"
        items.append(INDEX_ITEM.format(
            page=html.escape(e["page"]),
            title=re.sub(r"^<p>|</p>\s*$", "", markdown2html_mistune(e["title"])),  # *and*: emphasis
            summary=markdown2html_mistune(e["summary"]) if e["summary"] else "",
            name=html.escape(e["name"]), extra=extra,
            live=html.escape(live_url(lite_url, e["name"]))))
    (out / "index.html").write_text(
        INDEX_TEMPLATE.format(title=html.escape(title), items="\n".join(items),
                              mathjax_url=html.escape(mathjax_url)),
        encoding="utf-8")


def build(notebooks: list[Path], out: Path, jobs: int = 2, timeout: int = 600,
          title: str = "planar-arm: PS05 notebooks", lite_url: str = LITE_URL,
          cache: Path = REPO / "build" / "cache") -> tuple[list[dict], list[dict]]:
    """Build the pages of ``notebooks`` into ``out``; returns (built, failed)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "ipynb").mkdir(exist_ok=True)
    paths = [str(p) for p in notebooks]
    import nbclient, nbconvert  # noqa: F401,E401  (imported once, before the workers fork)
    jobs = max(1, min(jobs, len(paths)))
    if jobs == 1:
        results = [build_one(p, timeout, lite_url) for p in paths]
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            results = list(pool.map(build_one, paths, [timeout] * len(paths),
                                    [lite_url] * len(paths)))
    built, failed = [], []
    for src, res in zip(notebooks, results):
        if "error" in res:
            failed.append(res)
            continue
        (out / res["page"]).write_text(res.pop("html"), encoding="utf-8")
        mathjax_url = res.pop("mathjax_url")          # the same for every page
        shutil.copyfile(src, out / "ipynb" / f"{res['name']}.ipynb")
        built.append(res)
    if built:
        write_index(out, built, title, mathjax_url, lite_url)
        install_mathjax(out, cache)
    (out / "site.json").write_text(
        json.dumps({"notebooks": built, "failed": failed}, indent=2), encoding="utf-8")
    return built, failed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("notebooks", nargs="*", type=Path,
                        help="notebooks to build (default: NOTEBOOKS_DIR/*.ipynb)")
    parser.add_argument("--notebooks-dir", type=Path, default=REPO / "notebooks")
    parser.add_argument("--out", type=Path, default=REPO / "build" / "html")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                        help="notebooks executed in parallel (default: %(default)s)")
    parser.add_argument("--timeout", type=int, default=600, help="seconds per cell")
    parser.add_argument("--clean", action="store_true", help="empty --out first")
    parser.add_argument("--lite-url", default=LITE_URL,
                        help="where the pages' live links point: the JupyterLite site "
                             "(default: %(default)s, as `make site` lays it out)")
    args = parser.parse_args(argv)
    notebooks = args.notebooks or sorted(args.notebooks_dir.glob("*.ipynb"))
    if not notebooks:
        print(f"build_site: no notebooks in {args.notebooks_dir}", file=sys.stderr)
        return 1
    if args.clean and args.out.exists():
        shutil.rmtree(args.out)
    start = time.perf_counter()
    built, failed = build(notebooks, args.out, jobs=args.jobs, timeout=args.timeout,
                          lite_url=args.lite_url)
    for e in built:
        print(f"  {e['page']:<32} {e['seconds']:6.1f} s  {e['animations']} animation(s), "
              f"{len(e['note_cells'])} kernel note(s), {e['static_figures']} static figure(s)")
    for e in failed:
        print(f"  FAILED {e['name']}: {e['error'][:2000]}", file=sys.stderr)
    print(f"build_site: {len(built)} page(s) in {args.out} "
          f"({time.perf_counter() - start:.1f} s){', %d FAILED' % len(failed) if failed else ''}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
