"""Shared machinery of the browser tests: servers, notebook discovery, page helpers.

Nothing here imports Playwright at module level, so that collecting (or skipping) the
browser tests never needs it.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
NOTEBOOKS_DIR = Path(os.environ.get("PLANAR_ARM_NOTEBOOKS_DIR", REPO / "notebooks"))
ARTIFACTS = Path(os.environ.get("PLANAR_ARM_ARTIFACTS", REPO / "artifacts" / "browser"))

CHROMIUM = os.environ.get("PLANAR_ARM_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
    "--disable-dev-shm-usage",
]
VIEWPORT = {"width": 1400, "height": 1300}  # tall enough for a whole explorer

# A notebook whose source says it uses widgets must show rendered widgets in the browser.
WIDGET_SOURCE = re.compile(
    r"ipywidgets|planar_arm\.widgets|from planar_arm import[^\n]*widgets|"
    r"\b\w+_explorer\s*\(|\brace\s*\(|%matplotlib\s+(widget|ipympl)")
# ... and one that builds an iterate animation must show a Play button.
PLAY_SOURCE = re.compile(r"\b(ik|family)_explorer\s*\(|\brace\s*\(|\bPlay\s*\(")
# ... and one that makes an explorer (or a slider) must show sliders.
SLIDER_SOURCE = re.compile(r"\b\w+_explorer\s*\(|\brace\s*\(|Slider\s*\(")

# Console messages proven harmless, each with the reason. Everything else fails the test.
CONSOLE_ALLOW = [
    # The tests block every request that leaves this machine (the pages must work
    # offline) and Chromium logs each blocked load. Only such loads of other hosts are
    # allowed here (the static pages' MathJax is local now; the lite test fails on any
    # request to another host anyway). A failed load from 127.0.0.1 still fails the test.
    (re.compile(r"^console\.error: Failed to load resource: net::ERR_FAILED  "
                r"\[https?://(?!127\.0\.0\.1[:/])"), "blocked request to another host"),
    # JupyterLab 4's Notebook._ensureFocus reads this.layout.footer when an activate
    # request reaches it; Lumino posts that request without checking for disposal, and a
    # widget's layout is null only once it is disposed. So this is Lab tidying up after a
    # notebook the tests have closed, with nothing left on screen (seen once on CI, just
    # after the notebook before had been closed).
    (re.compile(r"^console\.error: TypeError: Cannot read properties of null "
                r"\(reading 'footer'\)\s+at \w+\._ensureFocus .*\s+at \w+\.onActivateRequest "
                r".*/static/lab/jlab_core\.", re.S), "Lab focusing a closed notebook"),
]


def allowed_because(entry: str) -> str | None:
    """Why a console entry is harmless (see CONSOLE_ALLOW), or None when it is an error."""
    return next((why for pattern, why in CONSOLE_ALLOW if pattern.search(entry)), None)


def log_timing(line: str) -> None:
    """Append a line to the run's timings.txt, beside the screenshots."""
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    with open(ARTIFACTS / "timings.txt", "a", encoding="utf-8") as log:
        log.write(line + "\n")


# (app, notebook) -> (seconds to an idle kernel after opening, seconds of Run All)
TIMINGS: dict[tuple[str, str], tuple[float, float]] = {}
# "app notebook play k: … frames/s shown …", one line per Play measured (test_play_frame_rate)
PLAY_RATES: list[str] = []


def record_timing(app: str, notebook: str, kernel_s: float, run_all_s: float) -> None:
    TIMINGS[(app, notebook)] = (kernel_s, run_all_s)
    log_timing(f"{app} {notebook}: kernel ready {kernel_s:.1f}s, run all {run_all_s:.1f}s")


def timing_table() -> list[str]:
    """Each notebook's kernel-ready and Run All seconds, one column pair per app."""
    apps = sorted({a for a, _ in TIMINGS}, key=lambda a: (a != "lab", a))
    names = sorted({n for _, n in TIMINGS})
    lines = [f"{'notebook':28}" + "".join(f" | {a + ' kernel':>12} {a + ' run all':>13}"
                                          for a in apps)]
    for name in names:
        cells = [TIMINGS.get((a, name)) for a in apps]
        lines.append(f"{name:28}" + "".join(
            f" | {c[0]:11.1f}s {c[1]:12.1f}s" if c else f" | {'-':>12} {'-':>13}" for c in cells))
    return lines


# What a widget view shows while (or instead of) rendering.
WIDGET_TROUBLE = ("Loading widget", "Error displaying widget", "Failed to load model class")


def unrendered(views: list[dict]) -> list[str]:
    """The widget views that have not (or not properly) rendered, described.

    ``views``: one ``{"cell", "rendered", "text"}`` per widget-view output.
    """
    return [f"cell {v['cell']}: {v['text'] or 'nothing rendered'!r}" for v in views
            if not v["rendered"] or any(bad in v["text"] for bad in WIDGET_TROUBLE)]


CHECK_MARK = "# NBVAL_CHECK_OUTPUT"


def outputs_text(outputs: list[dict]) -> str:
    """What nbval compares: the streams' text and the results' text/plain, in order."""
    parts = []
    for out in outputs:
        if out.get("output_type") == "stream":
            text = out.get("text", "")
        else:
            text = out.get("data", {}).get("text/plain", "")
        parts.append(text if isinstance(text, str) else "".join(text))
    return "".join(parts)


def checked_outputs(path: Path) -> list[str]:
    """The stored text of each ``# NBVAL_CHECK_OUTPUT`` cell of a notebook, in order."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    return [outputs_text(c.get("outputs", [])) for c in nb.get("cells", [])
            if c.get("cell_type") == "code"
            and any(line.strip() == CHECK_MARK for line in "".join(c["source"]).splitlines())]


def notebooks() -> list[Path]:
    """Every notebook of the course, in order (new ones are picked up automatically)."""
    return sorted(p for p in NOTEBOOKS_DIR.glob("*.ipynb") if p.is_file())


def source_of(path: Path) -> str:
    nb = json.loads(path.read_text(encoding="utf-8"))
    return "\n".join("".join(c.get("source", "")) for c in nb.get("cells", [])
                     if c.get("cell_type") == "code")


def uses_widgets(path: Path) -> bool:
    return bool(WIDGET_SOURCE.search(source_of(path)))


def needs_play(path: Path) -> bool:
    return bool(PLAY_SOURCE.search(source_of(path)))


def first_widget_notebook(prefer: str = "04") -> Path | None:
    nbs = notebooks()
    for p in nbs:
        if p.name.startswith(prefer) and uses_widgets(p):
            return p
    return next((p for p in nbs if uses_widgets(p)), None)


def copy_notebooks(dest: Path) -> Path:
    """A copy of the notebooks folder: the run never touches the stored notebooks."""
    def ignore(folder, names):
        skip = {".ipynb_checkpoints", "__pycache__"}
        return [n for n in names if n in skip
                or not (os.path.isfile(os.path.join(folder, n))
                        or os.path.isdir(os.path.join(folder, n)))]  # sockets, fifos

    shutil.copytree(NOTEBOOKS_DIR, dest, ignore=ignore, dirs_exist_ok=True)
    return dest


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def server_env(home: Path) -> dict:
    """Environment for servers and their kernels: live widgets, no user configuration."""
    env = dict(os.environ)
    for var in ("PLANAR_ARM_STATIC", "MPLBACKEND", "JUPYTER_TOKEN"):
        env.pop(var, None)
    for var, sub in (("JUPYTER_CONFIG_DIR", "config"), ("JUPYTER_DATA_DIR", "data"),
                     ("JUPYTER_RUNTIME_DIR", "runtime"), ("IPYTHONDIR", "ipython"),
                     ("MPLCONFIGDIR", "mpl")):
        (home / sub).mkdir(parents=True, exist_ok=True)
        env[var] = str(home / sub)
    return env


class Server:
    """A server process in its own process group, logged to a file, stopped for sure."""

    def __init__(self, argv: list[str], env: dict, log: Path, cwd: Path | None = None):
        log.parent.mkdir(parents=True, exist_ok=True)
        self.log_path = log
        self._log = open(log, "w", encoding="utf-8")
        self.proc = subprocess.Popen(argv, env=env, cwd=cwd, stdout=self._log,
                                     stderr=subprocess.STDOUT, start_new_session=True)

    def wait_until(self, ready, name: str, what: str, timeout: float) -> None:
        """Poll ``ready()`` until it is true; the server (`name`) must not exit meanwhile,
        and `what` must be up within `timeout` seconds."""
        deadline = time.monotonic() + timeout
        while not ready():
            if self.proc.poll() is not None:
                raise RuntimeError(f"{name} exited with {self.proc.returncode}:\n{self.log()}")
            if time.monotonic() > deadline:
                raise TimeoutError(f"{what} not up after {timeout:g} s:\n{self.log()}")
            time.sleep(0.25)

    def wait_http(self, url: str, timeout: float = 90.0) -> None:
        def answers():
            try:
                with urllib.request.urlopen(url, timeout=5) as r:
                    return r.status == 200
            except OSError:
                return False

        self.wait_until(answers, "server", url, timeout)

    def log(self) -> str:
        self._log.flush()
        return self.log_path.read_text(encoding="utf-8", errors="replace")[-4000:]

    def stop(self) -> None:
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGTERM)  # the server and its kernels
                self.proc.wait(timeout=15)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                try:
                    os.killpg(self.proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                self.proc.wait(timeout=5)
        self._log.close()


class StaticServer:
    """A folder served over HTTP on 127.0.0.1 from a thread (WebAssembly with its MIME type,
    which browsers require); ``with StaticServer(folder) as base: ...``."""

    def __init__(self, folder: Path):
        import functools
        import http.server
        import threading

        class Quiet(http.server.SimpleHTTPRequestHandler):
            extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                              ".wasm": "application/wasm", ".mjs": "text/javascript"}

            def log_message(self, *args):
                pass

        handler = functools.partial(Quiet, directory=str(folder))
        self.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
        threading.Thread(target=self.server.serve_forever, daemon=True).start()
        self.base = f"http://127.0.0.1:{self.server.server_address[1]}"

    def __enter__(self) -> str:
        return self.base

    def __exit__(self, *exc) -> None:
        self.server.shutdown()
        self.server.server_close()


def lab_settings(settings_dir: Path) -> None:
    """User settings for the test's Lab: no news pop-up, no update checks."""
    ext = settings_dir / "@jupyterlab" / "apputils-extension"
    ext.mkdir(parents=True, exist_ok=True)
    (ext / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False}), encoding="utf-8")


def start_lab(root: Path, home: Path, log: Path) -> tuple[Server, str, str]:
    """JupyterLab on 127.0.0.1 serving ``root``; returns (server, base_url, token)."""
    port, token = free_port(), "planar-arm-" + os.urandom(8).hex()
    settings = home / "lab-user-settings"
    lab_settings(settings)
    argv = [
        sys.executable, "-m", "jupyterlab", "--no-browser", "--ip=127.0.0.1",
        f"--port={port}", "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}", "--ServerApp.allow_root=True",
        "--LabApp.expose_app_in_browser=True", f"--ServerApp.root_dir={root}",
        f"--LabApp.user_settings_dir={settings}",
        f"--LabApp.workspaces_dir={home / 'lab-workspaces'}",
    ]
    server = Server(argv, server_env(home), log, cwd=root)
    base = f"http://127.0.0.1:{port}"
    server.wait_http(f"{base}/api/status?token={token}")
    return server, base, token


def start_voila_tree(root: Path, home: Path, log: Path) -> tuple[Server, str]:
    """Voila serving a folder: /voila/render/NAME.ipynb runs one notebook in a fresh
    kernel; returns (server, base_url)."""
    port = free_port()
    argv = [sys.executable, "-m", "voila", "--no-browser", "--Voila.ip=127.0.0.1",
            f"--port={port}", "--ServerApp.allow_root=True", str(root)]
    server = Server(argv, server_env(home), log, cwd=root)
    # Voila answers once it prints its banner
    server.wait_until(lambda: "running at" in server.log(), "voila", "voila", 60)
    return server, f"http://127.0.0.1:{port}"


def delete_sessions(base: str, token: str) -> None:
    """Shut every kernel of the Lab server down (one notebook's kernel at a time runs)."""
    hdr = {"Authorization": f"token {token}"}
    req = urllib.request.Request(f"{base}/api/sessions", headers=hdr)
    with urllib.request.urlopen(req, timeout=10) as r:
        sessions = json.load(r)
    for s in sessions:
        req = urllib.request.Request(f"{base}/api/sessions/{s['id']}", headers=hdr,
                                     method="DELETE")
        try:
            urllib.request.urlopen(req, timeout=10).close()
        except OSError:
            pass


# ---------------------------------------------------------------------------- pages


class ConsoleLog:
    """Console errors and uncaught page errors of one page."""

    def __init__(self, page):
        self.entries: list[str] = []
        page.on("console", self._console)
        page.on("pageerror", lambda err: self.entries.append(f"pageerror: {err}"))

    def _console(self, msg) -> None:
        if msg.type == "error":
            loc = msg.location or {}
            where = loc.get("url", "")
            self.entries.append(f"console.error: {msg.text}" + (f"  [{where}]" if where else ""))

    def dump(self, path: Path, title: str, since: int = 0) -> None:
        """Append every entry to a log, the allowed ones marked as such."""
        with open(path, "a", encoding="utf-8") as log:
            log.write(f"== {title}\n")
            for e in self.entries[since:]:
                why = allowed_because(e)
                log.write(f"  {'allowed (' + why + ')' if why else 'ERROR'}: {e}\n")

    def unexpected(self, since: int = 0) -> list[str]:
        return [e for e in self.entries[since:] if allowed_because(e) is None]


FINGERPRINT_JS = """
(root) => Array.from(root.querySelectorAll('canvas, img')).map((n) => {
  let s;
  try { s = n.tagName === 'CANVAS' ? n.toDataURL() : (n.currentSrc || n.src || ''); }
  catch (e) { s = 'unreadable:' + e; }
  let h = 2166136261;
  for (let i = 0; i < s.length; i++) { h ^= s.charCodeAt(i); h = Math.imul(h, 16777619); }
  return n.tagName + ':' + s.length + ':' + (h >>> 0).toString(16);
})
"""

HAS_FIGURE_JS = "(root) => root.querySelectorAll('canvas, img').length > 0"


def figure_scope(handle):
    """The output that holds a control and its figure (the whole page if none does)."""
    return handle.evaluate_handle(
        """(el) => {
             const out = el.closest('.jp-OutputArea-output') || el.closest('.jp-OutputArea');
             return out && out.querySelector('canvas, img') ? out : document.body;
           }""")


def fingerprint(scope) -> list[str]:
    return scope.evaluate(FINGERPRINT_JS)


def wait_changed(page, scope, before: list[str], timeout_ms: int) -> bool:
    try:
        page.wait_for_function(
            "([root, before]) => JSON.stringify((" + FINGERPRINT_JS + ")(root)) !== before",
            arg=[scope, json.dumps(before, separators=(",", ":"))], timeout=timeout_ms, polling=100)
        return True
    except Exception:  # playwright TimeoutError
        return False


def wait_stable(page, scope, quiet_ms: int = 400, timeout_ms: int = 6000) -> list[str]:
    """The figure's fingerprint once it has stopped changing (ipympl redraws on resize,
    e.g. right after scrolling into view)."""
    last, since = fingerprint(scope), time.monotonic()
    deadline = since + timeout_ms / 1000
    while time.monotonic() < deadline:
        page.wait_for_timeout(100)
        now = fingerprint(scope)
        if now != last:
            last, since = now, time.monotonic()
        elif (time.monotonic() - since) * 1000 >= quiet_ms:
            break
    return last


# A round trip to the current notebook's kernel (JupyterLab's page only).
KERNEL_ROUND_TRIP_JS = """
async () => {
  const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
  const session = w && w.sessionContext && w.sessionContext.session;
  if (!session || !session.kernel) return false;
  await session.kernel.requestKernelInfo();
  return true;
}
"""


def kernel_caught_up(page) -> bool:
    """Wait for the current notebook's kernel to answer a kernel_info request. It handles
    its shell messages in order, so by then it has handled every widget message the page
    sent before (a new room for a figure, say), however busy the machine. False where the
    page has no JupyterLab notebook (Voila)."""
    return page.evaluate(KERNEL_ROUND_TRIP_JS)


def readout(slider) -> str:
    r = slider.query_selector(".widget-readout")
    return (r.inner_text() if r else "").strip()


def drag_slider(page, slider, fraction: float = 0.35) -> None:
    """Drag the slider's handle with the mouse, towards the end with more room."""
    handle = slider.query_selector(".noUi-handle")
    handle.scroll_into_view_if_needed()
    box = handle.evaluate(
        """(h) => { const t = h.closest('.noUi-target').getBoundingClientRect();
                    const b = h.getBoundingClientRect();
                    return {tx: t.x, ty: t.y, tw: t.width, th: t.height,
                            cx: b.x + b.width / 2, cy: b.y + b.height / 2}; }""")
    x, y = box["cx"], box["cy"]
    page.mouse.move(x, y)
    page.mouse.down()
    if box["tw"] >= box["th"]:  # horizontal
        right = (box["tx"] + box["tw"]) - x
        left = x - box["tx"]
        dx = fraction * box["tw"] * (1 if right >= left else -1)
        page.mouse.move(x + dx, y, steps=8)
    else:  # vertical
        down = (box["ty"] + box["th"]) - y
        up = y - box["ty"]
        dy = fraction * box["th"] * (1 if down >= up else -1)
        page.mouse.move(x, y + dy, steps=8)
    page.mouse.up()


def try_sliders(page, sliders, shot, timeout_ms: int = 8000) -> dict:
    """Drag the sliders in turn until one changes the figure next to it.

    ``shot(tag, scope)`` saves a screenshot. Returns what happened, for the assertion.
    """
    tried = []
    for i, slider in enumerate(sliders):
        if slider.query_selector(".noUi-target[disabled]") or not slider.is_visible():
            continue
        scope = figure_scope(slider)
        if not scope.evaluate(HAS_FIGURE_JS):
            tried.append(f"slider {i}: no figure next to it")
            continue
        label = slider.inner_text().strip().replace("\n", " ")
        slider.scroll_into_view_if_needed()
        before_fig, before_val = wait_stable(page, scope), readout(slider)
        shot(f"slider{i}-before-drag", scope)
        drag_slider(page, slider)
        changed = wait_changed(page, scope, before_fig, timeout_ms)
        after_val = readout(slider)
        page.wait_for_timeout(300)  # let the last redraw land before the picture
        shot(f"slider{i}-after-drag", scope)
        tried.append(f"slider {i} ({label!r}): value {before_val!r} -> {after_val!r}, "
                     f"figure {'changed' if changed else 'unchanged'}")
        if changed and after_val != before_val:
            return {"ok": True, "tried": tried}
    return {"ok": False, "tried": tried}


def slider_outputs(page, path: Path):
    """The notebook's outputs that hold a slider (a locator); fails if it makes sliders but shows
    none, skips the test if it makes none. Under load the sliders may still be rendering after
    Run All (a drag test was skipped so in CI while Play, a moment later, found them)."""
    import pytest

    outputs = page.locator(".jp-OutputArea-output:has(.widget-slider .noUi-handle)")
    if outputs.count() == 0:
        if not SLIDER_SOURCE.search(source_of(path)):
            pytest.skip("no slider in this notebook")
        try:
            outputs.first.wait_for(state="attached", timeout=15_000)
        except Exception:  # noqa: BLE001 — Playwright's TimeoutError
            pytest.fail("the notebook makes sliders, but none rendered (in 15 s)")
    return outputs


def explorer_sliders(page, path: Path) -> list:
    """The sliders of the first output that holds sliders and a figure (an explorer);
    skips the test when the notebook has none."""
    import pytest

    outputs = slider_outputs(page, path)
    for k in range(outputs.count()):
        out = outputs.nth(k).element_handle()
        if out.query_selector("canvas, img"):
            return out.query_selector_all(".widget-slider")
    pytest.skip("no slider beside a figure in this notebook")


def play_buttons(page, path: Path) -> list:
    """The notebook's Play widgets; fails if it builds an animation but shows none, skips
    the test if it has none."""
    import pytest

    plays = page.locator(".jupyter-widgets.widget-play")
    if plays.count() == 0:
        if not needs_play(path):
            pytest.skip("no Play button in this notebook")
        try:
            plays.first.wait_for(state="attached", timeout=15_000)  # it may still be rendering
        except Exception:  # noqa: BLE001 — Playwright's TimeoutError
            pytest.fail("the notebook builds an animation, but no Play button rendered (in 15 s)")
    return [plays.nth(k).element_handle() for k in range(plays.count())]


def press_arrow_key(page, sliders, shot, timeout_ms: int = 8000) -> dict:
    """Focus a slider's handle (keyboard users tab to it) and press ArrowRight (ArrowLeft
    at its maximum), in command mode: its value and the figure next to it must change.
    The lite site's JupyterLab 4.4 takes the keys for its command-mode ArrowLeft/ArrowRight
    bindings unless settings/overrides.json switches them off."""
    for i, slider in enumerate(sliders):
        if slider.query_selector(".noUi-target[disabled]") or not slider.is_visible():
            continue
        handle = slider.query_selector(".noUi-handle")
        scope = figure_scope(slider)
        handle.scroll_into_view_if_needed()
        page.keyboard.press("Escape")  # command mode, as after Run All
        before_fig, before_val = wait_stable(page, scope), readout(slider)
        handle.focus()
        focused = handle.evaluate("(h) => document.activeElement === h")
        at_max = handle.evaluate(
            "(h) => h.getAttribute('aria-valuenow') === h.getAttribute('aria-valuemax')")
        key = "ArrowLeft" if at_max else "ArrowRight"
        page.keyboard.press(key)
        changed = wait_changed(page, scope, before_fig, timeout_ms)
        after_val = readout(slider)
        page.wait_for_timeout(300)
        shot(f"slider{i}-after-arrow", scope)
        tried = (f"slider {i}: focused {focused}, {key}: value {before_val!r} -> {after_val!r}, "
                 f"figure {'changed' if changed else 'unchanged'}")
        return {"ok": focused and changed and after_val != before_val, "tried": tried}
    return {"ok": False, "tried": "no enabled visible slider"}


def press_play(page, play, shot, watch_ms: int = 8000) -> dict:
    """Press a Play button; watch the readouts of the sliders next to it advance."""
    scope = play.evaluate_handle(
        "(el) => el.closest('.jp-OutputArea-output') || el.closest('.jp-OutputArea') "
        "|| document.body")
    play.scroll_into_view_if_needed()
    read_js = ("(root) => Array.from(root.querySelectorAll('.widget-slider .widget-readout'))"
               ".map((r) => r.innerText.trim())")
    has_fig = scope.evaluate(HAS_FIGURE_JS)
    before_fig = wait_stable(page, scope) if has_fig else []
    shot("play-before", scope)
    samples = [scope.evaluate(read_js)]
    button = play.query_selector("button")
    button.click()
    advanced = False
    deadline = time.monotonic() + watch_ms / 1000
    while time.monotonic() < deadline and not advanced:
        page.wait_for_timeout(100)
        samples.append(scope.evaluate(read_js))
        advanced = _advanced(samples[-2:])       # the earlier pairs were looked at already
    # watch a little longer so the figure shows a later iterate, then stop the animation
    page.wait_for_timeout(500)
    samples.append(scope.evaluate(read_js))
    fig_changed = has_fig and fingerprint(scope) != before_fig
    shot("play-after", scope)
    try:
        button.click()  # pause
    except Exception:   # detached meanwhile
        pass
    first, last = samples[0], samples[-1]
    return {"advanced": advanced or _advanced(samples[-2:]), "figure_changed": fig_changed,
            "has_figure": has_fig, "readouts": f"{first} -> {last}"}


def _number(text: str):
    try:
        return float(text.replace("\u2212", "-"))
    except ValueError:
        return None


def _advanced(samples: list[list[str]]) -> bool:
    for a, b in zip(samples, samples[1:]):
        for x, y in zip(a, b):
            nx, ny = _number(x), _number(y)
            if nx is not None and ny is not None and ny > nx:
                return True
    return False
