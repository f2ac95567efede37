"""The coil's inductance in the calibration (issue 20 §4): Psi(I) at every sweep position and
current, into calibration.json, inductance.csv and ``Calibration.inductance``."""

import json

import numpy as np
import pytest

from mrcal.calibration.inductance import SweepInductance
from mrcal.calibration.sweep import run_sweep
from mrcal.config.schema.magnetics import geometry_of, materials_of, spacing_of, sweep_of
from mrcal.config.study import Study
from mrcal.stages.calibrate import CalibrateOptions, calibrate

# the coarsest useful sweep: 2 positions on the quick mesh, 2 currents (about 1 s)
COARSE = {"sweep.quick_positions": 2, "sweep.currents_A": [1.0, 2.0],
          "mesh.quick_resolution": 0.3, "outputs.figures": False}


@pytest.fixture(scope="module")
def linear():
    return calibrate(Study.default().with_values(COARSE), CalibrateOptions(quick=True))


def test_the_linear_flux_linkage_is_twice_the_energy_over_i_squared(linear):
    # independent of the linkage functional: the stored energy W of the same field (its own
    # scikit-fem Functional), L = 2 W / I^2 for linear materials; 1e-9 is round-off of the
    # two quadratures of one discrete field (both are exact for it)
    inductance = linear.inductance
    for k, position in enumerate(linear.positions):
        for j, current in enumerate(inductance.current_A):
            w = position.problem.energy(position.field(current))
            assert inductance.apparent_H[k, j] == pytest.approx(2 * w / current ** 2, rel=1e-9)
    # linear: Psi proportional to I, dPsi/dI = Psi/I, per metre of depth (planar)
    assert np.allclose(inductance.differential_H, inductance.apparent_H, rtol=1e-12)
    assert inductance.per_unit_length and inductance.unit == "H/m"
    # the thinner top film at the eccentric position carries more flux: a larger inductance
    assert inductance.apparent_H[1, 0] > inductance.apparent_H[0, 0]


def test_the_inductance_is_written_beside_the_calibration(linear, tmp_path):
    linear.save(tmp_path)
    record = json.loads((tmp_path / "calibration.json").read_text())["inductance"]
    assert record["formulation"] == "planar" and record["units"]["apparent_H"] == "H/m"
    assert np.allclose(record["apparent_H"], linear.inductance.apparent_H)
    header = (tmp_path / "inductance.csv").read_text().splitlines()[0]
    assert "apparent_inductance_H_per_m" in header and "eccentricity_m" in header
    assert "SweepInductance(planar, 2 positions x 2 currents" in repr(linear.inductance)


def test_the_saturating_differential_inductance_falls_below_the_apparent_one():
    # B-H curves: at 2 A the steel's knee is passed on the thin film, so dPsi/dI < Psi/I
    # (the tangent permeability is below the secant one beyond the knee); at 0.01 A both
    # agree to 2 % (the steel's initial permeability, linear range of the curves)
    study = Study.default().with_values({**COARSE, "materials.model": "nonlinear",
                                         "sweep.low_currents_A": [0.01]})
    sweep = sweep_of(study, quick=True)
    positions = run_sweep(geometry_of(study), materials_of(study), spacing_of(study, True),
                          sweep, workers=1)
    inductance = SweepInductance.of(positions)
    assert list(inductance.current_A) == [0.01, 1.0, 2.0]
    low, high = inductance.at(1).differential_H[[0, -1]], inductance.at(1).apparent_H[[0, -1]]
    assert low[0] == pytest.approx(high[0], rel=0.02)
    assert low[1] < high[1]
