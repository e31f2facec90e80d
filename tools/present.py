"""A presenter's page for a lecture: one explorer of a notebook, in projector mode, first.

    python tools/present.py NB [EXPLORER] [--out DIR] [--port N] [--write-only] [--allow-root]

NB is the notebook's number or the start of its name (``05``, ``07_conv``). EXPLORER picks
one of the notebook's explorers (its cells that call ``widgets.<name>_explorer(...)`` or
``widgets.race(...)``): by position, ``1`` (default), ``2``, ..., or by name,
``family_explorer``. The page, ``DIR/<notebook>-present.ipynb`` (default ``build/present/``),
holds

1. a line naming the notebook and the explorer, with a link down to the notebook's notes;
2. a cell that switches projector mode on and builds that explorer;
3. the whole notebook, as it is (its own cells, explorers included, in projector mode).

Then Voilà serves the page (unless ``--write-only``): code hidden, the explorer on screen.
``make present NB=05`` and ``make present NB=07 EXPLORER=2`` call this.
"""
import argparse
import os
import re
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
EXPLORER_CALL = re.compile(r"\bwidgets\.(\w+_explorer|race)\s*\(")
NOTES = "The notebook"   # the heading the link jumps to (JupyterLab makes its id: The-notebook)


def find_notebook(nb, folder=ROOT / "notebooks"):
    matches = sorted(folder.glob(f"{nb}*.ipynb"))
    if not matches:
        raise SystemExit(f"no notebook matches {folder / nb}*.ipynb")
    return matches[0]


def explorer_cells(notebook):
    """The code cells that build an explorer: [(factory name, cell), ...] in the notebook's order."""
    return [(m.group(1), cell) for cell in notebook.cells if cell.cell_type == "code"
            for m in [EXPLORER_CALL.search(cell.source)] if m]


def pick(cells, which):
    """The explorer `which` (a position from 1, or a factory name) among `cells`."""
    names = [name for name, _ in cells]
    if not cells:
        raise SystemExit("this notebook has no explorer")
    if which.isdigit() and 1 <= int(which) <= len(cells):
        return cells[int(which) - 1]
    if which in names:
        return cells[names.index(which)]
    raise SystemExit(f"EXPLORER={which}: the notebook's explorers are "
                     + ", ".join(f"{i} ({n})" for i, n in enumerate(names, 1)))


def presenter_page(path, which="1"):
    """The presenter's notebook for the notebook at `path` (see the module's docstring)."""
    notebook = nbformat.read(path, as_version=4)
    name, cell = pick(explorer_cells(notebook), which)
    title = path.stem.replace("_", " ")
    top = [nbformat.v4.new_markdown_cell(f"**{title}** · `{name}` · "
                                         f"[the notebook's notes ↓](#{NOTES.replace(' ', '-')})"),
           nbformat.v4.new_code_cell("%matplotlib widget\nfrom planar_arm import plotting, widgets\n"
                                     "plotting.set_projector(True)\n" + cell.source),
           nbformat.v4.new_markdown_cell(f"## {NOTES}\n\n*{title}*, as the students have it.")]
    return nbformat.v4.new_notebook(cells=top + notebook.cells, metadata=notebook.metadata)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("nb")
    parser.add_argument("explorer", nargs="?", default="1")
    parser.add_argument("--out", type=Path, default=ROOT / "build" / "present")
    parser.add_argument("--port", type=int, default=8866, help="Voilà's port (default its own 8866)")
    parser.add_argument("--write-only", action="store_true")
    parser.add_argument("--allow-root", action="store_true")
    args = parser.parse_args(argv)
    path = find_notebook(args.nb)
    args.out.mkdir(parents=True, exist_ok=True)
    target = args.out / f"{path.stem}-present.ipynb"
    nbformat.write(presenter_page(path, args.explorer), target)
    print(f"presenting {path.name}: {target}")
    if not args.write_only:
        root = ["--ServerApp.allow_root=True"] if args.allow_root else []
        argv = [sys.executable, "-m", "voila", "--Voila.ip=127.0.0.1", f"--port={args.port}", *root,
                str(target)]
        os.execv(argv[0], argv)     # Voilà in this process: Ctrl-C stops it as before


if __name__ == "__main__":
    main()
