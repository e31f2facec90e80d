"""How long does a basin-of-attraction map take? Prints figures; nothing here is asserted in the tests.

:func:`planar_arm.convergence.basin_map` solves an n×n grid of starts (α1, α2) over
[−180°, 180°)², l2 = 8, to the sheet's target t = (5, 10) in one batched call, and labels
each start by the branch it reached or how it failed. Timed here for Newton (α = 1) and
gradient descent (α = 0.01), the lab's defaults, as the best of a few runs (the least
disturbed by other work on the machine).

The last line reads ``basin_newton_s=A basin_gradient_s=B``. Run it as
``python bench/basin_map.py [--grid N] [--runs K]``.
"""

import argparse
import time

from planar_arm import convergence, sheet


def best_time(method, n, runs):
    """The fastest of `runs` basin maps (seconds) and the last map."""
    best = float("inf")
    for _ in range(runs):
        start = time.perf_counter()
        m = convergence.basin_map(sheet.ARM, sheet.TARGET, l2=8.0, n=n, method=method)
        best = min(best, time.perf_counter() - start)
    return best, m


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=200, help="grid points per axis (default 200)")
    parser.add_argument("--runs", type=int, default=3, help="runs per method; the best is reported")
    args = parser.parse_args(argv)
    times = {}
    for method in ("newton", "gradient"):
        seconds, m = best_time(method, args.grid, args.runs)
        times[method] = seconds
        counts = ", ".join(f"{v} {k}" for k, v in m.counts.items())
        print(f"{method:8s} α = {m.alpha:g}: {args.grid}×{args.grid} starts in {seconds:.3f} s ({counts})")
    print(f"basin_newton_s={times['newton']:.3f} basin_gradient_s={times['gradient']:.3f}")


if __name__ == "__main__":
    main()
