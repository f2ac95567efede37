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


@pytest.mark.parametrize("content, problem", [
    ({"X1": 0.4}, "X2 missing"), ({"X2": 1.0}, "X1 missing"),
    ({"X1": "a", "X2": 1.0}, "X1 must be a number"), ({"X1": 1.0, "X2": True}, "X2 must be"),
    ({"X1": 1.0, "X2": None}, "X2 must be"), ([1], "expected a JSON object"),
    ({"X1": -1.0, "X2": 1.0}, "X1: must be positive"),
    ({"X1": 1.0, "X2": float("nan")}, "X2: must be a finite number")])
def test_from_json_rejects_missing_or_bad_constants(tmp_path, content, problem):
    path = tmp_path / "calibration.json"
    path.write_text(json.dumps(content))
    with pytest.raises(DynamicsError) as error:
        InductionLaw.from_json(path)
    assert error.value.field == "calibration"
    assert str(path) in str(error.value) and problem in str(error.value)


@pytest.mark.parametrize("make", [lambda d: d / "missing.json", lambda d: d,
                                  lambda d: _written(d / "bad.json", "{X1: 1"),
                                  lambda d: _written(d / "binary.json", b"\xff\xfe{")])
def test_from_json_names_an_unreadable_file(tmp_path, make):
    path = make(tmp_path)   # missing, a directory, malformed JSON, not UTF-8
    with pytest.raises(DynamicsError, match="cannot read") as error:
        InductionLaw.from_json(path)
    assert error.value.field == "calibration" and str(path) in str(error.value)


def _written(path, content):
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    return path
