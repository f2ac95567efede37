"""fem.formulation = "axisymmetric" in the calibration (issue 20 §3) and the coil drive from the
FEM flux linkage (coil.inductance_model = "calibration", issue 20 §4 / issue 25)."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from dynamics import InductionLaw
from fem import Axisymmetric
from mrcal.calibration.axisymmetric import ConcentricHalf, ConcentricSweep
from mrcal.calibration.inductance import CoilFlux, carrying_coil_flux
from mrcal.calibration.record import load_law
from mrcal.cli import main
from mrcal.config.schema.coil import build_coil
from mrcal.config.schema.magnetics import (check_axisymmetric_meshes, materials_of, section_of,
                                           spacing_of, sweep_of)
from mrcal.config.study import Study
from mrcal.errors import ConfigError
from mrcal.stages.calibrate import CalibrateOptions, calibrate, fits_of

# a coarse quick sweep: 3 clearances (and the nominal one) on the quick mesh at 0.3, 2 currents
COARSE = {"sweep.quick_positions": 3, "sweep.currents_A": [1.0, 2.0],
          "mesh.quick_resolution": 0.3, "outputs.figures": False}
GEOMETRIES = Path(__file__).resolve().parents[1] / "examples" / "geometries"
AXI = {**COARSE, "fem.formulation": "axisymmetric"}


@pytest.fixture(scope="module")
def calibration():
    return calibrate(Study.default().with_values(AXI), CalibrateOptions(quick=True))


def test_the_upper_half_has_only_the_top_regions_and_one_topology():
    study = Study.default().with_values(COARSE)
    half, spacing = ConcentricHalf(section_of(study)), spacing_of(study, True)
    thin, thick = half.mesh_at(0.25e-3, spacing), half.mesh_at(4.75e-3, spacing)
    names = set(thin.regions.names().values())
    assert "film (top)" in names and "film (bottom)" not in names and "coil 1 (bottom)" not in names
    assert thin.points[1].min() == 0.0 and np.array_equal(thin.triangles, thick.triangles)
    film = thick.tags == 5  # the film spans the clearance: the top film's band of cells
    assert np.ptp(thick.points[1][thick.triangles[:, film]]) == pytest.approx(4.75e-3)


def test_planar_on_the_half_reproduces_the_planar_eccentric_law(calibration):
    # the planar half with A = 0 on y = 0 is the full planar section (its A is odd in y): the
    # concentric sweep over the clearance and the eccentric sweep are two ways to one law, so
    # X1, X2 agree to 0.5 % (the two sweeps' meshes differ; measured 0.01 %, 0.04 %)
    record = calibration.record["axisymmetric"]
    planar, eccentric = record["planar_concentric"], record["planar_eccentric"]
    assert planar["X1_A_per_T"] == pytest.approx(eccentric["X1_A_per_T"], rel=5e-3)
    assert planar["X2_A_per_T_m"] == pytest.approx(eccentric["X2_A_per_T_m"], rel=5e-3)


def test_the_axisymmetric_law_differs_from_the_planar_by_a_few_percent(calibration):
    # the annular coils against the planar cut on the same half mesh: X2 (the film's own
    # reluctance h / (mu0 N S)) within 1 %; B at the nominal film and 1 A between 1 % and 5 %
    # higher (the h19 measurement on the default mesh: film |B| 2.8 % higher at 1 A; here
    # 2.8 % on the quick mesh), from a smaller X1 (the steel and leakage term)
    versus = calibration.record["axisymmetric"]["axisymmetric_vs_planar_concentric"]
    assert abs(versus["X2_relative"]) < 0.01
    assert 0.01 < versus["B_relative_at_clearance"] < 0.05
    assert versus["X1_relative"] < 0
    axi = calibration.concentric["axisymmetric"]
    assert axi.formulation == "axisymmetric" and axi.fit.r2 > 0.9999
    assert not axi.inductance.per_unit_length and axi.inductance.unit == "H"


def test_the_run_up_law_is_unchanged_and_both_fits_are_written(calibration, tmp_path):
    planar = calibrate(Study.default().with_values(COARSE), CalibrateOptions(quick=True))
    assert (calibration.X1, calibration.X2) == (planar.X1, planar.X2)
    assert planar.concentric is None and "axisymmetric" not in planar.record
    calibration.save(tmp_path)
    record = json.loads((tmp_path / "calibration.json").read_text())
    assert {"planar_eccentric", "planar_concentric", "axisymmetric_concentric"} <= set(
        record["axisymmetric"])
    header = (tmp_path / "induction_concentric.csv").read_text().splitlines()[0]
    assert header.startswith("formulation,film_thickness_m,current_A,B_mean_abs_T")
    assert record["coil_flux"]["source"].startswith("axisymmetric FEM")


def test_an_axisymmetric_mesh_below_the_axis_is_refused_naming_the_key():
    study = Study.default().with_values(AXI)
    below = ConcentricHalf(section_of(study)).mesh_at(2.5e-3, spacing_of(study, True))
    check_axisymmetric_meshes(study, [below])  # y >= 0: accepted
    below = dataclasses.replace(below, points=below.points - [[0.0], [1e-3]])
    with pytest.raises(ConfigError, match=r"^fem.formulation: .* reaches y = -1 mm"):
        check_axisymmetric_meshes(study, [below])
    check_axisymmetric_meshes(Study.default(), [below])  # planar: any y


@pytest.mark.slow
def test_an_axisymmetric_drawing_below_the_axis_is_refused(tmp_path, capsys):
    # the paper section drawn in gmsh is the whole planar cut: its bottom half is at y < 0
    out = tmp_path / "out"
    status = main(["calibrate", "--quick", "-q", "--out", str(out), "--config",
                   str(GEOMETRIES / "paper_section.toml"), "--set",
                   f"geometry.file={json.dumps(str(GEOMETRIES / 'paper_section.geo'))}",
                   "--set", "fem.formulation=axisymmetric"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1 and "fem.formulation" in err[0], err
    assert not out.exists() or not any(out.iterdir())


def test_the_coil_drive_reads_the_calibration_flux_linkage(calibration, tmp_path):
    # the whole winding's FEM Psi: N dPsi_turn/dI of the coil model equals the FEM's Psi/I at
    # the run-up's film (linear materials: one inductance at every current, 1e-9: round-off)
    study = Study.default().with_values({"coil.inductance_model": "calibration",
                                         "damper.clearance_mm": 2.5})
    coil = build_coil(study, calibration.law)
    nominal = calibration.concentric["axisymmetric"].inductance
    k = int(np.argmin(np.abs(nominal.positions_m - 2.5e-3)))
    assert coil.inductance(0.5) == pytest.approx(nominal.apparent_H[k, 0], rel=1e-9)
    assert coil.inductance(1.5) == pytest.approx(nominal.apparent_H[k, 0], rel=1e-9)
    # a thinner film: a smaller reluctance, a larger inductance (I / Psi interpolated in h)
    thin = build_coil(study.with_values({"damper.clearance_mm": 1.0}), calibration.law)
    assert thin.inductance(0.5) > 1.5 * coil.inductance(0.5)
    # through the file: load_law carries the block; without it, one clear refusal
    calibration.save(tmp_path)
    assert build_coil(study, load_law(tmp_path / "calibration.json")).inductance(0.5) == \
        pytest.approx(coil.inductance(0.5), rel=1e-12)
    with pytest.raises(ConfigError, match="coil.inductance_model"):
        build_coil(study, InductionLaw.paper())


def test_interpolating_the_reluctance_in_h_is_exact_for_a_circuit():
    # I / Psi = a + b h (a steel and a film reluctance in series): interpolation between rows
    # 1 mm apart returns the circuit's Psi at any h between them to round-off
    h = np.array([1e-3, 2e-3, 3e-3])
    currents = np.array([1.0, 2.0])
    psi = currents[None, :] / (0.3 + 700.0 * h[:, None])
    flux = CoilFlux("circuit", 240, h, np.array([0.0, *currents]),
                    np.hstack((np.zeros((3, 1)), psi)))
    assert flux.at(2.4e-3)[1:] == pytest.approx(currents / (0.3 + 700.0 * 2.4e-3), rel=1e-12)


def test_the_differential_inductance_saturates_in_nonlinear_mode():
    # B-H curves on the thinnest film (0.25 mm), where the steel saturates most: the FEM's
    # exact dPsi/dI at 2 A falls below Psi/I (beyond the knee) and far below its low-current
    # value, which equals the linear model's (2 %: the curves' initial range at 0.01 A); the
    # coil drive's N dPsi_turn/dI (PCHIP through the rows) follows: at 0 A it is the first
    # row's secant, the linear one, and at 2 A it is below 90 % of it
    study = Study.default().with_values({**AXI, "materials.model": "nonlinear",
                                         "sweep.quick_positions": 2,
                                         "sweep.currents_A": [0.5, 1.0, 2.0],
                                         "sweep.low_currents_A": [0.01],
                                         "damper.clearance_mm": 0.25,
                                         "coil.inductance_model": "calibration"})
    section, materials, spacing = section_of(study), materials_of(study), spacing_of(study, True)
    sweep = ConcentricSweep.solve(section, Axisymmetric(), materials, spacing,
                                  sweep_of(study, True), fits_of)
    linear = ConcentricSweep.solve(section, Axisymmetric(), materials.linearised(), spacing,
                                   sweep_of(study, True), fits_of)
    fem, reference = sweep.inductance.at(0), linear.inductance.apparent_H[0, 0]
    assert list(fem.current_A) == [0.01, 0.5, 1.0, 2.0]
    assert fem.differential_H[0] == pytest.approx(reference, rel=0.02)
    assert fem.differential_H[-1] < fem.apparent_H[-1] < 0.9 * reference
    flux = CoilFlux.axisymmetric(sweep.inductance, 240)
    law = carrying_coil_flux(InductionLaw.paper(), flux.record(section.clearance))
    coil = build_coil(study, law)
    assert coil.inductance(0.0) == pytest.approx(reference, rel=0.02)
    assert coil.inductance(2.0) < 0.9 * coil.inductance(0.0)


@pytest.mark.slow
def test_simulate_with_the_calibration_coil_runs_end_to_end(calibration, tmp_path):
    # the R-L drive on the axisymmetric Psi(I) at the run-up's 1 mm film: the coil's
    # inductance at 0 A is the FEM's (interpolated in h), and the voltage-limited rise lags
    calibration.save(tmp_path / "cal")
    assert main(["simulate", "--quick", "-q", "--out", str(tmp_path / "sim"), "--calibration",
                 str(tmp_path / "cal" / "calibration.json"), "--set", "current.dynamics=rl",
                 "--set", "current.cases=controlled", "--set", "outputs.figures=false",
                 "--set", "coil.inductance_model=calibration"]) == 0
    coil = json.loads((tmp_path / "sim" / "summary.json").read_text())["coil"]
    study = Study.default().with_values({"coil.inductance_model": "calibration"})
    expected = build_coil(study, calibration.law).inductance(0.0)
    assert coil["drive"]["inductance_at_0A_H"] == pytest.approx(expected, rel=1e-9)
    assert coil["controlled_switch"]["rise_delay_s"] > 0.03


def test_calibration_without_a_flux_linkage_is_refused_before_anything_is_written(tmp_path,
                                                                                   capsys):
    out = tmp_path / "sim"
    assert main(["simulate", "--quick", "-q", "--out", str(out), "--set", "current.dynamics=rl",
                 "--set", "coil.inductance_model=calibration"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "coil.inductance_model" in err[0], err
    assert not out.exists() or not any(out.iterdir())


def test_the_report_puts_the_inductance_and_both_laws_in_the_fit_section(calibration, tmp_path):
    # the report reads only the files: calibration.json's inductance, coil_flux and
    # axisymmetric blocks become the fit section's tables, with the difference stated
    from mrcal.report.document import to_markdown
    from mrcal.report.page import _fit_blocks

    calibration.save(tmp_path / "calibrate")
    text = to_markdown(_fit_blocks(tmp_path), tmp_path)
    versus = calibration.record["axisymmetric"]["axisymmetric_vs_planar_concentric"]
    assert "Ψ/I at eccentricity 0.00 mm [H/m]" in text
    assert "axisymmetric, concentric sweep over the clearance" in text
    assert f"{100 * versus['X1_relative']:+.1f} % in X1" in text
    assert "The whole coil for the R–L drive (axisymmetric FEM" in text
    assert "planar estimate" in text
