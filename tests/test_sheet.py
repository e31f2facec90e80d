"""Every number the sheet prints, reproduced; the slips tested at their correct values."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from planar_arm import sheet

EXPECTED_SLIPS = {"J_pinv_right", "Vt_q0", "newton_dq0", "newton_dq0_deg", "newton_q1"}


@pytest.mark.parametrize("row", sheet.compare(), ids=lambda r: r["name"])
def test_printed_numbers_agree_unless_marked_as_slips(row):
    assert row["agrees"] == (row["slip"] is None), (row["name"], row["printed"], row["computed"])


def test_the_slips_are_the_ones_we_found():
    assert set(sheet.slips()) == EXPECTED_SLIPS


CORRECT = {
    "K_q0": [0, 18],
    "J_q0": [[-18, -8, 0], [0, 0, 1]],
    "JJt_q0": [[388, 0], [0, 1]],
    "J_pinv_right": [[-0.046392, 0], [-0.020619, 0], [0, 1]],
    "S_q0": [19.697716, 1],
    "W_pinv_q0": [[0.050767, 0], [0, 1], [0, 0]],
    "J_pinv_svd": [[-0.046392, 0], [-0.020619, 0], [0, 1]],
    "e_q0": [5, -8],
    "newton_dq0": [-0.231959, -0.103093, -8],
    "newton_dq0_deg": [-13.290258, -5.906781, -8],
    "newton_q1": [88.670974, 359.409322, 7.2],
    "gradient_Jt_q0": [[-18, 0], [-8, 0], [0, 1]],
    "gradient_alpha_step_q0": [-0.9, -0.4, -0.08],
    "gradient_alpha_step_q0_deg": [-51.566202, -22.918312, -0.08],
    "gradient_q1": [38.433798, 337.081688, 7.92],
}


@pytest.mark.parametrize("name", CORRECT)
def test_correct_values(name):
    assert_allclose(sheet.computed()[name], CORRECT[name], atol=5e-7)


def test_vt_is_orthogonal_with_a_null_space_row():
    Vt = sheet.computed()["Vt_q0"]
    assert_allclose(Vt @ Vt.T, np.eye(3), atol=1e-12)
    assert_allclose(np.abs(Vt[2]), [0.406138, 0.913812, 0], atol=1e-6)


def test_givens():
    assert sheet.Q0_DEG == (90.0, 0.0, 8.0) and sheet.TARGET == (5.0, 10.0)
    assert (sheet.ALPHA_NEWTON, sheet.ALPHA_GRADIENT) == (0.1, 0.01)
    assert_allclose(sheet.q0(), [np.pi / 2, 0, 8])


def test_the_explanations_of_the_slips_hold():
    printed = sheet.PRINTED
    # J⁺ by the right formula: 18 and 8 times 1/388 rounded to 0.00258, not a slipped division.
    assert np.round(1 / 388, 5) == 0.00258 and "0.00258" in printed["J_pinv_right"].slip
    assert_allclose(-np.array([18, 8]) * 0.00258, printed["J_pinv_right"].value[:2, 0], atol=1e-12)
    # Δq in degrees: −13.30 is wrong at two decimals, −5.91 rounds right, and l2's sign is flipped.
    right = np.round(CORRECT["newton_dq0_deg"], 2)
    assert list(printed["newton_dq0_deg"].value == right) == [False, True, False]
    assert "−5.91° rounds right" in printed["newton_dq0_deg"].slip


def test_every_slip_is_explained():
    for name in sheet.slips():
        assert len(sheet.PRINTED[name].slip) > 40
    assert len(sheet.FORMULA_SLIPS) >= 3


def test_an_integer_the_sheet_prints_must_match_exactly(monkeypatch):
    """Its decimals may be off by a rounding along the way (1.5 units of the last digit), its
    integers (K, J, e, Jᵀe) are exact: e = (6, −9) is not the computed (5, −8)."""
    monkeypatch.setitem(sheet.PRINTED, "e_q0", sheet.Printed("e_q0", "e", np.array([6.0, -9.0]), 0))
    monkeypatch.setitem(sheet.PRINTED, "S_q0", sheet.Printed("S_q0", "σ", np.array([19.699, 1.0]), 3))
    rows = sheet.compare(["e_q0", "S_q0"])
    assert [r["agrees"] for r in rows] == [False, True]          # 19.699 is 1.3 units from 19.6977
