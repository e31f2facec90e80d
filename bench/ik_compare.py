"""Does a change to the IK keep its behaviour? Dump what one tree's planar_arm does, then diff two dumps.

    PYTHONPATH=/path/to/main .venv/bin/python bench/ik_compare.py dump main.json
    .venv/bin/python bench/ik_compare.py dump mine.json
    .venv/bin/python bench/ik_compare.py diff main.json mine.json

A dump holds the command line's ``ik --json`` output for the sheet's kind of cases (both methods,
α default/0.1/0.5/1, limits clip/ignore, six targets with and without --theta, and the three
inverses), 300 seeded random single solves (status, iterations, message, q, and for short runs
every iterate and step), and ``solve_batch`` over a 41×41×3 grid of starts for 12 option sets,
4 targets and both limit policies. The diff counts what is identical and says by how much the rest
differs. Nothing here is asserted in the tests.
"""

import contextlib
import io
import itertools
import json
import sys

import numpy as np

TARGETS = [("5", "10"), ("3", "10"), ("-5", "12"), ("25", "3"), ("0", "5"), ("14", "-6")]


def cli_cases():
    for method, alpha, limits, target, theta in itertools.product(
            ["newton", "gradient"], [None, "0.1", "0.5", "1"], ["clip", "ignore"], TARGETS, [None, "30"]):
        yield (["ik", "--json", "--method", method, "--limits", limits, "--target", *target]
               + (["--alpha", alpha] if alpha else []) + (["--theta", theta] if theta else []))
    for inverse, target in itertools.product(["right", "svd", "damped"], TARGETS[:4]):
        yield ["ik", "--json", "--inverse", inverse, "--target", *target, "--alpha", "0.5"]


def dump(path):
    import planar_arm
    from planar_arm import PS05_ARM as ARM
    from planar_arm import ik
    from planar_arm.__main__ import main as cli

    out = {"file": planar_arm.__file__, "cli": {}, "solve": [], "batch": []}
    for argv in cli_cases():
        text = io.StringIO()
        with contextlib.redirect_stdout(text):
            cli(argv)
        out["cli"][" ".join(argv)] = text.getvalue()
    rng = np.random.default_rng(42)
    n = 300
    q0s = np.column_stack([rng.uniform(-np.pi, np.pi, (n, 2)), rng.uniform(5, 10, n)])
    targets, thetas = rng.uniform(-19, 19, (n, 2)), rng.uniform(-np.pi, np.pi, n)
    methods = [("newton", 0.1), ("newton", 0.5), ("newton", 1.0), ("gradient", 0.01)]
    for i in range(n):
        method, alpha = methods[i % 4]
        t = targets[i] if i % 7 else np.append(targets[i], thetas[i])
        alpha = 0.005 if method == "gradient" and t.size == 3 else alpha
        r = ik.solve(ARM, t, q0s[i], method, alpha, limits="clip" if i % 5 else "ignore")
        short = r.nit < 60
        out["solve"].append({"status": r.status, "nit": int(r.nit), "message": r.message,
                             "q": r.q.tolist(), "qs": r.qs.tolist() if short else None,
                             "dqs": np.nan_to_num(r.dqs, nan=9e99).tolist() if short else None})
    angles = np.linspace(-np.pi, np.pi, 41, endpoint=False)
    grid = np.array(list(itertools.product(angles, angles, (5.0, 8.0, 10.0))))
    options = [{"method": m, "alpha": a} for m, a in methods] + [
        {"method": "newton", "alpha": 1.0, "inverse": "svd"},
        {"method": "newton", "alpha": 0.5, "inverse": "damped"}]
    batch_targets = [[5.0, 10.0], [-5.0, 12.0], [25.0, 3.0], [5.0, 10.0, 0.5]]
    for o, t, limits in itertools.product(options, batch_targets, ["clip", "ignore"]):
        o = dict(o, alpha=0.005 if o["method"] == "gradient" and len(t) == 3 else o["alpha"])
        b = ik.solve_batch(ARM, t, grid, limits=limits, **o)
        out["batch"].append({"case": f"{o} t={t} {limits}", "status": b.status.tolist(),
                             "nit": b.nit.tolist(), "q": b.q.tolist()})
    with open(path, "w") as f:
        json.dump(out, f)
    print(f"dumped {planar_arm.__file__} to {path}")


def diff(path_a, path_b):
    a, b = (json.load(open(p)) for p in (path_a, path_b))
    print(f"{a['file']} vs {b['file']}")
    same = [k for k in a["cli"] if a["cli"][k] == b["cli"][k]]
    print(f"CLI JSON identical: {len(same)}/{len(a['cli'])}")
    for k in a["cli"]:
        if a["cli"][k] != b["cli"][k]:
            print("  differs:", k)
    identical, worst = 0, 0.0
    for i, (x, y) in enumerate(zip(a["solve"], b["solve"])):
        histories = x["nit"] == y["nit"] and x["qs"] is not None and y["qs"] is not None  # of one length
        d = max(np.max(np.abs(np.subtract(x[f], y[f]))) for f in ("q", "qs", "dqs")[:3 if histories else 1])
        if all(x[k] == y[k] for k in ("status", "nit", "message")) and d <= 1e-12:
            identical, worst = identical + 1, max(worst, d)
        else:
            print(f"  solve {i} differs: {x['status']}/{x['nit']} vs {y['status']}/{y['nit']}, |Δq| {d:.2g}")
    print(f"solves with the same status, iterations, message and q, qs, dqs within 1e-12: "
          f"{identical}/{len(a['solve'])} (largest difference {worst:.2g})")
    starts = agree = exact = 0
    worst = 0.0
    for x, y in zip(a["batch"], b["batch"]):
        qa, qb = np.array(x["q"]), np.array(y["q"])
        same_run = ((np.array(x["status"]) == np.array(y["status"]))
                    & (np.array(x["nit"]) == np.array(y["nit"])))
        equal = np.all((qa == qb) | (np.isnan(qa) & np.isnan(qb)), axis=-1)
        starts, agree = starts + same_run.size, agree + same_run.sum()
        exact += (same_run & equal).sum()
        worst = max(worst, float(np.nanmax(np.where(same_run[:, None], np.abs(qa - qb), 0.0))))
        if not same_run.all():
            print(f"  batch {x['case']}: {int((~same_run).sum())} starts end differently")
    print(f"batch starts with the same status and iterations: {agree}/{starts}, of which q bit-identical "
          f"{exact}; largest |Δq| among them {worst:.2g}")


if __name__ == "__main__":
    {"dump": dump, "diff": diff}[sys.argv[1]](*sys.argv[2:])
