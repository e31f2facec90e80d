"""The command line: the JSON contract field by field, the tables, the exit status, one-line errors."""

import doctest
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from planar_arm import PS05_ARM, closed_form, sheet
from planar_arm import __main__ as cli

ARM = PS05_ARM


def run(capsys, *argv):
    code = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--json")
    assert err == ""
    return code, json.loads(out, parse_constant=pytest.fail)    # strict JSON: no NaN or Infinity


def python_m(*argv, **kwargs):
    return subprocess.run([sys.executable, "-m", "planar_arm", *map(str, argv)],
                          capture_output=True, text=True, timeout=60, **kwargs)


# ---- fk, jacobian, pinv ------------------------------------------------------------------------
def test_fk_at_the_sheet_start(capsys):
    code, d = run_json(capsys, "fk", 90, 0, 8)
    assert code == 0 and set(d) == {"q", "position", "theta"}
    assert d["q"] == [90, 0, 8]
    assert_allclose(d["position"], [0, 18], atol=1e-12)
    assert d["theta"] == pytest.approx(90)


@pytest.mark.parametrize("q", [(30, 60, 7), (-120, 45, 10), (179, -179, 5)])
def test_fk_agrees_with_the_closed_form(capsys, q):
    _, d = run_json(capsys, "fk", *q)
    assert_allclose(d["position"], closed_form.position(ARM.from_degrees(q)), atol=1e-12)
    assert d["theta"] == pytest.approx(q[0] + q[1])


def test_jacobian_position_and_pose(capsys):
    code, d = run_json(capsys, "jacobian", 90, 0, 8)
    assert code == 0 and d["q"] == [90, 0, 8]
    assert_allclose(d["J"], [[-18, -8, 0], [0, 0, 1]], atol=1e-12)
    _, d = run_json(capsys, "jacobian", 90, 0, 8, "--pose")
    assert_allclose(d["J"], [[-18, -8, 0], [0, 0, 1], [1, 1, 0]], atol=1e-12)


def test_pinv_right_is_the_sheet_corrected(capsys):
    code, d = run_json(capsys, "pinv", 90, 0, 8)
    assert code == 0 and d["method"] == "right"
    assert_allclose(d["J"], [[-18, -8, 0], [0, 0, 1]], atol=1e-12)
    assert_allclose(d["J_pinv"], [[-0.046392, 0], [-0.020619, 0], [0, 1]], atol=1e-6)
    assert_allclose(d["singular_values"], [19.697716, 1], atol=1e-6)
    assert "U" not in d


def test_pinv_svd_returns_the_factors(capsys):
    _, d = run_json(capsys, "pinv", 90, 0, 8, "--method", "svd")
    U, S, Vt, J = (np.array(d[k]) for k in ("U", "S", "Vt", "J"))
    W = np.zeros((2, 3))
    W[[0, 1], [0, 1]] = S
    assert_allclose(U @ W @ Vt, J, atol=1e-12)
    assert_allclose(Vt @ Vt.T, np.eye(3), atol=1e-12)     # the sheet's Vᵀ has a zero row
    assert_allclose(d["J_pinv"], [[-0.046392, 0], [-0.020619, 0], [0, 1]], atol=1e-6)
    assert_allclose(d["S"], d["singular_values"])


def test_pinv_damped_uses_lambda(capsys):
    _, d = run_json(capsys, "pinv", 30, 60, 7, "--method", "damped", "--damping", 0.5)
    J = np.array(d["J"])
    assert d["damping"] == 0.5
    assert_allclose(d["J_pinv"], J.T @ np.linalg.inv(J @ J.T + 0.25 * np.eye(2)), atol=1e-12)


def test_pinv_left_applies_to_the_square_pose_jacobian(capsys):
    _, d = run_json(capsys, "pinv", 30, 60, 7, "--method", "left", "--pose")
    assert_allclose(np.array(d["J_pinv"]) @ np.array(d["J"]), np.eye(3), atol=1e-12)


# ---- ik ----------------------------------------------------------------------------------------
IK_KEYS = {"method", "success", "status", "message", "iterations", "q", "position", "theta", "error", "trace"}
TRACE_KEYS = {"k", "q", "position", "theta", "error", "dq"}


def test_ik_newton_from_the_sheet_start(capsys):
    code, d = run_json(capsys, "ik", "--method", "newton", "--target", 5, 10, "--start", 90, 0, 8)
    assert code == 0 and IK_KEYS <= set(d)
    assert d["method"] == "newton" and d["success"] is True and d["status"] == "converged"
    assert d["message"].startswith(f"converged in {d['iterations']} iterations")
    trace = d["trace"]
    assert len(trace) == d["iterations"] + 1 and [s["k"] for s in trace] == list(range(len(trace)))
    assert all(set(s) == TRACE_KEYS for s in trace)
    first = trace[0]
    assert first["q"] == [90, 0, 8] and first["theta"] == pytest.approx(90)
    assert_allclose(first["position"], [0, 18], atol=1e-12)
    assert first["error"] == pytest.approx(np.hypot(5, 8))
    assert_allclose(first["dq"], [-0.231959, -0.103093, -8], atol=1e-6)     # Δq in radians, before α
    assert trace[-1]["dq"] is None and all(s["dq"] is not None for s in trace[:-1])
    assert_allclose(d["position"], [5, 10], atol=1e-6)
    assert d["error"] < 1e-6 and d["error"] == trace[-1]["error"]
    assert d["q"] == trace[-1]["q"] and d["position"] == trace[-1]["position"]
    for s in trace:                                     # every entry is consistent with fk, l2 within limits
        assert_allclose(s["position"], ARM.position(ARM.from_degrees(s["q"])), atol=1e-9)
        assert s["theta"] == pytest.approx(s["q"][0] + s["q"][1])
        assert 5 <= s["q"][2] <= 10


def test_ik_defaults_are_the_sheet(capsys):
    _, d = run_json(capsys, "ik", "--method", "newton")
    assert d["trace"][0]["q"] == list(sheet.Q0_DEG) and d["target"] == list(sheet.TARGET)
    assert d["alpha"] == 1 and d["inverse"] == "right" and d["limits"] == "clip"
    _, d = run_json(capsys, "ik", "--method", "gradient")
    assert d["alpha"] == 0.01 and d["success"]


def test_ik_first_steps_are_the_sheet_corrected(capsys):
    computed = sheet.computed()
    _, d = run_json(capsys, "ik", "--method", "newton", "--alpha", sheet.ALPHA_NEWTON)
    q1 = np.array(d["trace"][1]["q"])
    assert_allclose(q1 % [360, 360, np.inf], computed["newton_q1"], atol=1e-9)       # 88.671°, 359.409°, 7.2
    _, d = run_json(capsys, "ik", "--method", "gradient", "--alpha", sheet.ALPHA_GRADIENT)
    assert_allclose(d["trace"][0]["dq"], [-90, -40, -8], atol=1e-12)                 # Jᵀe = −∇E(q0)
    assert_allclose(np.array(d["trace"][1]["q"]) % [360, 360, np.inf], computed["gradient_q1"], atol=1e-9)


@pytest.mark.parametrize("n", [0, 1, 3])
def test_ik_max_iter_caps_the_steps(capsys, n):
    code, d = run_json(capsys, "ik", "--method", "newton", "--max-iter", n)
    assert code == 1 and d["success"] is False and d["status"] == "max_iter"
    assert len(d["trace"]) <= n + 1 and d["iterations"] <= n


def test_ik_ignoring_limits_reaches_l2_1_18(capsys):
    code, d = run_json(capsys, "ik", "--method", "newton", "--limits", "ignore")
    assert code == 0 and d["limits"] == "ignore"
    assert round(d["q"][2], 2) == 1.18
    assert_allclose(d["position"], [5, 10], atol=1e-6)


def test_ik_out_of_reach(capsys):
    code, d = run_json(capsys, "ik", "--method", "newton", "--target", 25, 0)
    assert code == 1 and d["success"] is False and d["status"] == "out_of_reach"
    assert "out of reach" in d["message"]
    assert_allclose(d["position"], [20, 0], atol=1e-6)        # the closest reachable point
    assert d["error"] == pytest.approx(5, abs=1e-6)


def test_ik_full_pose_target(capsys):
    _, fk = run_json(capsys, "fk", 30, 60, 8)
    code, d = run_json(capsys, "ik", "--target", *fk["position"], "--theta", fk["theta"])
    assert code == 0 and d["inverse"] == "inv"
    assert_allclose(d["position"], fk["position"], atol=1e-6)
    assert (d["theta"] - 90) % 360 == pytest.approx(0, abs=1e-6)


def test_ik_a_singular_start_says_what_to_type(capsys):
    """At α2 = 90° the pose Jacobian is singular (det J = l1 cos α2): the advice reads on a
    command line as in Python (it said "inverse='svd'"), and the advice works."""
    pose = ("--target", 8.660254, 13, "--theta", 90, "--start", 0, 90, 8)      # K(30°, 60°, 8), θ = 90°
    code, out, _ = run(capsys, "ik", *pose)
    assert code == 1 and "singular Jacobian" in out and 'inverse "svd" or "damped"' in out
    assert run(capsys, "ik", *pose, "--inverse", "svd")[0] == 0


def test_ik_divergence_is_reported_in_valid_json(capsys):
    code, d = run_json(capsys, "ik", "--method", "gradient", "--alpha", 20, "--limits", "ignore")
    assert code == 1 and d["status"] == "diverged" and d["trace"][-1]["dq"] is None


@pytest.mark.parametrize("method", ["newton", "gradient"])
def test_ik_a_step_that_overflows_is_a_divergence(capsys, method):
    """α = 1e308 makes q inf: the run diverged (exit 1), not bad input (it was exit 2, "q must be finite")."""
    code, d = run_json(capsys, "ik", "--method", method, "--alpha", 1e308)
    assert code == 1 and d["status"] == "diverged"


def test_json_keeps_a_huge_finite_number(capsys):
    """12 decimals of 1e300 overflow; the number itself is finite and stays one (it was null)."""
    code, d = run_json(capsys, "fk", 1e300, 0, 8)
    assert code == 0 and d["q"] == [1e300, 0, 8] and d["theta"] == 1e300


# ---- tables ------------------------------------------------------------------------------------
def test_fk_table(capsys):
    code, out, _ = run(capsys, "fk", 90, 0, 8)
    assert code == 0
    assert out.splitlines() == ["q = (α1, α2, l2) = (90°, 0°, 8)", "K(q) = (x, y) = (0, 18)", "θ = α1 + α2 = 90°"]


def test_a_huge_number_is_shown_in_scientific_notation(capsys):
    """Written out in full, 1e300 would be 300 digits, most of them the float's rounding noise."""
    code, out, _ = run(capsys, "fk", 1e300, 2.5e16, 8)
    assert code == 0
    assert out.splitlines()[0] == "q = (α1, α2, l2) = (1e+300°, 2.5e+16°, 8)"
    assert out.splitlines()[2] == "θ = α1 + α2 = 1e+300°"


def test_matrix_tables(capsys):
    _, out, _ = run(capsys, "jacobian", 90, 0, 8)
    assert [line.split() for line in out.splitlines()[-2:]] == [["x", "-18", "-8", "0"], ["y", "0", "0", "1"]]
    _, out, _ = run(capsys, "pinv", 90, 0, 8, "--method", "svd")
    assert ["α1", "-0.046392", "0"] in [line.split() for line in out.splitlines()]
    assert "singular values: 19.697716, 1" in out and "Vᵀ =" in out


def test_ik_table_subsamples_long_traces(capsys):
    code, out, _ = run(capsys, "ik", "--method", "gradient")
    _, d = run_json(capsys, "ik", "--method", "gradient")
    lines = out.splitlines()
    n = len(d["trace"])
    assert code == 0 and n > 13
    assert lines[2].split() == ["k", "α1", "[°]", "α2", "[°]", "l2", "x", "y", "‖e‖"]
    ks = [line.split()[0] for line in lines[3:-1]]
    assert ks == [str(k) for k in range(10)] + ["⋮"] + [str(k) for k in range(n - 3, n)]
    assert lines[-1] == d["message"]
    assert lines[3].split() == ["0", "90", "0", "8", "0", "18", "9.43"]


def test_sheet_table_marks_every_slip(capsys):
    code, out, _ = run(capsys, "sheet")
    assert code == 0
    rows = {line.split()[1]: line for line in out.splitlines() if line[:2] in (" ✓", " ✗")}
    assert list(rows) == list(sheet.PRINTED)
    for r in sheet.compare():
        line = rows[r["name"]]
        assert line.startswith(" ✓" if r["agrees"] else " ✗")
        assert ("slip [" in line) == bool(r["slip"])
    assert "[-0.04644 0; -0.02064 0; 0 1]" in rows["J_pinv_right"]
    assert "[-0.046392 0; -0.020619 0; 0 1]" in rows["J_pinv_right"]
    assert "[88.671 359.4093 7.2]" in rows["newton_q1"]
    assert all(name in out for name in sheet.FORMULA_SLIPS)


def test_sheet_json(capsys):
    code, d = run_json(capsys, "sheet")
    assert code == 0 and [r["name"] for r in d["numbers"]] == list(sheet.PRINTED)
    computed = sheet.computed()
    for r in d["numbers"]:
        p = sheet.PRINTED[r["name"]]
        assert_allclose(r["printed"], p.value)
        assert_allclose(r["computed"], computed[r["name"]], atol=1e-12)
        assert r["slip"] == p.slip
    assert {r["name"] for r in d["numbers"] if r["slip"]} == set(sheet.slips())
    assert d["formula_slips"] == sheet.FORMULA_SLIPS


# ---- invalid input: exit 2, one line on stderr naming the problem --------------------------------
@pytest.mark.parametrize("argv, named", [
    ("fk 90 0 12", "l2 = 12 is outside its limits [5, 10]"),
    ("fk nan 0 8", "q must be finite"),
    ("fk 90 0 inf", "q must be finite"),
    ("fk x 0 8", "argument A1"),
    ("fk 90 0", "L2"),
    ("jacobian 90 0 nan", "q must be finite"),
    ("pinv 90 0 8 --method left", "use the right pseudo-inverse"),
    ("pinv 90 90 8 --pose", "use svd or damped"),
    ("pinv 90 0 8 --method damped --damping 0", "damping must be a single number > 0"),
    ("pinv 90 0 8 --method damped --damping nan", "damping must be finite"),
    ("pinv 90 0 8 --damping 0.5", "--damping applies only to --method damped"),
    ("pinv 90 0 8 --method inv", "--method"),
    ("ik --alpha -1", "alpha must be a single number > 0, got -1.0"),
    ("ik --alpha nan", "alpha must be finite"),
    ("ik --tol 0", "tol must be a single number > 0"),
    ("ik --max-iter -1", "max_iter must be an integer >= 0"),
    ("ik --max-iter 2.5", "--max-iter"),
    ("ik --max-iter 100000000", "max_iter must be at most 100000"),
    ("ik --start 90 0 12", "start: l2 = 12 is outside its limits [5, 10]"),
    ("ik --start 90 -400 8", "start: α2 = -400° is more than a full turn: give each angle within ±360°"),
    ("ik --start nan 0 8", "start must be finite"),
    ("ik --target nan 10", "target must be finite"),
    ("ik --target 5", "--target"),
    ("ik --theta inf", "theta must be finite"),
    ("ik --theta -2578.31", "theta: -2578.31° is more than a full turn: give θ within ±360°"),
    ("ik --inverse inv", "square Jacobian"),
    ("ik --method gradient --inverse svd", "--inverse applies only to --method newton"),
    ("ik --damping 0.3", "--damping applies only to --inverse damped"),
    ("ik --limits sometimes", "--limits"),
    ("ik --method bfgs", "--method"),
    ("", "COMMAND"),
    ("bogus", "bogus"),
])
def test_bad_input_exits_2_with_one_line(capsys, argv, named):
    code, out, err = run(capsys, *argv.split())
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("error: ") and named in err
    assert "Traceback" not in err


# ---- the real command ------------------------------------------------------------------------------
def test_python_m_planar_arm_ik_newton_json():
    p = python_m("ik", "--method", "newton", "--json")
    assert p.returncode == 0 and p.stderr == ""
    d = json.loads(p.stdout)
    assert d["status"] == "converged"
    assert_allclose(d["trace"][0]["dq"], [-0.231959, -0.103093, -8], atol=1e-6)
    assert_allclose(d["position"], [5, 10], atol=1e-6)


def test_python_m_planar_arm_exit_codes():
    assert python_m("ik", "--max-iter", 3, "--json").returncode == 1
    p = python_m("fk", 90, 0, 12)
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr == "error: l2 = 12 is outside its limits [5, 10]\n"


def test_a_closed_pipe_is_not_an_error(monkeypatch, tmp_path):
    """``planar-arm ik --json | head -c 100``: the reader went away; no BrokenPipeError escapes."""
    class ClosedPipe:
        def __init__(self, file):
            self.file = file

        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")

        def fileno(self):
            return self.file.fileno()

    with open(tmp_path / "stdout", "w") as file:
        monkeypatch.setattr(sys, "stdout", ClosedPipe(file))
        assert cli.main(["ik", "--method", "newton", "--json"]) == 0


@pytest.mark.skipif(not (Path(sys.executable).parent / "planar-arm").exists(),
                    reason="the console script is not installed next to this interpreter")
def test_console_script():
    p = subprocess.run([str(Path(sys.executable).parent / "planar-arm"), "fk", "90", "0", "8", "--json"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0
    assert_allclose(json.loads(p.stdout)["position"], [0, 18], atol=1e-12)


def test_help_returns_0(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and all(c in out for c in ("fk", "jacobian", "pinv", "ik", "sheet"))


def test_the_module_examples_run():
    """pytest's --doctest-modules skips __main__.py, so its examples are run here."""
    result = doctest.testmod(cli)
    assert result.attempted > 0 and result.failed == 0
