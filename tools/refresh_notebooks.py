"""Execute notebooks and store them stripped, keeping only the checked cells' text.

nbval compares a cell's stored output only when the cell has an execution count, so
the cells marked ``# NBVAL_CHECK_OUTPUT`` (the sheet's numbers, iteration tables) keep
their text output and count; every other cell is stored empty. Run after an intended
change (``make notebooks``), then review the diff of the checked outputs.

Usage: python tools/refresh_notebooks.py [NOTEBOOK ...]   (default: notebooks/*.ipynb)
"""

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parent.parent
CHECK = "# NBVAL_CHECK_OUTPUT"
TEXT_OUTPUTS = ("stream", "execute_result", "display_data")


def is_checked(cell):
    """True for a code cell with the marker alone on one of its lines."""
    return cell.cell_type == "code" and any(line.strip() == CHECK for line in cell.source.splitlines())


def text_only(output):
    """The output reduced to its plain text, or None if it has none (images, widgets)."""
    if output.output_type == "stream":
        return output if output.name == "stdout" else None
    if output.output_type in ("execute_result", "display_data") and "text/plain" in output.data:
        if "application/vnd.jupyter.widget-view+json" in output.data:
            return None
        output.data = {"text/plain": output.data["text/plain"]}
        output.metadata = {}
        return output
    return None


def joined(outputs):
    """`outputs` with each run of printed text in one piece: the kernel sends a cell's
    printing in as many pieces as timing makes, and the stored notebook must not depend on it."""
    kept = []
    for output in outputs:
        if kept and output.output_type == "stream" == kept[-1].output_type and output.name == kept[-1].name:
            kept[-1].text += output.text
        else:
            kept.append(output)
    return kept


def strip(nb):
    """Keep the checked cells' text outputs, in one piece, and counts; empty everything else."""
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type != "code":
            continue
        if is_checked(cell):
            cell.outputs = joined([o for o in map(text_only, cell.outputs) if o is not None])
        else:
            cell.outputs, cell.execution_count = [], None
    return nb


def refresh(path):
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(Path(path).parent)}}).execute()
    nbformat.write(strip(nb), path)


def main(argv=None):
    paths = (argv if argv is not None else sys.argv[1:]) or sorted((ROOT / "notebooks").glob("[0-9]*.ipynb"))
    for path in paths:
        print(f"refreshing {path}")
        refresh(path)


if __name__ == "__main__":
    main()
