"""Write constraints.txt: every package the course, its tests and the lite build install, at one version.

requirements.txt pins what the course asks for by name (JupyterLab, the widgets, numpy,
...) and applies constraints.txt (``-c``) to everything those pull in (ipykernel, tornado,
pillow, traitlets, ... about a hundred packages), so that a class installing on different
days gets the same environment, and CI tests the one students get. requirements-test.txt
(with requirements.txt) and requirements-lite.txt (the lite site's build tools, in a venv of
their own) apply it too.

The versions are pip's own resolution of the three requirements files together
(without the constraints) for Python 3.11.0, the oldest that the course supports, from
wheels only: a version that needs a newer Python (such as soupsieve 4, Python >= 3.11.5,
which Debian 12's Python 3.11.2 cannot install) is not chosen. Then every pinned version is
looked up for each Python and platform in :data:`TARGETS` (wheels only, nothing installed):
where one has no wheel, students there would compile it from source, so the script says
which and fails; hold that package back in :data:`HOLD`, and run it again.

pip evaluates environment markers for the machine it runs on only, so the packages that only
another platform needs (pywinpty and colorama on Windows, appnope on macOS) are found from
the resolved packages' own requirements, with the markers evaluated as on each target
(:data:`MARKERS`), and resolved for that platform's wheels; the file says where each applies
(a constraint for a package that is not installed is unused).

Usage: python tools/lock.py   (``make lock``; needs the registry, installs nothing; a few minutes)
"""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    from packaging.markers import default_environment
    from packaging.requirements import Requirement
    from packaging.utils import canonicalize_name as canonical
except ImportError:                       # pip carries its own copy
    from pip._vendor.packaging.markers import default_environment
    from pip._vendor.packaging.requirements import Requirement
    from pip._vendor.packaging.utils import canonicalize_name as canonical

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "constraints.txt"
#: The files that apply OUT (-c).
REQUIREMENTS = ("requirements.txt", "requirements-test.txt", "requirements-lite.txt")
OLDEST_PYTHON = "3.11"  # pip reads it as 3.11.0
#: Held back, each with its reason: a newer release lacks a wheel that students need.
HOLD = ["argon2-cffi-bindings<26  # 26.x has no wheel for Intel Macs"]
#: The Pythons and the platforms (pip's wheel tags) that every pinned version must have wheels for.
PYTHONS = ("3.11", "3.12", "3.13", "3.14")
TARGETS = {
    "Linux x86_64": ["manylinux_2_28_x86_64", "manylinux_2_17_x86_64", "manylinux2014_x86_64",
                     "manylinux_2_5_x86_64", "manylinux1_x86_64"],
    "Linux aarch64": ["manylinux_2_28_aarch64", "manylinux_2_17_aarch64", "manylinux2014_aarch64"],
    "Windows x64": ["win_amd64"],
    "macOS arm64": ["macosx_14_0_arm64", "macosx_11_0_arm64", "macosx_10_9_universal2",
                    "macosx_11_0_universal2"],
    "macOS x86_64 (Intel)": ["macosx_13_0_x86_64", "macosx_11_0_x86_64", "macosx_10_15_x86_64",
                             "macosx_10_13_x86_64", "macosx_10_9_x86_64", "macosx_10_9_universal2"],
}
#: Each target as environment markers see it (the rest as on Linux, Python OLDEST_PYTHON.0).
MARKERS = {
    "Linux x86_64": {"sys_platform": "linux", "platform_system": "Linux", "os_name": "posix",
                     "platform_machine": "x86_64"},
    "Linux aarch64": {"sys_platform": "linux", "platform_system": "Linux", "os_name": "posix",
                      "platform_machine": "aarch64"},
    "Windows x64": {"sys_platform": "win32", "platform_system": "Windows", "os_name": "nt",
                    "platform_machine": "AMD64"},
    "macOS arm64": {"sys_platform": "darwin", "platform_system": "Darwin", "os_name": "posix",
                    "platform_machine": "arm64"},
    "macOS x86_64 (Intel)": {"sys_platform": "darwin", "platform_system": "Darwin", "os_name": "posix",
                             "platform_machine": "x86_64"},
}
HEADER = f"""\
# Every package that requirements.txt, requirements-test.txt and requirements-lite.txt install,
# at one version, so that every student (and CI) gets the same environment; they apply it (-c).
# Made by `make lock` (tools/lock.py): pip's resolution for Python {OLDEST_PYTHON}.0 and newer,
# wheels only, each version with wheels for Python {PYTHONS[0]} to {PYTHONS[-1]} on
# {", ".join(TARGETS)}.
# A line "only on ..." is a package that only those platforms install.
# Edit the requirements (or tools/lock.py's HOLD), not this file, then run `make lock` again.
"""


def requirements():
    """The requirement lines of the files in REQUIREMENTS, without the constraints, the
    nested -r and the editable planar_arm (whose dependencies they list)."""
    lines = []
    for name in REQUIREMENTS:
        for line in (ROOT / name).read_text(encoding="utf-8").splitlines():
            line = line.split("#")[0].strip()
            if line and not line.startswith(("-c", "-r", "-e")):
                lines.append(line)
    return lines


def dry_run(requirements, work, *options):
    """pip's install of the `requirements` file for another Python or platform, pretended
    (nothing installed); the completed process."""
    return subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--dry-run",
                           "--ignore-installed", "--only-binary=:all:", "--target", str(work / "target"),
                           "-r", str(requirements), *options], capture_output=True, text=True)


def platforms(target):
    """pip's options for `target`'s wheels (and pure-Python ones)."""
    return [option for tag in [*TARGETS[target], "any"] for option in ("--platform", tag)]


def resolve(lines, work, *options):
    """What pip would install for `lines` on Python OLDEST_PYTHON (`options`: more of pip's,
    such as platforms): {name: version}, and each one's requirement lines (with markers)."""
    (work / "in.txt").write_text("\n".join(lines) + "\n", encoding="utf-8")
    done = dry_run(work / "in.txt", work, "--python-version", OLDEST_PYTHON,
                   "--report", str(work / "report.json"), *options)
    if done.returncode:
        sys.exit(f"pip could not resolve {lines}:\n{done.stderr}")
    found = [item["metadata"] for item in json.loads((work / "report.json").read_text())["install"]]
    return ({m["name"]: m["version"] for m in found},
            [line for m in found for line in m.get("requires_dist", [])])


def platform_only(pins, required):
    """{name: targets} of the packages that the `required` lines ask for only on some TARGETS,
    their markers evaluated as there: those not among the `pins` pip resolved here."""
    here = {canonical(name) for name in pins}
    environment = {**default_environment(), "python_version": OLDEST_PYTHON,
                   "python_full_version": f"{OLDEST_PYTHON}.0", "extra": ""}
    only = {}
    for line in required:
        requirement = Requirement(line)
        for target, markers in MARKERS.items():
            if (canonical(requirement.name) not in here and requirement.marker
                    and requirement.marker.evaluate({**environment, **markers})):
                only.setdefault(canonical(requirement.name), set()).add(target)
    return only


def missing_wheels(pins, only, work):
    """The (Python, platform, pip's complaint) for which the versions a platform installs
    (all but other platforms' own) lack a wheel."""
    missing = []
    for target in TARGETS:
        lines = [f"{name}=={version}" for name, version in pins.items()
                 if target in only.get(canonical(name), TARGETS)]
        (work / "pins.txt").write_text("\n".join(lines) + "\n", encoding="utf-8")
        for python in PYTHONS:
            done = dry_run(work / "pins.txt", work, "--no-deps", "--python-version", python,
                           *platforms(target))
            if done.returncode:
                complaint = [line for line in done.stderr.splitlines() if line.startswith("ERROR")]
                missing.append((python, target, complaint[-1] if complaint else done.stderr.strip()))
    return missing


def where(name, only):
    """The comment that says where a platform's own package applies ("" for all)."""
    targets = only.get(canonical(name))
    return f"  # only on {', '.join(t for t in TARGETS if t in targets)}" if targets else ""


def main():
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        pins, required = resolve(requirements() + HOLD, work)
        only = platform_only(pins, required)
        (work / "common.txt").write_text("".join(f"{n}=={v}\n" for n, v in pins.items()), encoding="utf-8")
        for target in TARGETS:
            names = sorted(name for name, targets in only.items() if target in targets)
            if names:
                found = resolve(names, work, "-c", str(work / "common.txt"), *platforms(target))[0]
                for name in found.keys() - pins.keys():             # and what those need
                    only.setdefault(canonical(name), set()).add(target)
                pins |= found
        names = sorted(pins, key=str.lower)
        OUT.write_text(HEADER + "".join(f"{name}=={pins[name]}{where(name, only)}\n" for name in names),
                       encoding="utf-8")
        print(f"{OUT.name}: {len(pins)} packages ({len(only)} for some platforms only: "
              f"{', '.join(sorted(only))}); looking up their wheels ...")
        missing = missing_wheels(pins, only, work)
    for python, target, complaint in missing:
        print(f"Python {python} on {target}: {complaint}")
    if missing:
        sys.exit(f"{OUT.name} has versions without wheels (above): hold them back in HOLD, then run again")
    print(f"every version has wheels for Python {PYTHONS[0]} to {PYTHONS[-1]} on {', '.join(TARGETS)}")


if __name__ == "__main__":
    main()
