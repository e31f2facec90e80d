"""The package as it is shipped: the wheel (the lite site's, pip's) must hold every module."""
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_pyproject_lists_every_subpackage():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    on_disk = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "planar_arm").rglob("__init__.py")}
    assert listed == on_disk, f"pyproject's packages {sorted(listed)} but on disk {sorted(on_disk)}"
