"""How fast is the package's IK? Prints figures; nothing here is asserted in the tests.

1. One Newton solve from the sheet's start q0 = (90°, 0°, 8) to t = (5, 10): the median
   over many repeats, in µs.
2. The batched solve (:func:`planar_arm.ik.solve_batch`) of a 200×200 grid of starts,
   α1 and α2 over [−180°, 180°) and l2 = 8, to the same target: seconds, and how many converged.
3. Where ``roboticstoolbox-python`` is importable (the bench-only extra, ``pip install .[bench]``),
   the same grid looped through its C++ Levenberg–Marquardt solver ``ik_LM``, one search per
   start, and the ratio of the two times.

The last line reads ``single_us=A batch_grid_s=B rtb_loop_s=C speedup=D``, with C and D
``nan`` without the extra. Times are this process's CPU time (both solvers run on one core),
so the figures stay comparable on a machine shared with other work; grid times are the best
of a few runs. Run it as ``python bench/ik_speed.py [--grid N] [--repeats R] [--runs K]``.
"""

import argparse
import statistics
import time

import numpy as np

from planar_arm import ik, sheet

ARM = sheet.ARM
TOL = 1e-6       # ‖e‖ < TOL, the package's default


def _seconds(function, repeats, statistic=statistics.median):
    """CPU time of `function()` over `repeats` calls (their median, or another `statistic`), and its result."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        result = function()
        times.append(time.process_time() - start)
    return statistic(times), result


def grid_starts(n):
    """The n×n grid of starts: α1, α2 over [−180°, 180°), l2 = 8; shape (n, n, 3), radians."""
    angles = np.linspace(-180, 180, n, endpoint=False)
    a1, a2 = np.meshgrid(angles, angles, indexing="ij")
    return ARM.from_degrees(np.stack([a1, a2, np.full_like(a1, 8.0)], axis=-1))


def rtb_arm():
    """The sheet's arm as a Robotics Toolbox ETS, checked against our FK; None without the extra."""
    try:
        import roboticstoolbox as rtb
    except ImportError:
        return None
    ets = rtb.ET.Rz() * rtb.ET.tx(10) * rtb.ET.Rz() * rtb.ET.tx(qlim=[5, 10])
    q = ARM.from_degrees([[90, 0, 8], [30, 60, 7], [-120, 45, 10], [179, -179, 5]])
    theirs = np.array([ets.fkine(qi).A[:2, 3] for qi in q])
    if not np.allclose(theirs, ARM.position(q), atol=1e-12):
        raise SystemExit(f"the ETS's FK disagrees with ours:\n{theirs}\nvs\n{ARM.position(q)}")
    return ets


def rtb_loop(ets, starts, target):
    """ik_LM from every start in turn (one search each, position only); the successes' count."""
    Tep = np.eye(4)
    Tep[:2, 3] = target
    mask = np.array([1.0, 1, 0, 0, 0, 0])
    # ik_LM's tol bounds E = ½ eᵀ W e, so ‖e‖ < TOL is E < ½ TOL².
    solutions = [ets.ik_LM(Tep, q0=q0, ilimit=500, slimit=1, tol=0.5 * TOL**2, mask=mask, joint_limits=True)
                 for q0 in starts]
    q = np.array([s.q for s in solutions])
    success = np.array([bool(s.success) for s in solutions])
    return q, success


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=200, help="grid side (default 200: 40,000 starts)")
    parser.add_argument("--repeats", type=int, default=500, help="repeats of the single solve (default 500)")
    parser.add_argument("--runs", type=int, default=3, help="runs of each grid solve, the best counts (default 3)")
    args = parser.parse_args(argv)

    target = np.array(sheet.TARGET)
    q0 = sheet.q0()
    ik.newton(ARM, target, q0)                                    # warm up
    single, r = _seconds(lambda: ik.newton(ARM, target, q0), args.repeats)
    print(f"single Newton solve from the sheet's start: {single * 1e6:.0f} µs (median of {args.repeats}), "
          f"{r.status} in {r.nit} iterations")

    starts = grid_starts(args.grid)
    batch, b = _seconds(lambda: ik.solve_batch(ARM, target, starts), args.runs, min)
    print(f"batched Newton, {args.grid}×{args.grid} = {starts[..., 0].size} starts: {batch:.3f} s "
          f"(best of {args.runs}); {b.message}")

    ets = rtb_arm()
    loop = speedup = float("nan")
    if ets is None:
        print("roboticstoolbox-python is not installed (pip install .[bench]): no ik_LM comparison")
    else:
        loop, (q, success) = _seconds(lambda: rtb_loop(ets, starts.reshape(-1, ARM.n), target), args.runs, min)
        speedup = loop / batch
        hit = np.linalg.norm(ARM.position(q[success], check_limits=False) - target, axis=-1)
        print(f"roboticstoolbox ik_LM looped over the same starts: {loop:.3f} s (best of {args.runs}); "
              f"{success.sum()} converged "
              f"(their ‖e‖ at most {hit.max() if hit.size else np.nan:.1e} by our FK); "
              f"{np.sum(success & b.success.ravel())} starts converged in both")
        print(f"speedup of the batch over the loop: {speedup:.1f}×")
    print(f"single_us={single * 1e6:.1f} batch_grid_s={batch:.4f} rtb_loop_s={loop:.4f} speedup={speedup:.2f}")


if __name__ == "__main__":
    main()
