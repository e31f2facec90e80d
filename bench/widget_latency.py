"""Latency of a slider event in the IK explorer: updated in place vs. re-created per event.

Each event moves the target's x slider of ``widgets.ik_explorer()`` (the sheet's Newton
run, α = 0.1) to a new value. In place, the event re-solves (``ik.solve``), updates the
persistent figure's artists and draws it on Agg (``fig.canvas.draw()``, what ipympl does
for ``draw_idle``; the view is switched from PNG-into-an-Image to draw-only so both
sides do the same work). The naive pattern, as ``interact`` does it, creates a new figure
with the same content, solves, lays it out, draws it and closes it. The two alternate
event by event so that machine load hits both alike.

Prints a breakdown, then as the last line::

    update_ms_median=X naive_ms_median=Y speedup=Z

Run: ``.venv/bin/python bench/widget_latency.py [events]`` (default 60).
"""
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from planar_arm import PS05_ARM, ik, plotting, widgets  # noqa: E402


def timed(fn):
    wall, cpu = time.perf_counter(), time.thread_time()
    fn()
    return 1e3 * (time.perf_counter() - wall), 1e3 * (time.thread_time() - cpu)


def naive(w, x):
    """What `interact` does per event: a new figure with the same content, solved and drawn."""
    fig = plt.figure(figsize=w.figure.get_size_inches())
    f = plotting.IKFigure(PS05_ARM, ("",), fig=fig)
    r = ik.solve(PS05_ARM, (x, w.sliders["y"].value), w.controls.q(PS05_ARM), "newton", w.sliders["alpha"].value,
                 max_iter=w.sliders["max_iter"].value)
    f.set_results([r]).show(r.nit)                 # as the explorer shows a new run: at its end
    fig.set_layout_engine("constrained")
    fig.canvas.draw()
    plt.close(fig)


def sweep(w, xs):
    """Move the x slider through `xs`; (wall, cpu) ms per event, in place and naive, alternating."""
    update, naive_ms = [], []
    for x in xs:
        update.append(timed(lambda: setattr(w.sliders["x"], "value", float(x))))
        naive_ms.append(timed(lambda: naive(w, float(x))))
    return np.array(update), np.array(naive_ms)


def main(events=60):
    w = widgets.ik_explorer()
    w.view.mode = "agg"
    xs = np.round(np.linspace(2.0, 8.0, events), 1)
    xs[np.isclose(xs, w.sliders["x"].value)] += 0.05  # every event must change the value
    naive(w, xs[0])  # warm-up (fonts, caches)
    update, naive_ms = sweep(w, xs)
    nit = w.result.nit

    fig, q0, med = w.figure, w.controls.q(PS05_ARM), np.median
    solve = [timed(lambda: ik.solve(PS05_ARM, (x, 10), q0, "newton", 0.1))[1] for x in xs[::3]]
    draw = [timed(fig.canvas.draw)[1] for _ in range(30)]
    scrub = [timed(lambda: setattr(w.sliders["k"], "value", k))[1] for k in range(0, 150, 3)]
    plain = plotting.IKFigure(PS05_ARM, ("",))
    plain.set_results([w.result]).show(w.result.nit)
    plotting.freeze_layout(plain.figure)
    draw_plain = [timed(plain.figure.canvas.draw)[1] for _ in range(15)]
    w.sliders["alpha"].value = 1.0
    short, short_naive = sweep(w, xs[::3] + 0.01)

    print(f"events: {events} target-x moves on ik_explorer() (Newton, α = 0.1, {nit} iterations a solve)")
    print(f"cpu ms medians: solve {med(solve):.1f} | Agg draw {med(draw):.1f} (without the static "
          f"background {med(draw_plain):.1f}) | iteration-slider event {med(scrub):.1f}")
    print(f"cpu ms medians: update {med(update[:, 1]):.1f}, naive {med(naive_ms[:, 1]):.1f}")
    print(f"with α = 1 ({w.result.nit} iterations a solve): update_ms_median={med(short[:, 0]):.1f} "
          f"naive_ms_median={med(short_naive[:, 0]):.1f} (cpu {med(short[:, 1]):.1f} / {med(short_naive[:, 1]):.1f})")
    x, y = med(update[:, 0]), med(naive_ms[:, 0])
    print(f"update_ms_median={x:.1f} naive_ms_median={y:.1f} speedup={y / x:.1f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 60)
