"""The lite site's build (tools/build_lite.py) without building it: what it does to Pyodide's wheels."""
import base64
import hashlib
import importlib.util
import json
import shutil
import zipfile
from pathlib import Path

import matplotlib
import pytest
from matplotlib import font_manager

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("build_lite", ROOT / "tools" / "build_lite.py")
build_lite = importlib.util.module_from_spec(spec)
spec.loader.exec_module(build_lite)
WHEELS = sorted(build_lite.DEFAULT_PYODIDE_DIR.glob("matplotlib-*.whl"))


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    if not WHEELS:
        pytest.skip(f"no Pyodide matplotlib wheel in {build_lite.DEFAULT_PYODIDE_DIR}")
    copy = Path(shutil.copy2(WHEELS[0], tmp_path_factory.mktemp("wheel")))
    build_lite.own_font_list(copy)
    with zipfile.ZipFile(copy) as z:
        assert z.testzip() is None
        return {name: z.read(name) for name in z.namelist()}


def test_the_lite_sites_matplotlib_reads_the_font_list_it_ships(wheel):
    """Pyodide's matplotlib 3.8.4 came with a newer matplotlib's font list (version 390, written
    on a Mac), so every lite kernel built its own and said so on stderr in each first cell."""
    fonts = json.loads(wheel["matplotlib/fontlist.json"])
    shipped = {name.removeprefix("matplotlib/mpl-data/") for name in wheel
               if name.startswith("matplotlib/mpl-data/fonts/") and name.endswith((".ttf", ".afm"))}
    listed = {f["fname"] for f in fonts["ttflist"] + fonts["afmlist"]}
    assert listed <= shipped and len(listed) > 90, sorted(listed - shipped)      # (no /Library/Fonts/...)
    (record,) = [name for name in wheel if name.endswith(".dist-info/RECORD")]
    line = next(r for r in wheel[record].decode().splitlines() if r.startswith("matplotlib/fontlist.json,"))
    data = wheel["matplotlib/fontlist.json"]
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    assert line == f"matplotlib/fontlist.json,sha256={digest},{len(data)}"


def test_the_font_list_is_the_one_the_wheels_matplotlib_makes_of_its_fonts(wheel, tmp_path):
    fonts = json.loads(wheel["matplotlib/fontlist.json"])
    wheel_version = WHEELS[0].name.split("-")[1]
    if matplotlib.__version__ != wheel_version:      # `make test-oldest` has the wheel's matplotlib
        pytest.skip(f"matplotlib {matplotlib.__version__} here, the wheel's {wheel_version}: "
                    "its own font list is compared in `make test-oldest`")
    assert fonts["_version"] == font_manager.FontManager.__version__
    # what matplotlib itself makes of the same fonts (json_dump writes its own fonts' paths as fonts/...)
    font_manager.json_dump(font_manager.FontManager(), tmp_path / "own.json")
    own = json.loads((tmp_path / "own.json").read_text())["ttflist"]
    own = [f for f in own if f["fname"].startswith("fonts/")]
    key = lambda f: f["fname"]                                          # noqa: E731
    assert sorted(fonts["ttflist"], key=key) == sorted(own, key=key)
