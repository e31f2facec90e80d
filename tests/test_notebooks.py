"""The stored notebooks are documents: stripped except the checked cells' text, in sheet order."""

import re
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
MARKER = re.compile(r"NBVAL_[A-Z_]+")
KNOWN_MARKERS = {"NBVAL_CHECK_OUTPUT", "NBVAL_IGNORE_OUTPUT", "NBVAL_SKIP", "NBVAL_RAISES_EXCEPTION"}


def test_there_is_one_notebook_per_problem_in_order():
    numbers = [int(p.name[:2]) for p in NOTEBOOKS]
    assert numbers == list(range(1, len(numbers) + 1)), [p.name for p in NOTEBOOKS]
    assert len(numbers) >= 6


@pytest.fixture(params=NOTEBOOKS, ids=lambda p: p.name)
def nb(request):
    return nbformat.read(request.param, as_version=4)


def checked(cell):
    return any(line.strip() == "# NBVAL_CHECK_OUTPUT" for line in cell.source.splitlines())


def test_stored_without_stray_outputs(nb):
    assert "widgets" not in nb.metadata, "widget state is stored: run tools/refresh_notebooks.py"
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        if not checked(cell):
            assert cell.outputs == [] and cell.execution_count is None, cell.source[:80]
            continue
        for out in cell.outputs:
            if out.output_type == "stream":
                assert out.name == "stdout", cell.source[:80]
            else:
                assert set(out.data) == {"text/plain"}, (cell.source[:80], set(out.data))


def test_stored_printing_is_in_one_piece(nb):
    """The kernel splits a cell's printing by timing; stored split, a refresh would show a diff."""
    for cell in nb.cells:
        kinds = [o.output_type for o in cell.get("outputs", [])]
        assert ["stream", "stream"] not in [kinds[i:i + 2] for i in range(len(kinds) - 1)], cell.source[:80]


def test_checked_cells_have_stored_text(nb):
    """A checked cell with no count or no output would compare nothing."""
    cells = [c for c in nb.cells if c.cell_type == "code" and checked(c)]
    assert cells, "no # NBVAL_CHECK_OUTPUT cell"
    for cell in cells:
        assert cell.execution_count is not None and cell.outputs, cell.source[:80]


def test_markers_stand_alone_and_are_known(nb):
    for cell in nb.cells:
        for line in cell.source.splitlines():
            found = MARKER.findall(line)
            if found:
                assert line.strip() == "# " + found[0] and found[0] in KNOWN_MARKERS, line


def test_opens_with_the_question_and_checks_itself(nb):
    assert nb.cells[0].cell_type == "markdown" and nb.cells[0].source.startswith("# ")
    code = "\n".join(c.source for c in nb.cells if c.cell_type == "code")
    assert "assert" in code
    assert "sys.path" not in code, "notebooks import the installed package"


def test_the_site_index_summarises_each_notebook_in_whole_sentences(nb):
    """The static site's index shows each notebook's first paragraph, which in 01, 05 and 07
    leads into a list or a formula: cut there, it stopped in mid-sentence ("… it has")."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        from build_site import title_and_summary, whole_sentences
    finally:
        sys.path.remove(str(ROOT / "tools"))
    title, summary = title_and_summary(nb)
    assert title and summary and summary[-1] in ".?!", (title, summary[-60:])
    assert whole_sentences("One. Two, with a list:") == "One."
