r"""The command line: ``python -m planar_arm`` (installed as ``planar-arm``).

Angles are degrees on the command line and in the output, as on the sheet; lengths are
the sheet's units. A readable table by default, JSON with ``--json``::

    planar-arm fk A1 A2 L2                    K(q) = (x, y) and θ = α1 + α2
    planar-arm jacobian A1 A2 L2 [--pose]     J (2×3), or the pose Jacobian (3×3)
    planar-arm pinv A1 A2 L2 [--method right|left|svd|damped] [--damping λ] [--pose]
    planar-arm ik [--method newton|gradient] [--target X Y] [--theta DEG] [--start A1 A2 L2]
                  [--alpha A] [--tol T] [--max-iter N] [--limits clip|ignore]
                  [--inverse right|svd|damped|inv] [--damping λ]
    planar-arm sheet                          the sheet's printed numbers beside the computed ones

The JSON of ``ik`` holds the whole run: ``trace[0]`` is the start, ``trace[k]`` the k-th
iterate, and its ``dq`` the step Δq computed there, before α and in radians and lengths as
on the sheet (null where none was computed, i.e. the last entry).

Exit status: 0 done (for ``ik``: converged); 1 ``ik`` stopped without converging (its
output is still printed); 2 invalid input, with one line on stderr naming the problem.

Examples
--------
>>> main(["fk", "90", "0", "8"])
q = (α1, α2, l2) = (90°, 0°, 8)
K(q) = (x, y) = (0, 18)
θ = α1 + α2 = 90°
0
"""

import argparse
import inspect
import json
import os
import sys
import textwrap

import numpy as np

from . import __version__, ik, pinv, sheet
from ._validate import as_finite

__all__ = ["main"]

ARM = sheet.ARM
_FORMULA = {"right": "Jᵀ(JJᵀ)⁻¹", "left": "(JᵀJ)⁻¹Jᵀ", "svd": "V W⁺ Uᵀ", "damped": "Jᵀ(JJᵀ + λ²I)⁻¹",
            "inv": "J⁻¹"}
_HEAD = 10, 3   # long traces show their first 10 and last 3 iterates


def _default(function, name):
    """The package's default for a parameter, so the CLI never restates it."""
    return inspect.signature(function).parameters[name].default


# ---- units and numbers ---------------------------------------------------------------------
def _radians(q_deg, name):
    """A joint vector from the command line (angles in degrees), validated, in radians."""
    return ARM.from_degrees(as_finite(q_deg, name))


def _plain(x):
    """`x` made JSON-ready: nested lists of floats rounded to 12 decimals (so cos 90° is 0, not
    6e-17), -0.0 as 0.0, non-finite values as None."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if x is None or isinstance(x, (str, bool, np.bool_, int, np.integer)):
        return x.item() if isinstance(x, np.generic) else x
    a = np.asarray(x, float)
    with np.errstate(over="ignore"):        # rounding a number over about 1e296 overflows; it needs none
        rounded = np.round(a, 12)
    a = np.where(np.isfinite(rounded), rounded, a) + 0.0
    return np.where(np.isfinite(a), a, None).tolist()


def _dumps(data):
    """JSON with one field a line; each entry of a list of records (the trace) on a line of its own."""
    def one(v):
        return json.dumps(v, ensure_ascii=False, allow_nan=False)

    def value(v):
        if isinstance(v, list) and v and all(isinstance(e, dict) for e in v):
            return "[\n" + ",\n".join("    " + one(e) for e in v) + "\n  ]"
        return one(v)
    return "{\n" + ",\n".join(f"  {one(k)}: {value(v)}" for k, v in _plain(data).items()) + "\n}"


def _num(v, decimals=6):
    """`v` with at most `decimals` decimals, trailing zeros dropped (-0 shown as 0); from 1e15 on,
    where a float holds no decimals, in scientific notation (``1e+300``, not 301 digits)."""
    if not np.isfinite(v) or abs(v) >= 1e15:
        return f"{v:g}"
    s = f"{v:.{decimals}f}"
    s = s.rstrip("0").rstrip(".") if "." in s else s
    return "0" if s == "-0" else s


def _q_text(q_deg):
    """`(90°, 0°, 8)`: a joint vector in the sheet's notation."""
    return "(" + ", ".join(_num(v, 3) + ("°" if r else "") for v, r in zip(q_deg, ARM.revolute_mask)) + ")"


def _labels(unit=False):
    return [j.label + (" [°]" if unit and j.kind == "revolute" else "") for j in ARM.joints]


def _grid(rows, indent="  ", left=False):
    """Rows of cells in columns, right-aligned (left-aligned with `left`)."""
    widths = [max(len(r[i]) for r in rows if len(r) > i) for i in range(max(map(len, rows)))]
    return "\n".join(indent + "  ".join(c.ljust(w) if left else c.rjust(w)
                                        for c, w in zip(r, widths)).rstrip() for r in rows)


def _matrix(M, rows=None, cols=None):
    """A matrix, with row and column labels if given."""
    cells = [[_num(v) for v in row] for row in M]
    if rows is None:
        return _grid(cells)
    return _grid([[""] + list(cols)] + [[r] + c for r, c in zip(rows, cells)])


def _inline(M, decimals):
    """A matrix on one line, rows separated by ';': ``[-18 -8 0; 0 0 1]``."""
    M = np.atleast_2d(M)
    return "[" + "; ".join(" ".join(_num(v, decimals) for v in row) for row in M) + "]"


# ---- the commands: each builds its JSON (with arrays) and shows it as a table -------------------
def _fk(args):
    x, y, theta = ARM.pose(_radians(args.q, "q"))
    return {"q": args.q, "position": [x, y], "theta": np.degrees(theta)}


def _show_fk(d):
    return (f"q = ({', '.join(_labels())}) = {_q_text(d['q'])}\n"
            f"K(q) = (x, y) = ({_num(d['position'][0])}, {_num(d['position'][1])})\n"
            f"θ = {' + '.join(j.label for j in ARM.joints if j.kind == 'revolute')} = {_num(d['theta'])}°")


def _jacobian(args):
    return {"q": args.q, "J": ARM.jacobian(_radians(args.q, "q"), pose=args.pose)}


def _rows(J):
    return ["x", "y", "θ"][: len(J)]


def _show_jacobian(d):
    cols = [f"∂/∂{label}" for label in _labels()]
    return (f"J(q) at q = {_q_text(d['q'])} (angle columns per radian):\n"
            + _matrix(d["J"], _rows(d["J"]), cols))


def _pinv(args):
    if args.damping is not None and args.method != "damped":
        raise ValueError(f"--damping applies only to --method damped, got --method {args.method}")
    d = {**_jacobian(args), "method": args.method}
    J = d["J"]
    s = pinv.svd(J)
    if args.method == "svd":
        d.update(J_pinv=s.pinv, U=s.U, S=s.S, W=s.W, Vt=s.Vt)
    elif args.method == "damped":
        lam = _default(pinv.damped, "damping") if args.damping is None else args.damping
        d.update(J_pinv=pinv.damped(J, lam), damping=lam)
    else:
        d.update(J_pinv=getattr(pinv, args.method)(J))
    return {**d, "singular_values": s.S}


def _show_pinv(d):
    how = _FORMULA[d["method"]] + (f", λ = {_num(d['damping'])}" if "damping" in d else "")
    text = [_show_jacobian(d), f"J⁺ by {d['method']}: {how}", _matrix(d["J_pinv"], _labels(), _rows(d["J"])),
            "singular values: " + ", ".join(_num(v) for v in d["singular_values"])]
    if "U" in d:
        text += [f"{name} =\n{_matrix(d[key])}" for name, key in (("U", "U"), ("W", "W"), ("Vᵀ", "Vt"))]
    return "\n".join(text)


def _ik(args):
    if args.inverse is not None and args.method != "newton":
        raise ValueError(f"--inverse applies only to --method newton, got --method {args.method}")
    if args.damping is not None and args.inverse != "damped":
        raise ValueError("--damping applies only to --inverse damped, got "
                         + (f"--inverse {args.inverse}" if args.inverse else "no --inverse"))
    target = list(args.target)
    if args.theta is not None:
        target.append(np.radians(as_finite(args.theta, "theta")))
    options = {"alpha": args.alpha, "tol": args.tol, "max_iter": args.max_iter,
               "inverse": args.inverse, "damping": args.damping}
    start = ARM.check(_radians(args.start, "start"), check_limits=args.limits == "clip", name="start")
    turns = [f"{j.label} = {v:g}°" for j, v in zip(ARM.joints, args.start)
             if j.kind == "revolute" and abs(v) > 360]
    if turns:                           # (ik.solve refuses them, as degrees written for radians)
        raise ValueError(f"start: {turns[0]} is more than a full turn: give each angle within ±360°")
    if args.theta is not None and abs(args.theta) > 360:    # (ik.solve's hint for it speaks of radians)
        raise ValueError(f"theta: {args.theta:g}° is more than a full turn: give θ within ±360°")
    r = ik.solve(ARM, target, start, method=args.method, limits=args.limits,
                 **{k: v for k, v in options.items() if v is not None})
    qs, poses = ARM.to_degrees(r.qs), ARM.pose(r.qs, check_limits=False)
    thetas = np.degrees(poses[:, 2])
    trace = [{"k": k, "q": qs[k], "position": poses[k, :2], "theta": thetas[k], "error": r.errors[k],
              "dq": None if np.isnan(r.dqs[k]).any() else r.dqs[k]} for k in range(r.nit + 1)]
    return {"result": r, "method": r.method, "success": r.success, "status": r.status, "message": r.message,
            "iterations": r.nit, "q": qs[-1], "position": poses[-1, :2], "theta": thetas[-1],
            "error": r.error, "target": args.target, "target_theta": args.theta,
            "alpha": r.alpha, "tol": r.tol, "inverse": r.inverse, "limits": r.limits, "trace": trace}


def _show_ik(d):
    r = d["result"]
    name = ik.METHOD_NAMES[r.method]
    how = f" with J⁺ = {_FORMULA[r.inverse]} ({r.inverse})" if r.inverse else " (Δq = Jᵀe)"
    head = ["k", *_labels(unit=True), "x", "y", *(["θ [°]"] if r.pose else []), "‖e‖"]

    def cells(row):
        q = [_num(v, 3 if revolute else 4) for v, revolute in zip(row.q, ARM.revolute_mask)]
        x = [_num(v, 4) for v in row.x[:2]] + ([_num(row.x[2], 3)] if r.pose else [])
        return [str(row.k), *q, *x, f"{row.error:.3g}"]

    shown = [cells(row) for row in ik.history_rows(r)]
    first, last = _HEAD
    if len(shown) > first + last + 1:
        shown = shown[:first] + [["⋮"]] + shown[-last:]
    target = ", ".join([*map(_num, d["target"]), *([f"{_num(d['target_theta'])}°"] if r.pose else [])])
    return "\n".join([
        f"{name}{how}, α = {_num(r.alpha)}, tol = {r.tol:g}, limits: {r.limits}",
        f"from q0 = {_q_text(d['trace'][0]['q'])} to t = ({target})",
        _grid([head] + shown),
        r.message])


def _sheet(args):
    return {"numbers": sheet.compare(), "formula_slips": sheet.FORMULA_SLIPS}


def _show_sheet(d):
    rows, notes = [["", "quantity", "the sheet prints", "computed", ""]], []
    for r in d["numbers"]:
        decimals = sheet.PRINTED[r["name"]].decimals
        if r["slip"]:
            notes.append(textwrap.fill(f"[{len(notes) + 1}] {r['name']}, {r['what']}: {r['slip']}", 100,
                                       initial_indent=" ", subsequent_indent="     "))
        rows.append(["✓" if r["agrees"] else "✗", r["name"], _inline(r["printed"], decimals),
                     _inline(r["computed"], decimals + 1), f"slip [{len(notes)}]" if r["slip"] else ""])
    return "\n".join(["PS05: the sheet's printed numbers beside the computed ones (angles in degrees; "
                      "✓ agrees within 1.5 units of the sheet's last digit)",
                      "(U and Vᵀ are compared up to the signs of their singular-vector pairs, "
                      "which an SVD leaves open)",
                      _grid(rows, indent=" ", left=True), "",
                      "Slips in the printed numbers (the computed value is the right one):", *notes, "",
                      "Slips in the formulas:",
                      *(textwrap.fill(f"- {k}: {v}", 100, initial_indent=" ", subsequent_indent="   ")
                        for k, v in d["formula_slips"].items())])


# ---- argparse --------------------------------------------------------------------------------
class _Parser(argparse.ArgumentParser):
    """Usage errors as one line on stderr, exit status 2."""

    def error(self, message):
        self.exit(2, f"error: {message} (see {self.prog} --help)\n")


def _parser():
    prog = "python -m planar_arm" if os.path.basename(sys.argv[0]) == "__main__.py" else "planar-arm"
    parser = _Parser(prog=prog, description="Kinematics and numerical IK for the planar arm of sheet PS05 "
                     f"({ARM!r}). Angles in degrees.",
                     epilog="Exit status: 0 done (ik: converged), 1 ik did not converge, 2 invalid input.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name, build, show, help, joints=False, pose=False):
        """A subcommand; `joints`: it takes q as one positional argument per joint, each appended
        to ``args.q``; `pose`: --pose."""
        p = commands.add_parser(name, help=help, description=help)
        p.set_defaults(build=build, show=show)
        p.add_argument("--json", action="store_true", help="print JSON instead of a table")
        if joints:
            for j in ARM.joints:
                p.add_argument("q", action="append", type=float, metavar=j.name.upper(),
                               help=f"{j.label} in {'degrees' if j.kind == 'revolute' else 'length units'}")
        if pose:
            p.add_argument("--pose", action="store_true", help="the 3×3 Jacobian of the pose (x, y, θ)")
        return p

    command("fk", _fk, _show_fk, "forward kinematics: K(q) = (x, y) and θ", joints=True)
    command("jacobian", _jacobian, _show_jacobian, "the Jacobian J = ∂K/∂q at q", joints=True, pose=True)
    p = command("pinv", _pinv, _show_pinv, "a pseudo-inverse J⁺ of the Jacobian at q", joints=True, pose=True)
    methods = ("right", "left", "svd", "damped")
    p.add_argument("--method", choices=methods, default="right",
                   help="; ".join(f"{m}: {_FORMULA[m]}" for m in methods) + " (default: right)")
    p.add_argument("--damping", type=float, metavar="LAMBDA",
                   help=f"λ for --method damped (default {_default(pinv.damped, 'damping'):g})")

    _ik_options(command("ik", _ik, _show_ik,
                        "numerical IK by Newton's method or gradient descent, with the trace"))
    command("sheet", _sheet, _show_sheet,
            "the sheet's printed numbers beside the computed ones, slips marked")
    return parser


def _ik_options(p):
    """The ik command's options; every default is the package's."""
    p.add_argument("--method", choices=ik.METHODS, default="newton", help="default: newton")
    p.add_argument("--target", nargs=2, type=float, metavar=("X", "Y"), default=list(sheet.TARGET),
                   help="the target position (default: the sheet's %(default)s)")
    p.add_argument("--theta", type=float, metavar="DEG", help="also the orientation θ: a full-pose target")
    p.add_argument("--start", nargs=3, type=float, metavar=("A1", "A2", "L2"), default=list(sheet.Q0_DEG),
                   help="q0 (default: the sheet's %(default)s)")
    p.add_argument("--alpha", type=float, metavar="A",
                   help=f"step size (default {_default(ik.newton, 'alpha'):g} for Newton, "
                        f"{_default(ik.gradient_descent, 'alpha'):g} for gradient descent)")
    p.add_argument("--tol", type=float, metavar="T",
                   help=f"stop when ‖e‖ < T (default {_default(ik.solve, 'tol'):g})")
    p.add_argument("--max-iter", type=int, metavar="N",
                   help=f"at most N steps (default {_default(ik.newton, 'max_iter')})")
    p.add_argument("--limits", choices=ik.LIMITS, default="clip",
                   help="clip: keep l2 within its limits (default); ignore: plain Newton")
    p.add_argument("--inverse", choices=ik.INVERSES,
                   help="Newton's inverse (default: right for a position, inv for a pose)")
    p.add_argument("--damping", type=float, metavar="LAMBDA",
                   help=f"λ for --inverse damped (default {_default(ik.solve, 'damping'):g})")


def _emit(text, stream):
    """Write a line; a closed pipe (``| head``) is not an error."""
    try:
        stream.write(text + "\n")
        stream.flush()
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), stream.fileno())


def main(argv=None):
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 done (``ik``: converged), 1 ``ik`` stopped without converging,
        2 invalid input (one line on stderr).
    """
    try:
        args = _parser().parse_args(argv)
    except SystemExit as stop:      # --help, --version, usage errors
        return stop.code or 0
    try:
        data = args.build(args)
    except np.linalg.LinAlgError:
        raise
    except ValueError as problem:
        _emit("error: " + " ".join(str(problem).splitlines()), sys.stderr)
        return 2
    json_data = {k: v for k, v in data.items() if k != "result"}   # all but the IKResult behind ik's table
    _emit(_dumps(json_data) if args.json else args.show(data), sys.stdout)
    return 0 if data.get("success", True) else 1


if __name__ == "__main__":
    sys.exit(main())
