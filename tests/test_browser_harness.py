"""The browser tests' own judgement, without a browser: which console messages they let
pass, which widget views they call unrendered, and which notebooks they expect sliders and Play
in (tests/browser/_harness.py)."""
from __future__ import annotations

import pytest

from browser._harness import PLAY_SOURCE, SLIDER_SOURCE, allowed_because, notebooks, source_of, unrendered

LAB = "http://127.0.0.1:38401/static/lab/jlab_core.8811dd2733d03721.js?v=8811dd2733d03721"
# As chromium logged it on CI, after a notebook was closed.
FOCUS_ON_CLOSED = (
    "console.error: TypeError: Cannot read properties of null (reading 'footer')\n"
    f"    at ez._ensureFocus ({LAB}:13616:51980)\n"
    f"    at ez.onActivateRequest ({LAB}:13616:50333)\n"
    f"    at ez.processMessage ({LAB}:13664:231350)\n"
    f"    at {LAB}:13664:204052  [{LAB}]")


@pytest.mark.parametrize("entry", [
    FOCUS_ON_CLOSED,
    "console.error: Failed to load resource: net::ERR_FAILED  "
    "[https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-chtml-full.js]",
])
def test_known_harmless_messages_pass(entry):
    assert allowed_because(entry) is not None


@pytest.mark.parametrize("entry", [
    # the same failure from another function, or from a page of ours, is a real error
    FOCUS_ON_CLOSED.replace("_ensureFocus", "_onCellInserted"),
    FOCUS_ON_CLOSED.replace("onActivateRequest", "onUpdateRequest"),
    FOCUS_ON_CLOSED.replace("/static/lab/jlab_core.", "/files/planar_arm_site."),
    FOCUS_ON_CLOSED.replace("'footer'", "'model'"),
    "console.error: TypeError: Cannot read properties of null (reading 'footer')",
    # a resource of this machine that fails to load is a bug of ours
    "console.error: Failed to load resource: net::ERR_FAILED  "
    "[http://127.0.0.1:8888/static/app.js]",
    "pageerror: ReferenceError: planarArm is not defined",
])
def test_everything_else_fails(entry):
    assert allowed_because(entry) is None


def test_unrendered_names_each_view_that_is_not_drawn():
    views = [
        {"cell": 3, "rendered": True, "text": "α1 [°] 90.0"},
        {"cell": 7, "rendered": False, "text": "Loading widget..."},
        {"cell": 9, "rendered": True, "text": "Error displaying widget: model not found"},
        {"cell": 12, "rendered": False, "text": ""},
    ]
    assert unrendered(views) == [
        "cell 7: 'Loading widget...'",
        "cell 9: 'Error displaying widget: model not found'",
        "cell 12: 'nothing rendered'",
    ]
    assert unrendered(views[:1]) == []


def test_the_slider_and_play_tests_skip_only_the_notebooks_without_them():
    """A slider or Play test skips a notebook whose source makes none; elsewhere it waits for them
    and fails when none renders. A notebook left out of either list would let its test skip."""
    without = lambda source: [p.stem for p in notebooks() if not source.search(source_of(p))]  # noqa: E731
    assert without(SLIDER_SOURCE) == ["03_pseudo_inverse"]
    assert without(PLAY_SOURCE) == ["01_forward_kinematics", "02_jacobian", "03_pseudo_inverse"]
