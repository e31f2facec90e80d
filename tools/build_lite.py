#!/usr/bin/env python3
"""Build the course as a self-contained JupyterLite site: the notebooks run in the browser.

    python tools/build_lite.py                          # -> build/lite/
    python tools/build_lite.py --pyodide-dir ../shared/pyodide-0.27.7 --out /tmp/lite

The site is static files: JupyterLite (jupyterlite-core, from requirements-lite.txt, which
``make lite`` installs into .venv-lite), the
Pyodide kernel (jupyterlite-pyodide-kernel), the Pyodide 0.27.7 runtime (npm
``pyodide@0.27.7``) and every wheel the notebooks load, so it works with no network at all.
The wheels, and where they come from:

* numpy, matplotlib, pillow, ... (Pyodide's WebAssembly builds, which no registry serves):
  from ``--pyodide-dir`` (``PYODIDE_DIR``; default ``../shared/pyodide-0.27.7`` when that
  folder exists), else fetched from Pyodide's 0.27.7 release; either way each file's
  SHA-256 must equal the one in the runtime's ``pyodide-lock.json``. Matplotlib's font list
  is then rewritten for the matplotlib it ships with (:func:`own_font_list`).
* sympy, mpmath, ipywidgets, ipympl, comm: PyPI wheels pinned by hash in
  requirements-lite-kernel.txt.
* planar_arm: built from this checkout as a pure-Python (py3-none-any) wheel.

The site's ``pyodide-lock.json`` lists exactly the shipped wheels (with the hashes of the
files shipped) and the course's own packages with their dependencies. The kernel loads a
lock package when a cell imports it, so the first ``from planar_arm import ...`` brings
numpy, matplotlib, sympy and the widgets, and no notebook needs an install cell; matplotlib
and ipympl it loads at its start, for a notebook whose first cell is ``%matplotlib widget`` alone. PyPI
fallback is off: nothing is fetched from another host.

The notebooks are the stored ones with the site's kernel in their metadata (KERNEL_METADATA),
so that opening one leaves it unchanged.

settings/overrides.json sets the site's JupyterLab (4.4) settings: the command-mode
ArrowLeft/ArrowRight bindings (move between headings) off, so that a focused slider takes
the arrow keys; windowing "none", so that every cell is in the page ("full" hides the
cells off screen, and "defer" throws in its table of contents); no news fetching.

Downloads are cached in ``build/cache/`` (``--cache``) and checked against the hashes
pinned here on every build.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
import urllib.request
import zipfile
from base64 import urlsafe_b64encode
from importlib.metadata import version
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PYODIDE_VERSION = "0.27.7"
# npm packages: (spec, tarball, sha256 of the tarball)
PYODIDE_NPM = ("pyodide@0.27.7", "pyodide-0.27.7.tgz",
               "89d5d952675eb08e11286e52c7238f1248ce71726e896db9703e73bef23dc343")
RUNTIME_FILES = ("pyodide.js", "pyodide.mjs", "pyodide.asm.js", "pyodide.asm.wasm",
                 "python_stdlib.zip", "package.json")
RELEASE_URL = f"https://cdn.jsdelivr.net/pyodide/v{PYODIDE_VERSION}/full/"
DEFAULT_PYODIDE_DIR = REPO.parent / "shared" / f"pyodide-{PYODIDE_VERSION}"
KERNEL_WHEELS = REPO / "requirements-lite-kernel.txt"
OVERRIDES = REPO / "settings" / "overrides.json"
# The site's kernel as it describes itself (jupyterlite-pyodide-kernel 0.6.1: its kernelspec and its
# kernel_info reply). JupyterLab writes both into a notebook's metadata when the kernel starts; in a
# notebook stored with them, that changes nothing, so one opened and closed unchanged asks no
# "Save changes?". (The stored notebooks carry JupyterLab's ipykernel, "python3".)
KERNEL_METADATA = {
    "kernelspec": {"name": "python", "display_name": "Python (Pyodide)", "language": "python"},
    "language_info": {"codemirror_mode": {"name": "python", "version": 3}, "file_extension": ".py",
                      "mimetype": "text/x-python", "name": "python", "nbconvert_exporter": "python",
                      "pygments_lexer": "ipython3", "version": "3.8"}}

# What the kernel itself loads (micropip; IPython with jedi for completion; ssl), beside
# the packages that the added lock entries below depend on.
KERNEL_ROOTS = ("micropip", "ipython", "jedi", "ssl")
# Lock entries for the packages that Pyodide does not ship: name -> (imports, depends).
ADDED = {
    "comm": (["comm"], ["traitlets"]),
    "ipywidgets": (["ipywidgets"], ["comm", "ipython", "traitlets"]),
    "ipympl": (["ipympl"], ["ipython", "ipywidgets", "matplotlib", "numpy", "pillow",
                            "traitlets"]),
    "planar-arm": (["planar_arm"], ["numpy", "matplotlib", "sympy", "ipywidgets", "ipympl"]),
}
# The kernel-side versions must match the JupyterLab extensions found in this environment.
MATCH_FRONTEND = ("ipywidgets", "ipympl")


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def checked(path: Path, expected: str) -> Path:
    got = sha256(path)
    if got != expected:
        raise SystemExit(f"build_lite: {path} has SHA-256 {got}, expected {expected}")
    return path


def normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def npm_tarball(spec: str, name: str, digest: str, cache: Path) -> Path:
    """An npm package's tarball, from the cache or `npm pack`, checked against `digest`."""
    path = cache / name
    if not path.exists():
        cache.mkdir(parents=True, exist_ok=True)
        subprocess.run(["npm", "pack", spec, "--silent", "--pack-destination", str(cache)],
                       check=True, stdout=subprocess.DEVNULL)
    return checked(path, digest)


def kernel_wheels(cache: Path) -> dict[str, Path]:
    """The PyPI wheels of requirements-lite-kernel.txt (hash-checked by pip), by name."""
    pins = dict(re.findall(r"^([A-Za-z0-9_.-]+)==(\S+)", KERNEL_WHEELS.read_text(), re.M))
    for name in MATCH_FRONTEND:
        if version(name) != pins[name]:
            raise SystemExit(f"build_lite: the kernel's {name} {pins[name]} must equal "
                             f"this environment's {version(name)} (its JupyterLab extension)")
    folder = cache / "pypi"
    subprocess.run([sys.executable, "-m", "pip", "download", "--quiet", "--no-deps",
                    "--only-binary=:all:", "--require-hashes", "-r", str(KERNEL_WHEELS),
                    "-d", str(folder)], check=True)
    wheels = {}
    for name, ver in pins.items():
        found = sorted(folder.glob(f"{name.replace('-', '_')}-{ver}-*.whl"))
        if not found:
            raise SystemExit(f"build_lite: no wheel of {name}=={ver} in {folder}")
        wheels[normal(name)] = found[0]
    return wheels


def planar_arm_wheel(dest: Path) -> Path:
    """planar_arm from this checkout as a py3-none-any wheel."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                        "-w", tmp, str(REPO)], check=True)
        (wheel,) = Path(tmp).glob("planar_arm-*-py3-none-any.whl")
        return Path(shutil.copy2(wheel, dest / wheel.name))


def closure(lock: dict, roots) -> set[str]:
    seen, todo = set(), [normal(r) for r in roots]
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo += [normal(d) for d in lock[name]["depends"]]
    return seen


def pyodide_file(name: str, digest: str, pyodide_dir: Path | None, cache: Path,
                 dest: Path) -> None:
    """Copy one file of the Pyodide distribution into `dest`, checked against the lock."""
    if pyodide_dir is not None:
        source = pyodide_dir / name
        if not source.exists():
            raise SystemExit(f"build_lite: {source} is missing")
    else:
        source = cache / "pyodide" / name
        if not source.exists():
            source.parent.mkdir(parents=True, exist_ok=True)
            print(f"  fetching {RELEASE_URL}{name}")
            try:
                urllib.request.urlretrieve(RELEASE_URL + name, source)
            except OSError as exc:
                source.unlink(missing_ok=True)
                raise SystemExit(f"build_lite: no {DEFAULT_PYODIDE_DIR} (or --pyodide-dir) "
                                 f"and {RELEASE_URL}{name} cannot be fetched: {exc}")
    shutil.copy2(checked(source, digest), dest / name)


def stage_pyodide(static: Path, pyodide_dir: Path | None, cache: Path) -> dict:
    """The runtime and every wheel into `static`, with the site's pyodide-lock.json."""
    static.mkdir(parents=True)
    with tarfile.open(npm_tarball(*PYODIDE_NPM, cache)) as tar:
        for name in RUNTIME_FILES + ("pyodide-lock.json",):
            with tar.extractfile(f"package/{name}") as src, open(static / name, "wb") as out:
                shutil.copyfileobj(src, out)
    lock = json.loads((static / "pyodide-lock.json").read_text(encoding="utf-8"))
    packages = {normal(k): v for k, v in lock["packages"].items()}
    pypi = kernel_wheels(cache)
    wheel = planar_arm_wheel(static)
    files = {"planar-arm": wheel, **pypi}
    for name, (imports, depends) in ADDED.items():
        ver = wheel.name.split("-")[1] if name == "planar-arm" else None
        packages[name] = {"name": name, "version": ver or files[name].name.split("-")[1],
                          "file_name": "", "install_dir": "site", "sha256": "",
                          "package_type": "package", "imports": imports,
                          "depends": depends, "unvendored_tests": False, "shared_library": False}
    keep = closure(packages, [*KERNEL_ROOTS, *ADDED])
    for name in sorted(keep):
        entry = packages[name]
        if name in files:  # ours or PyPI's: the lock carries the shipped file's hash
            if files[name].parent != static:
                shutil.copy2(files[name], static / files[name].name)
            entry.update(file_name=files[name].name, sha256=sha256(files[name]))
        else:
            pyodide_file(entry["file_name"], entry["sha256"], pyodide_dir, cache, static)
            if name == "matplotlib":
                own_font_list(static / entry["file_name"])
                entry["sha256"] = sha256(static / entry["file_name"])
    lock["packages"] = {name: packages[name] for name in sorted(keep)}
    (static / "pyodide-lock.json").write_text(json.dumps(lock, indent=1), encoding="utf-8")
    return lock


def own_font_list(wheel: Path) -> None:
    """Matplotlib's font list in Pyodide's matplotlib wheel, rewritten (in place) as the one its own
    version reads.

    Pyodide 0.27.7 ships matplotlib 3.8.4 with a ``fontlist.json`` that a newer matplotlib wrote
    (its version 390, not 3.8.4's 330) on a Mac (488 of its 526 TrueType fonts at macOS paths).
    3.8.4 refuses it, so every kernel built its own and printed "Matplotlib is building the font
    cache" on stderr in each notebook's first cell. The list kept: the version that the wheel's
    ``font_manager.py`` reads, and only the fonts that ship in the wheel (``fonts/...``), whose
    entries are what 3.8.4 itself makes of them. The wheel's RECORD gets the file's new hash.
    """
    with zipfile.ZipFile(wheel) as z:
        items = [(info, z.read(info)) for info in z.infolist()]
    files = {info.filename: data for info, data in items}
    fonts = json.loads(files["matplotlib/fontlist.json"])
    reads = int(re.search(rb"^    __version__ = (\d+)$", files["matplotlib/font_manager.py"], re.M)[1])
    fonts.update(_version=reads, ttflist=[f for f in fonts["ttflist"] if not f["fname"].startswith("/")])
    data = json.dumps(fonts, indent=2).encode()
    digest = urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    (record,) = [name for name in files if name.endswith(".dist-info/RECORD")]
    lines = [f"matplotlib/fontlist.json,sha256={digest},{len(data)}"
             if line.startswith("matplotlib/fontlist.json,") else line
             for line in files[record].decode().splitlines()]
    files.update({"matplotlib/fontlist.json": data, record: ("\n".join(lines) + "\n").encode()})
    with zipfile.ZipFile(wheel, "w") as z:
        for info, _ in items:
            z.writestr(info, files[info.filename])


def lite_json() -> dict:
    return {"jupyter-lite-schema-version": 0, "jupyter-config-data": {
        "appName": "planar-arm",
        "litePluginSettings": {"@jupyterlite/pyodide-kernel-extension:kernel": {
            "disablePyPIFallback": True, "pipliteUrls": [],
            # matplotlib and ipympl at the kernel's start: `%matplotlib widget` alone in a new
            # notebook's first cell imports nothing itself, so nothing would load them before it
            "loadPyodideOptions": {"packages": ["matplotlib", "ipympl"]}}}}}


def contents(notebooks_dir: Path, dest: Path) -> Path:
    """The notebooks as stored, with the site's kernel in their metadata (KERNEL_METADATA), and
    their README: what the student's file browser shows."""
    dest.mkdir(parents=True)
    for path in sorted(notebooks_dir.glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        nb["metadata"].update(KERNEL_METADATA)
        (dest / path.name).write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    if (notebooks_dir / "README.md").exists():
        shutil.copy2(notebooks_dir / "README.md", dest / "README.md")
    return dest


def build(out: Path, pyodide_dir: Path | None, cache: Path, notebooks_dir: Path) -> dict:
    # (not beside `out` with its name as prefix: jupyterlite then skips its jupyter-lite.json)
    work = cache / "lite-dir"
    for folder in (work, out):
        if folder.exists():
            shutil.rmtree(folder)
    lock = stage_pyodide(work / "static" / "pyodide", pyodide_dir, cache)
    (work / "jupyter-lite.json").write_text(json.dumps(lite_json(), indent=1), encoding="utf-8")
    shutil.copy2(OVERRIDES, work / "overrides.json")  # read from the lite dir, for every app
    files = contents(notebooks_dir, work / "files")
    env = {k: v for k, v in os.environ.items() if k != "JUPYTERLITE_PYODIDE_URL"}
    subprocess.run([sys.executable, "-m", "jupyterlite_core", "build", "--lite-dir", str(work),
                    "--contents", str(files), "--output-dir", str(out),
                    "--no-sourcemaps",
                    "--no-unused-shared-packages",
                    f"--LiteBuildConfig.cache_dir={cache / 'jupyterlite'}"],
                   check=True, cwd=work, env=env)
    shutil.rmtree(work)
    return lock


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    env_dir = os.environ.get("PYODIDE_DIR") or None
    parser.add_argument("--pyodide-dir", type=Path, default=env_dir and Path(env_dir),
                        help="the Pyodide 0.27.7 wheels (default: $PYODIDE_DIR, else "
                             f"{DEFAULT_PYODIDE_DIR} if it exists, else fetched)")
    parser.add_argument("--out", type=Path, default=REPO / "build" / "lite")
    parser.add_argument("--cache", type=Path, default=REPO / "build" / "cache")
    parser.add_argument("--notebooks-dir", type=Path, default=REPO / "notebooks")
    args = parser.parse_args(argv)
    pyodide_dir = args.pyodide_dir
    if pyodide_dir is None and DEFAULT_PYODIDE_DIR.is_dir():
        pyodide_dir = DEFAULT_PYODIDE_DIR
    if pyodide_dir is not None and not pyodide_dir.is_dir():
        print(f"build_lite: PYODIDE_DIR {pyodide_dir} is not a folder", file=sys.stderr)
        return 1
    start = time.perf_counter()
    lock = build(args.out.resolve(), pyodide_dir, args.cache.resolve(), args.notebooks_dir)
    size = sum(p.stat().st_size for p in args.out.rglob("*") if p.is_file())
    print(f"build_lite: {args.out} ({size / 1e6:.0f} MB, {len(lock['packages'])} packages, "
          f"Pyodide {PYODIDE_VERSION} from {pyodide_dir or RELEASE_URL}, "
          f"{time.perf_counter() - start:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
