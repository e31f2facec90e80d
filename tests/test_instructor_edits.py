"""An instructor changes the givens in one place, as the README says: everything follows.

Each test copies the package, edits its givens the way an instructor would (the arm's l1 and
l2's limits in arm.py, the target and the start in sheet.py), and runs a script against the
copy in a fresh interpreter, so that every default bound at import time is the edited one.
"""

import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import planar_arm

EDITS = {
    "arm.py": [("L1 = 10.0", "L1 = 12.0"), ("L2_LIMITS = (5.0, 10.0)", "L2_LIMITS = (4.0, 9.0)")],
    "sheet.py": [("TARGET = (5.0, 10.0)", "TARGET = (6.0, 9.0)"), ("Q0_DEG = (90.0, 0.0, 8.0)",
                                                                   "Q0_DEG = (60.0, 30.0, 7.0)")],
}

CHECKS = """
import numpy as np
import planar_arm
from planar_arm import closed_form, convergence, ik, selfcheck, sheet, symbolic, widgets
assert planar_arm.__file__.startswith(ROOT), planar_arm.__file__        # the edited copy
arm, t, q0 = sheet.ARM, np.array(sheet.TARGET), sheet.q0()

# the closed form and the symbolic derivation describe the edited arm (checked against Arm's FK)
assert closed_form.L1 == 12.0 and closed_form.L2_LIMITS == (4.0, 9.0) and symbolic.L1 == 12
fam = closed_form.position_family(t)
assert fam.l2.min() == 4.0 and fam.l2.max() == 9.0
for branch in fam.q:
    np.testing.assert_allclose(arm.position(branch), np.tile(t, (len(fam.l2), 1)), atol=1e-9)
np.testing.assert_allclose(symbolic.position(q0), arm.position(q0), atol=1e-12)
np.testing.assert_allclose(symbolic.gradient(q0), -arm.jacobian(q0).T @ (t - arm.position(q0)), atol=1e-9)

# the self-checks judge against the edited arm and say its numbers
assert selfcheck.check_position(arm.position(q0)).ok and selfcheck.check_jacobian(arm.jacobian(q0)).ok
pose = selfcheck.check_pose_jacobian(arm.jacobian(q0, pose=True))
assert pose.ok and "det = 12·cos α2" in pose.message, pose.message
assert "12·cos α1" in selfcheck.check_position([0, 0]).message
# ... in their hints too (Δl2 was the sheet's −8); the worked solution's printed slips are no longer theirs
J, e = arm.jacobian(q0), t - arm.position(q0)
dq = ik.newton_step(J, e)
flipped = selfcheck.check_newton_step(arm.to_degrees(q0 + 0.1 * dq * [1, 1, -1]))
assert flipped.slips == ("step_sign",) and f"= {dq[2]:.6g}, so l2" in flipped.message, flipped.message
assert "−8" not in flipped.message and "below the tip" not in flipped.message, flipped.message
assert not sheet.as_printed()
assert "sheet" not in selfcheck.check_pinv(sheet.PRINTED["J_pinv_right"].value).slips

# the sheet's own numbers no longer hold, and the comparison says so (its integers exactly)
rows = {r["name"]: r for r in sheet.compare()}
assert not rows["e_q0"]["agrees"] and not rows["K_q0"]["agrees"]

# the explorers start from the edited givens; the lab's family and branches are the edited arm's
w = widgets.ik_explorer()
assert (w.sliders["x"].value, w.sliders["y"].value, w.sliders["l2"].value) == (6.0, 9.0, 7.0)
assert w.result.success and np.allclose(arm.position(w.result.q), t, atol=1e-5)
family = widgets.family_explorer(alpha_newton=1.0)
for r in family.results:
    assert r.success and convergence.branch_of(r.q, t) in (0, 1), (r.message, r.q)
assert "lands on the branch" in family.status.value
basins = widgets.basin_explorer(n=12)
assert basins.map.l2 == 7.0 and basins.sliders["l2"].min == 4.0 and basins.sliders["l2"].max == 9.0

# the command line solves from the edited start to the edited target
import contextlib, io, json
from planar_arm.__main__ import main
out = io.StringIO()
with contextlib.redirect_stdout(out):
    assert main(["ik", "--json"]) == 0
run = json.loads(out.getvalue())
assert run["target"] == [6.0, 9.0] and run["trace"][0]["q"] == [60.0, 30.0, 7.0], run["trace"][0]
print("ok")
"""


def test_an_edited_arm_target_and_start_reach_every_module(tmp_path):
    root = tmp_path / "course"
    shutil.copytree(Path(planar_arm.__file__).parent, root / "planar_arm",
                    ignore=shutil.ignore_patterns("__pycache__"))
    for name, edits in EDITS.items():
        path = root / "planar_arm" / name
        text = path.read_text()
        for old, new in edits:
            assert len(re.findall(re.escape(old), text)) == 1, (name, old)      # the one place
            text = text.replace(old, new)
        path.write_text(text)
    script = f"ROOT = {str(root)!r}\n" + textwrap.dedent(CHECKS)
    run = subprocess.run([sys.executable, "-c", script], cwd=root, capture_output=True, text=True,
                         env={"PYTHONPATH": str(root), "MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"},
                         timeout=300)
    assert run.returncode == 0 and run.stdout.strip().endswith("ok"), run.stderr[-3000:]
