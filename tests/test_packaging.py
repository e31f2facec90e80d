"""The package as it is shipped: the wheel (the lite site's, pip's) must hold every module, and
the environment it is installed into is the locked one."""
import re
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_pyproject_lists_every_subpackage():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    on_disk = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "planar_arm").rglob("__init__.py")}
    assert listed == on_disk, f"pyproject's packages {sorted(listed)} but on disk {sorted(on_disk)}"


def pins(name):
    """{package: version} of the `name==version` lines of a requirements file (names as pip
    compares them: lower case, runs of -_. as one -)."""
    found = {}
    for line in (ROOT / name).read_text(encoding="utf-8").splitlines():
        line = line.split("#")[0].strip()
        if "==" in line and not line.startswith("-"):
            package, version = line.split("==")
            found[re.sub(r"[-_.]+", "-", package).lower()] = version.strip()
    return found


@pytest.mark.parametrize("name", ["requirements.txt", "requirements-lite.txt"])
def test_requirements_apply_the_lock(name):
    lines = (ROOT / name).read_text(encoding="utf-8").splitlines()
    assert "-c constraints.txt" in lines, f"{name} must apply constraints.txt (-c)"


@pytest.mark.parametrize("name", ["requirements.txt", "requirements-test.txt", "requirements-lite.txt"])
def test_the_lock_holds_what_the_requirements_pin(name):
    locked, pinned = pins("constraints.txt"), pins(name)
    differ = {p: (v, locked.get(p)) for p, v in pinned.items() if locked.get(p) != v}
    assert not differ, f"{name} and constraints.txt disagree on {differ} (pinned, locked): run `make lock`"
    assert len(locked) > 100, f"constraints.txt pins only {len(locked)} packages"
