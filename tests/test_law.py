"""Induction law B = I / (X1 + X2 h): formula, paper constants, calibration.json, bad input."""

import json

import numpy as np
import pytest

from dynamics import DynamicsError, InductionLaw


def test_formula_and_broadcasting():
    law = InductionLaw(X1=0.5, X2=400.0)
    h = np.array([1e-3, 2e-3, 4e-3])
    np.testing.assert_allclose(law.B(h, 2.0), 2.0 / (0.5 + 400.0 * h), rtol=1e-15)
    b = law.B(h[:, None], np.array([1.0, -1.0]))
    assert b.shape == (3, 2)
    np.testing.assert_array_equal(b[:, 0], -b[:, 1])


def test_paper_law_reads_x2_per_millimetre():
    law = InductionLaw.paper()
    assert (law.X1, law.X2) == (0.3431, 668.1)
    # 2 A across the nominal 2.5 mm film: 2 / (0.3431 + 1.67025) T, i.e. about 1 T
    assert law.B(2.5e-3, 2.0) == pytest.approx(0.99341, rel=1e-4)


def test_from_json_reads_top_level_si_constants(tmp_path):
    path = tmp_path / "calibration.json"
    path.write_text(json.dumps({"X1": 0.4, "X2": 700.0, "fit": {"rms_T": 0.01}, "units": {}}))
    assert InductionLaw.from_json(path) == InductionLaw(X1=0.4, X2=700.0)


@pytest.mark.parametrize("content, field", [({"X1": 0.4}, "X2"), ({"X2": 1.0}, "X1"),
                                            ({"X1": -1.0, "X2": 1.0}, "X1"),
                                            ({"X1": 1.0, "X2": float("nan")}, "X2")])
def test_from_json_rejects_missing_or_bad_constants(tmp_path, content, field):
    path = tmp_path / "calibration.json"
    path.write_text(json.dumps(content))
    with pytest.raises(DynamicsError) as error:
        InductionLaw.from_json(path)
    assert error.value.field == field


def test_from_json_names_an_unreadable_file(tmp_path):
    with pytest.raises(DynamicsError, match="cannot read"):
        InductionLaw.from_json(tmp_path / "missing.json")
