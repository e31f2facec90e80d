"""Bad input gets a clear error, nothing crashes: every public function of the package, given a
malformed value in one argument (the others valid), either accepts it or raises ValueError.

The functions are those in the modules' ``__all__`` (and the sheet arm's methods), so a new one
is checked too; good() gives a valid value for each argument name, and a new name needs one.
Matplotlib's own objects and style arguments (``fig``, ``ax``, ``color``, ...) go to matplotlib
as they are; the self-checks' answers have their own tests (they never raise at all).
"""
import gc
import inspect

import numpy as np
import pytest
import sympy as sp

from planar_arm import (PS05_ARM, arm, closed_form, convergence, ik, numdiff, pinv, plotting,
                        rotations3d, selfcheck, sheet, symbolic, transforms)

BAD = [None, "abc", np.nan, np.inf, -1.0, 0.0, [], [[]], [1.0, 2.0], [1.0, 2.0, 3.0, 4.0],
       [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], [np.nan, 1.0, 2.0], [1, "a", 3], {}, np.zeros((2, 2, 2))]
#: Fewer for the figures, each of which takes a while to make when it is accepted.
BAD_FOR_FIGURES = [None, "abc", np.nan, -1.0, [], [1.0, 2.0], {}]
PASSED_TO_MATPLOTLIB = {"fig", "ax", "color", "colors", "alpha", "zorder"}
#: Passed wherever a function takes them (unless that is the argument under test), to keep it quick.
QUICK = {"alphas": [0.001, 0.01], "max_frames": 3, "max_iter": 50}
RUN = ik.newton(PS05_ARM, sheet.TARGET, sheet.q0())
BATCH = ik.solve_batch(PS05_ARM, sheet.TARGET, [sheet.q0()] * 2)
J0 = PS05_ARM.jacobian(sheet.q0())
MAP = convergence.basin_map(PS05_ARM, sheet.TARGET, n=6)
SWEEP = convergence.step_sweep(PS05_ARM, sheet.TARGET, sheet.q0(), alphas=[0.001, 0.01])


def good(folder):
    """A valid value for every argument name (fresh, for the functions that change them)."""
    J = PS05_ARM.jacobian(sheet.q0())
    return {
        "arm": PS05_ARM, "q": sheet.q0(), "q0": sheet.q0(), "q0s": sheet.q0(), "q_deg": sheet.Q0_DEG,
        "angles_and_lengths": (90, 0, 8), "target": sheet.TARGET, "x": [5.0, 10.0], "a": 0.3, "l": 2.0,
        "roll": 0.1, "pitch": 0.2, "yaw": 0.3, "R": rotations3d.rot_x(0.3), "quat": [1.0, 0.0, 0.0, 0.0],
        "A": J, "J": J, "e": np.array([5.0, -8.0]), "dq": np.array([0.1, 0.1, -0.5]), "alpha": 0.1,
        "f": np.sin, "result": RUN, "results": [RUN], "errors": RUN.errors, "name": "j", "length": 10.0,
        "limits": (5.0, 10.0), "maps": MAP, "n": 6, "sweeps": SWEEP,
        "nit": 10, "path": folder / "figure.png", "expr": symbolic.K(), "answer": [0, 18],
        "answer_q1_deg": [88.671, -0.591, 7.2], "titles": ("run",), "labels": ("run",), "by": "branch",
        "every_label": False, "figsize": (4, 3), "size": (640, 360), "l1": 10.0, "jacobian": symbolic.J(),
        "fig": plotting.new_figure(), "ax": plotting.new_figure().add_subplot(),
    }


def public_functions():
    modules = [transforms, arm, pinv, ik, closed_form, convergence, rotations3d, numdiff, symbolic,
               selfcheck, sheet, plotting]
    found = [(f"{m.__name__.split('.')[-1]}.{name}", getattr(m, name)) for m in modules
             for name in m.__all__ if inspect.isfunction(inspect.unwrap(getattr(m, name)))]
    methods = [(f"Arm.{name}", getattr(PS05_ARM, name)) for name in dir(PS05_ARM)
               if not name.startswith("_") and inspect.ismethod(getattr(PS05_ARM, name))]
    return found + methods


@pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")
@pytest.mark.parametrize("name, f", public_functions(), ids=[n for n, _ in public_functions()])
def test_a_malformed_argument_is_accepted_or_refused_with_a_value_error(name, f, tmp_path):
    valid, crashes = good(tmp_path), {}
    arguments = [p for p in inspect.signature(f).parameters.values() if p.kind is p.POSITIONAL_OR_KEYWORD]
    args = {p.name: valid[p.name] for p in arguments if p.default is p.empty}
    args |= {p.name: QUICK[p.name] for p in arguments if p.name in QUICK}
    for p in arguments:
        if (name.startswith("plotting.") and p.name in PASSED_TO_MATPLOTLIB
                or name.startswith("selfcheck.") and p.name.startswith("answer")):
            continue
        for bad in BAD_FOR_FIGURES if name.startswith("plotting.") else BAD:
            try:
                with np.errstate(all="ignore"):
                    f(**{**args, p.name: bad})
            except ValueError:
                pass
            except Exception as err:        # noqa: BLE001 — what the test looks for
                crashes.setdefault((p.name, type(err)), f"{p.name}={bad!r}: {type(err).__name__}: {err}")
    if name == "plotting.animation":    # what it accepted goes now, under this test's filter
        gc.collect()
    if name == "plotting.subplots":     # pyplot keeps the figures it made (and matplotlib 3.8 warns
        import matplotlib.pyplot as plt  # when a later backend switch closes them)
        plt.close("all")
    assert not crashes, f"{name} crashed on:\n" + "\n".join(crashes.values())


@pytest.mark.parametrize("call, message", [
    (lambda: ik.newton(None, sheet.TARGET, sheet.q0()), "arm must be a planar_arm.Arm"),
    # the sheet's start in degrees where radians are expected: it converged, on another solution
    (lambda: ik.newton(PS05_ARM, sheet.TARGET, (90, 0, 8)),
     r"q0: α1 = 90 is more than a full turn \(2π\): angles are in radians here; for 90° write "
     r"np.radians\(90\), for a whole start in degrees deg\(α1, α2, l2\)"),
    (lambda: ik.solve_batch(PS05_ARM, sheet.TARGET, [sheet.q0(), [0, -6.3, 8]]), "q0s: α2 = -6.3 is more"),
    (lambda: ik.newton(arm.Arm(arm.revolute("a1"), arm.link(5.0), arm.revolute("a2"), arm.link(5.0)), [3, 4],
                       [9, 0]), "q0: a1 = 9 is more than a full turn .* start in degrees arm.from_degrees$"),
    (lambda: convergence.step_sweep(PS05_ARM, sheet.TARGET, (0, 90, 8)), "q0: α2 = 90 is more than a full"),
    (lambda: convergence.basin_map(PS05_ARM, sheet.TARGET, n=10**6), "n must be at most 1000"),
    (lambda: pinv.left([[]]), r"A must have shape \(\.\.\., m, n\) with m, n >= 1"),
    (lambda: arm.link([1.0, 2.0]), "length must be a single number"),
    (lambda: arm.revolute("a", limits=None), "limits of a must be"),
    (lambda: rotations3d.from_roll_pitch_yaw(0.1, [], 0.3), "pitch must be a single number"),
    (lambda: selfcheck.check_newton_step([1, 2, 3], alpha="big"), "alpha must be a number"),
    (lambda: selfcheck.check_newton_step([0, 0, 8], alpha=1e308), "alpha must be at most 10 .*, got 1e"),
    (lambda: selfcheck.check_gradient_step([0, 0, 8], alpha=10.5), "alpha must be at most 10 .*, got 10.5"),
    (lambda: selfcheck.check_jacobian([[0, 0, 0]], {}), "q_deg must be a number"),
    (lambda: symbolic.rot(None), "a must be a number or a sympy expression"),
    (lambda: symbolic.J_minor((1, 1)), r"columns must be one of \(0, 1\), \(0, 2\)"),
    (lambda: symbolic.position({}), "q must be a number"),
    (lambda: symbolic.numeric(1 / sp.Integer(0)), r"real, finite expression; it has zoo \(complex"),
    (lambda: symbolic.numeric(sp.Matrix([sp.I * symbolic.A1])), "finite expression; it has I"),
    (lambda: ik.history_rows(RUN, [999]), f"rows must lie in 0 … {RUN.nit}"),
    (lambda: ik.gradient_step(None, [5.0, -8.0]), "J must be a number or an array of numbers, got None"),
    (lambda: ik.newton_step([1.0, 2.0], [5.0, -8.0]), r"J must have shape \(\.\.\., m, n\)"),
    (lambda: ik.newton_step(None, [5.0, -8.0]), "J must be a number or an array of numbers, got None"),
    (lambda: ik.newton_step(J0, [5.0, -8.0], inverse="lu"), "inverse must be one of 'right', .*, got 'lu'"),
    (lambda: ik.solve(PS05_ARM, sheet.TARGET, sheet.q0(), method=np.zeros(2)), "method must be one of"),
    (lambda: PS05_ARM.factor_labels([sheet.q0()] * 2), r"q must be one joint vector, shape \(3,\)"),
    (lambda: plotting.new_figure([]), "figsize must be"),
    (lambda: plotting.export(plotting.new_figure(), None), "path must be a file name"),
    (lambda: closed_form.position_family(sheet.TARGET, limits=(10, 5)), "limits must be"),
    (lambda: closed_form.position_family(sheet.TARGET, l2=[-8.0, 8.0]), r"l2 must be a length > 0 .*, got \[-8\."),
    (lambda: convergence.family_degrees(sheet.TARGET, l2=0.0), r"l2 must be a length > 0"),   # not a RuntimeWarning
    (lambda: symbolic.K(l1=-1), "l1 must be a length > 0 or a symbol"),
    (lambda: ik.solve_batch(PS05_ARM, sheet.TARGET, np.zeros((0, 3))), "q0s must hold at least one start"),
    (lambda: ik.newton_step(J0, [5.0, -8.0, 1.0]), r"e must have shape \(\.\.\., 2\)"),
    (lambda: ik.error(sheet.TARGET, [1.0]), r"x must have shape \(\.\.\., m\), as target, got \(1,\) and \(2,\)"),
    (lambda: ik.error(5.0, [1.0, 2.0]), r"target must have shape \(\.\.\., m\), a position or a pose, got 5\.0"),
    (lambda: ik.solve(PS05_ARM, sheet.TARGET, sheet.q0(), alpha=True), "alpha must be a number"),
    (lambda: ik.solve(PS05_ARM, sheet.TARGET, sheet.q0(), "gradient", inverse="svdd"),   # (gradient ignored it)
     "inverse must be one of None, 'right', .*, got 'svdd'"),
    (lambda: convergence.basin_map(PS05_ARM, sheet.TARGET, n=2, method="gradient", inverse=[]), "inverse must be"),
    (lambda: ik.solve(PS05_ARM, [5 + 1j, 10], sheet.q0()), "target must be a number"),
    (lambda: ik.solve(PS05_ARM, "5 10", sheet.q0()), "target must be a number"),
    (lambda: ik.respect_limits(PS05_ARM, sheet.TARGET, sheet.q0(), J0, [5.0, -8.0],
                               RUN.dqs[0], alpha=-1.0), "alpha must be a single number > 0"),
    (lambda: RUN.table(decimals=None), "decimals must be an integer >= 0"),
    (lambda: RUN.table(decimals=400), "decimals must be at most 20.*, got 400"),
    (lambda: ik.solve_batch(PS05_ARM, sheet.TARGET, sheet.q0(), max_iter=10**9), "max_iter must be at most 100000"),
    (lambda: pinv.pseudo_inverse(J0, "damped", -1.0), "damping must be a single number > 0"),
    (lambda: MAP.at([90, 0], 0), "a1 must be a single number"),
    (lambda: convergence.convergence_order([1e-2] * 5), "pair.*with different ‖e_k‖"),
    (lambda: PS05_ARM.check([0.0, 0.0, 10.0000001]), r"l2 = 10\.0000001 is outside its limits"),
    (lambda: PS05_ARM.clip([7.0]), r"q must have shape \(\.\.\., 3\), got \(1,\)"),    # not (7, 7, 7) clipped
    (lambda: PS05_ARM.at_limit([1.0, 2.0]), r"q must have shape \(\.\.\., 3\), got \(2,\)"),
    (lambda: ik.respect_limits(PS05_ARM, sheet.TARGET, [[1.0], [2.0], [10.0]], J0, [5.0, -8.0], RUN.dqs[0], 1.0),
     r"q must have shape \(\.\.\., 3\), got \(3, 1\)"),           # (an IndexError from limit_side's (3, 3))
    (lambda: sheet.compare(["K"]), "names entry must be one of 'K_q0'"),
    (lambda: arm.revolute(["a"]), r"name must be a non-empty str, got \['a'\]"),
    # An Element made by hand is checked as the factories check theirs (an Arm took T(-3) with reach -3):
    (lambda: arm.Arm(arm.revolute("a"), arm.Element("link", length=-3)), "length must be > 0, got -3"),
    (lambda: arm.Arm(arm.revolute("a"), arm.Element("link", length="a")), "length must be a number"),
    (lambda: arm.Arm(arm.revolute("a"), arm.Element("joint", "b")), "kind must be one of 'revolute', .*, got 'joint'"),
    (lambda: arm.Arm(arm.Element("revolute"), arm.link(1)), "name must be a non-empty str, got None"),
    (lambda: arm.Arm(arm.revolute("a"), arm.Element("prismatic", "l")), "limits of l must be finite and >= 0"),
    (lambda: transforms.deg("a", 0, 8), "angles_and_lengths must be a number"),
    (lambda: ik.solve(PS05_ARM, [10**400, 0], sheet.q0()), r"target must be a number within float's range"),
    (lambda: PS05_ARM.position([0, 0, 10**400]), r"q must be a number within float's range"),
    (lambda: plotting.subplots(nrows=True), "nrows must be an integer in 1 … 50, got True"),
    (lambda: plotting.subplots(1, 2.0), "ncols must be an integer in 1 … 50, got 2.0"),
    (lambda: numdiff.central_differences(np.sin, [1.0], 1e-17), r"h = 1e-17 is too small for x = \[1.\]"),
    (lambda: numdiff.central_differences(lambda x: None, [1.0]), r"f\(x\) must be a number .*, got None"),  # TypeError
    (lambda: numdiff.central_differences(lambda x: "a", [1.0]), r"f\(x\) must be a number .*, got 'a'"),
    (lambda: plotting.IKFigure(PS05_ARM, ("run",)).set_results([RUN]).show(np.inf), "k must be an integer >= 0"),
    (lambda: plotting.plot_family(sheet.TARGET, [RUN]).show(None), "k must be an integer >= 0, got None"),
    (lambda: plotting.IKFigure(PS05_ARM, ("run",)).set_results([BATCH]), "results must come from a single-start"),
    (lambda: plotting.IKFigure(PS05_ARM, ("run",)).set_results(None), "results must be an IKResult or a sequence"),
    (lambda: plotting.IKFigure(PS05_ARM, ("run",)).set_results([RUN, RUN]), "results must hold at most 1 run"),
    (lambda: plotting.ErrorCurve(plotting.new_figure().add_subplot()).set_result(RUN, 5), "i must be an integer in 0 … 0"),
    (lambda: plotting.IterateArtist(plotting.new_figure().add_subplot(), PS05_ARM).set_result("abc"),
     "result must be an IKResult, got str"),
    (lambda: plotting.IterateArtist(plotting.new_figure().add_subplot(), PS05_ARM).set_result(RUN).update("abc"),
     "k must be an integer >= 0, got 'abc'"),
    (lambda: plotting.ErrorCurve(plotting.new_figure().add_subplot()).set_result(RUN).update(None),
     "k must be an integer >= 0, got None"),
    (lambda: plotting.frame_indices(10**400), "nit must be an integer in 0 … 100000"),
    (lambda: ik.newton_step(J0, [5.0, -8.0], "inv"),                  # (it said pinv's "A is 2×3")
     r"inverse='inv' needs a square Jacobian, but J is 2×3 \(a 2×3 matrix has no inverse J⁻¹\)"),
    (lambda: PS05_ARM.from_degrees([90, "a", 8]), "q_deg must be a number"),     # (it said q)
    (lambda: PS05_ARM.from_degrees([90, 0]), r"q_deg must have shape \(\.\.\., 3\), got \(2,\)"),
    (lambda: ik.respect_limits(PS05_ARM, sheet.TARGET, sheet.q0(), J0, [5.0, -8.0], [0.1, 0.2], 1.0),
     r"dq must have shape \(\.\.\., 3\), got \(2,\)"),       # (numpy's 'operands could not be broadcast')
])
def test_the_message_names_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_huge_values_are_numbers_too():
    """1e300 squared is inf for numpy, but an OverflowError for Python's ** (not for *)."""
    with np.errstate(all="ignore"):
        assert np.array_equal(pinv.damped(PS05_ARM.jacobian(sheet.q0()), damping=1e300), np.zeros((3, 2)))
        assert np.isnan(closed_form.position_family(sheet.TARGET, l1=1e300).q).all()


@pytest.mark.parametrize("method, target, alpha", [("newton", sheet.TARGET, 1e308),
                                                   ("gradient", sheet.TARGET, 1e308),
                                                   ("gradient", [1e308, 1e308], None)])
def test_a_step_that_overflows_ends_the_run_as_diverged(method, target, alpha):
    """Not converging is a result: q + α Δq overflowing to inf is a divergence, and the history
    keeps only finite iterates (a NaN one made every caller that checks q refuse the run)."""
    r = ik.solve(PS05_ARM, target, sheet.q0(), method, alpha)
    assert r.status == "diverged" and np.isfinite(r.qs).all() and np.isfinite(r.q).all()


@pytest.mark.parametrize("method, inverse", [("newton", "right"), ("newton", "svd"), ("gradient", None)])
def test_a_batch_step_that_overflows_is_a_divergence_too(method, inverse):
    """solve_batch's runs as solve's: the gradient's and the SVD's steps checked the NaN J of
    the overflowed q ("J must be finite"), and the right inverse's runs ended with a NaN q."""
    r = ik.solve_batch(PS05_ARM, sheet.TARGET, [sheet.q0()] * 2, method, 1e308, inverse=inverse)
    assert (r.status == "diverged").all() and np.isfinite(r.q).all()
