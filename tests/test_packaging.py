"""The package as it is shipped: the wheel (the lite site's, pip's) must hold every module, and
the environment it is installed into is the locked one."""
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.markers import default_environment
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name as canonical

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
            found[canonical(package)] = version.strip()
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


@pytest.mark.parametrize("platform", [
    {"sys_platform": "win32", "os_name": "nt", "platform_system": "Windows", "platform_machine": "AMD64"},
    {"sys_platform": "darwin", "os_name": "posix", "platform_system": "Darwin", "platform_machine": "arm64"},
], ids=["Windows", "macOS"])
def test_the_lock_pins_what_only_another_platform_installs(platform):
    """pip here never sees what only Windows or macOS installs (pywinpty, appnope: requirements
    whose markers hold there): the lock pins those too, so students there get the same versions."""
    environment = {**default_environment(), **platform, "extra": ""}
    installed = {canonical(d.metadata["Name"]) for d in metadata.distributions()}
    theirs = {canonical(r.name) for d in metadata.distributions() for r in map(Requirement, d.requires or [])
              if r.marker and r.marker.evaluate(environment)} - installed
    if not theirs:                   # make test-oldest's environment: a few packages, not the lock's
        pytest.skip("nothing installed here needs a package of that platform's own")
    unpinned = theirs - pins("constraints.txt").keys()
    assert not unpinned, f"constraints.txt lacks {sorted(unpinned)}: run `make lock`"
