"""`mrcal calibrate` with materials.model = "nonlinear": saturation, the 2 % linear range, the
tabulated law B(h, I) and its use by the run-up; bad B-H tables in the configuration."""

import json
import shutil

import numpy as np
import pytest

from scipy.optimize import brentq

from dynamics import InductionLaw, PaperLaw, TabulatedLaw
from fem import BH_CURVES, MU0, BHCurve
from fem.bh_curves import froehlich_kennelly
from mrcal.config.schema.magnetics import FLUID_CURVES, STEEL_CURVES, materials_of
from mrcal.config.study import Study
from mrcal.io.output import read_csv

NONLINEAR = ("--set", "materials.model=nonlinear")
# 0.001 A added to the default low currents: the low-current agreement is checked there too
LOW = ("--set", "sweep.low_currents_A=[0.001, 0.01, 0.03, 0.1, 0.25]")


@pytest.fixture(scope="module")
def nonlinear_run(tmp_path_factory, cli):
    """``mrcal calibrate --quick`` with the default B-H curves (no figures: a smaller cost)."""
    out = tmp_path_factory.mktemp("nonlinear") / "cal"
    status, _, err = cli(["calibrate", "--quick", *NONLINEAR, *LOW, "--set",
                          "outputs.figures=false", "--out", out, "-q"])
    assert status == 0, err
    return out


@pytest.fixture(scope="module")
def cli():
    from mrcal.cli import main
    return lambda argv: (main([str(a) for a in argv]), "", "")


@pytest.fixture(scope="module")
def record(nonlinear_run):
    return json.loads((nonlinear_run / "calibration.json").read_text())


@pytest.fixture(scope="module")
def table(nonlinear_run):
    return read_csv(nonlinear_run / "induction.csv")


# --------------------------------------------------------------------------- configuration


def test_the_offered_curve_names_are_built_in_curves():
    assert (set(STEEL_CURVES) | set(FLUID_CURVES)) - {"table"} <= set(BH_CURVES)


def test_the_linear_model_is_the_default_and_uses_no_curve():
    materials = materials_of(Study.default())
    assert materials.is_linear and materials.steel is None and materials.mr_fluid is None


def test_the_nonlinear_model_uses_the_chosen_curves():
    study = Study.resolve(overrides=["materials.model=nonlinear", "materials.steel_curve=aisi_1010"])
    materials = materials_of(study)
    assert materials.steel is BH_CURVES["aisi_1010"]
    assert materials.mr_fluid is BH_CURVES["lord_mrf_132dg"]
    assert materials.material("aluminium").is_linear and materials.material("copper").is_linear


def test_a_table_in_the_configuration_is_used_in_any_unit():
    h = [0.0, 0.2, 0.5, 1.0, 5.0, 50.0]
    b = [0.0, 0.3, 0.7, 1.1, 1.5, 1.65]
    study = Study.resolve(overrides=["materials.model=nonlinear", "materials.steel_curve=table",
                                     f"materials.steel_table_H_kA_per_m={h}",
                                     f"materials.steel_table_B_mT={[1e3 * v for v in b]}"])
    curve = materials_of(study).steel
    np.testing.assert_allclose(curve.h, np.array(h) * 1e3)
    np.testing.assert_allclose(curve.b, b)


BAD_TABLES = [
    ("[0, 100, 200, 150]", "[0, 0.5, 1.0, 1.2]", "point 3", "monotone"),
    ("[0, 100, -200, 300]", "[0, 0.5, 1.0, 1.2]", "point 2", "negative"),
    ("[0, 100]", "[0, 0.5]", "too few points", "at least 4"),
]


@pytest.mark.parametrize("h, b, point, reason", BAD_TABLES)
def test_a_bad_table_exits_2_naming_the_keys_and_the_point(h, b, point, reason, tmp_path, capsys):
    from mrcal.cli import main
    status = main(["calibrate", "--quick", *NONLINEAR, "--set", "materials.fluid_curve=table",
                   "--set", f"materials.fluid_table_H_A_per_m={h}", "--set",
                   f"materials.fluid_table_B_T={b}", "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert status == 2
    assert "materials.fluid_table_H_A_per_m" in err and "materials.fluid_table_B_T" in err
    assert point in err and reason in err
    assert not (tmp_path / "x").exists()


def test_a_table_without_units_exits_2(tmp_path, capsys):
    from mrcal.cli import main
    status = main(["calibrate", *NONLINEAR, "--set", "materials.steel_table_H=[0, 1, 2, 3]",
                   "--out", str(tmp_path / "x")])
    assert status == 2 and "missing unit" in capsys.readouterr().err


def test_a_table_given_without_choosing_it_exits_2(tmp_path, capsys):
    from mrcal.cli import main
    status = main(["calibrate", *NONLINEAR, "--set", "materials.steel_table_B_T=[0, 1, 2, 3]",
                   "--out", str(tmp_path / "x")])
    assert status == 2 and 'materials.steel_curve' in capsys.readouterr().err


def test_the_knee_of_the_default_steel_is_where_its_secant_mu_r_halves():
    # independent closed form of the Langevin law: the secant mu_r = 1 + 3 (mu_r0 - 1) L(x) / x
    # (x = H / a) equals mu_r0 / 2 where L(x) / x = (mu_r0 / 2 - 1) / (3 (mu_r0 - 1)), found by
    # root-finding on coth; the table (40 geometric points, PCHIP of nu(B^2)) reproduces the
    # law to ~1e-3 there
    mu_r0, js = 2000.0, 2.15
    a = js / (3 * MU0 * (mu_r0 - 1.0))
    target = (mu_r0 / 2 - 1.0) / (3 * (mu_r0 - 1.0))
    x = brentq(lambda x: (1 / np.tanh(x) - 1 / x) / x - target, 1e-2, 1e3)
    knee = MU0 * a * x + js * (1 / np.tanh(x) - 1 / x)
    assert BH_CURVES["paper_steel_saturating"].knee == pytest.approx(knee, rel=5e-3)


def test_the_knee_of_a_froehlich_kennelly_steel_is_where_its_secant_mu_r_halves():
    # closed form: mu_r(H) = 1 + Js / (mu0 (a + H)) equals mu_r0 / 2 at
    # H = Js / (mu0 (mu_r0 / 2 - 1)) - a
    mu_r0, js = 2000.0, 2.15
    a = js / (MU0 * (mu_r0 - 1.0))
    h = js / (MU0 * (mu_r0 / 2 - 1.0)) - a
    knee = MU0 * h + js * h / (a + h)
    curve = BHCurve(*froehlich_kennelly(mu_r0, js, 1.0e6), "fk")
    assert curve.knee == pytest.approx(knee, rel=5e-3)


# --------------------------------------------------------------------------- the calibration


def test_the_steel_stays_below_2_5_tesla_at_every_point_of_the_sweep(table, record):
    assert np.all(table["B_peak_steel_T"] <= 2.5)
    assert record["peak_B_T"]["steel"] == pytest.approx(table["B_peak_steel_T"].max())
    assert record["peak_B_T"]["steel"] > 1.9  # and it does saturate (Js = 2.15 T) at 2 A


def test_the_thin_film_at_2_amperes_is_far_below_the_linear_value(table, quick_run):
    linear = read_csv(quick_run / "calibrate" / "induction.csv")  # the paper's mu_r, same mesh
    h_min = table["film_thickness_m"].min()
    at = lambda t: t["B_mean_abs_T"][(t["current_A"] == 2.0)  # noqa: E731
                                     & np.isclose(t["film_thickness_m"], h_min)]
    assert at(table).max() < 0.25 * at(linear).min()  # about 0.45 T against 4.4 T


def test_low_current_agrees_with_a_linear_calibration_at_the_recorded_mu_r(table, record, cli,
                                                                           tmp_path):
    mu = record["materials"]["mu_r_initial"]
    out = tmp_path / "linear"
    status, _, _ = cli(["calibrate", "--quick", "--set", f"materials.mu_r_steel={mu['steel']}",
                        "--set", f"materials.mu_r_mr_fluid={mu['mr_fluid']}", "--set",
                        "outputs.figures=false", "--out", out, "-q"])
    assert status == 0
    linear = read_csv(out / "induction.csv")
    per_ampere = {(round(h, 9), f): b / i for h, f, b, i in zip(
        linear["film_thickness_m"], linear["film"], linear["B_mean_abs_T"], linear["current_A"])}

    def deviation(current):
        rows = table["current_A"] == current
        ref = np.array([per_ampere[(round(h, 9), f)] * current for h, f in
                        zip(table["film_thickness_m"][rows], table["film"][rows])])
        return np.abs(table["B_mean_abs_T"][rows] / ref - 1), rows

    # 0.01 A: no element above 20 % of its material's saturation (Js = 2.15 T, 0.53 T) ...
    dev, rows = deviation(0.01)
    assert table["B_peak_steel_T"][rows].max() < 0.2 * 2.15
    assert table["B_peak_mr_fluid_T"][rows].max() < 0.2 * 0.53
    # ... and every film is within 1 % of the linear calibration (0.5 % measured: the MR
    # fluid's exponential law has lost ~2.5 % of its secant permeability in the thinnest film;
    # the Langevin steel is flat there) ...
    assert dev.max() < 0.01
    # ... and the difference vanishes in the linear limit (0.03 % measured at 0.001 A)
    dev, _ = deviation(0.001)
    assert dev.max() < 0.001
    # the recorded linear reference is that same linear calibration
    ref = table["B_linear_reference_T"] / table["current_A"]
    expected = [per_ampere[(round(h, 9), f)] for h, f in zip(table["film_thickness_m"],
                                                             table["film"])]
    np.testing.assert_allclose(ref, expected, rtol=1e-9)


def test_the_paper_form_is_fitted_where_b_is_within_2_percent_of_linear(table, record):
    rng = record["linear_range"]
    dev = np.abs(table["B_mean_abs_T"] / table["B_linear_reference_T"] - 1)
    assert rng["tolerance"] == 0.02 and rng["points"] == int(np.sum(dev <= 0.02)) >= 3
    assert rng["per_current_A"]["2"]["films_in_range_m"] is None  # saturated everywhere
    assert record["fit"]["nonlinear"]["n_points"] == rng["points"]
    assert record["newton_iterations"]["max"] >= record["newton_iterations"]["min"] >= 1
    assert set(record["materials"]["mu_r_initial"]) == {"steel", "mr_fluid", "aluminium",
                                                       "copper"}


# --------------------------------------------------------------------------- the tabulated law


def test_the_tabulated_law_reproduces_its_table_and_is_monotone(nonlinear_run, record):
    law = InductionLaw.from_json(nonlinear_run / "calibration.json")
    assert isinstance(law, TabulatedLaw)
    assert isinstance(PaperLaw.from_json(nonlinear_run / "calibration.json"), PaperLaw)
    t = record["tabulated_law"]
    h, i, b = (np.array(t[k]) for k in ("film_thickness_m", "current_A", "B_T"))
    np.testing.assert_allclose(law.B(h[None, :], i[:, None]), b, rtol=1e-12)
    # strictly monotone on a grid 25 times finer than the table, beyond it in h on both sides,
    # up to the largest swept current (the coil's maximum) ...
    hh = np.linspace(0.0, 1.5 * h.max(), 500)
    ii = np.linspace(1e-4, i.max(), 300)
    grid = law.B(hh[None, :], ii[:, None])
    assert np.all(np.diff(grid, axis=1) < 0) and np.all(np.diff(grid, axis=0) > 0)
    # ... and never rising the wrong way beyond it too, where PCHIP's end slope in h may be
    # flat (B then no longer falls in films thicker than the table's)
    ii = np.linspace(i.max(), 1.5 * i.max(), 100)
    beyond = law.B(hh[None, :], ii[:, None])
    assert np.all(np.diff(beyond, axis=1) <= 0) and np.all(np.diff(beyond, axis=0) > 0)
    assert np.all(np.isfinite(grid)) and np.all(grid > 0) and np.all(beyond > 0)
    np.testing.assert_allclose(law.B(2.5e-3, -1.0), -law.B(2.5e-3, 1.0))  # odd in I


def saturating_circuit(h, current, x1=0.33, x2=500.0, b_sat=0.5):
    """An analytic saturating circuit: the steel's reluctance grows with the flux,
    I / B = X1 (1 + (I / I_k)^2)^(1/2) + X2 h with I_k = Bs X1: B -> I / (X1 + X2 h) at low I,
    and the thin film saturates near Bs."""
    return current / (x1 * np.sqrt(1.0 + (current / (b_sat * x1)) ** 2) + x2 * h)


def test_the_tabulated_law_interpolates_a_known_saturating_law():
    # the default sweep's nodes: 19 films, the low currents and the swept ones
    h = np.linspace(0.25e-3, 4.75e-3, 19)
    hh, ii = np.linspace(h[0], h[-1], 97), np.linspace(0.005, 2.0, 150)
    exact = saturating_circuit(hh[None, :], ii[:, None])

    def error(currents):
        law = TabulatedLaw(h, currents, saturating_circuit(h[None, :], currents[:, None]),
                           1.0 / (0.33 + 500.0 * h))
        return np.abs(law.B(hh[None, :], ii[:, None]) / exact - 1).max(), law

    coarse, law = error(np.array([0.01, 0.03, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0]))
    # the largest error (1.6 %) lies at the knee, between the nodes 0.1 and 0.25 A (2.5x apart)
    assert coarse < 0.02
    # a node at 0.175 A there halves it: the interpolant converges
    fine, _ = error(np.array([0.01, 0.03, 0.1, 0.175, 0.25, 0.5, 1.0, 1.5, 2.0]))
    assert fine < 0.6 * coarse
    # outside the films: the tangent of I/B, exact for this law (I/B linear in h)
    assert law.B(0.1e-3, 1e-3) == pytest.approx(saturating_circuit(0.1e-3, 1e-3), rel=1e-3)
    assert law.B(6e-3, 1.0) == pytest.approx(saturating_circuit(6e-3, 1.0), rel=1e-2)


def test_a_table_that_is_not_monotone_is_refused():
    from dynamics import DynamicsError
    h, i = np.array([1e-3, 2e-3, 3e-3]), np.array([1.0, 2.0])
    b = np.array([[0.5, 0.6, 0.3], [0.7, 0.6, 0.5]])
    with pytest.raises(DynamicsError, match="decrease as the film thickens"):
        TabulatedLaw(h, i, b, np.array([1.0, 0.8, 0.6]))


def test_the_damper_runs_with_the_tabulated_law(nonlinear_run):
    from dynamics import damper_example
    law = InductionLaw.from_json(nonlinear_run / "calibration.json")
    damper = damper_example(law=law)
    paper = damper_example(law=PaperLaw(X1=0.33, X2=500.0))
    state = (2e-4, 1e-4, 1e-3, -2e-3, 1.0)
    force, force_paper = damper.force(*state), paper.force(*state)
    assert np.all(np.isfinite(force)) and np.any(np.abs(force) > 0)
    assert not np.allclose(force, force_paper)


@pytest.mark.slow
def test_mrcal_simulate_runs_with_the_tabulated_law(nonlinear_run, tmp_path, capsys):
    from mrcal.cli import main
    out = tmp_path / "sim"
    assert main(["simulate", "--quick", "--calibration",
                 str(nonlinear_run / "calibration.json"), "--out", str(out), "-q"]) == 0
    law = json.loads((out / "summary.json").read_text())["law"]
    assert law["kind"] == "tabulated" and law["current_range_A"][1] == 2.0


@pytest.mark.slow
def test_full_mesh_steel_stays_below_2_5_tesla(tmp_path, cli):
    out = tmp_path / "full"
    status, _, _ = cli(["calibrate", *NONLINEAR, "--set", "outputs.figures=false", "--out", out,
                        "-q"])
    assert status == 0
    assert np.all(read_csv(out / "induction.csv")["B_peak_steel_T"] <= 2.5)


# --------------------------------------------------------------------------- the report's story


def test_the_report_tells_the_saturation_story_with_the_run_up_currents(nonlinear_run,
                                                                       tmp_path):
    # the realistic rig's milliampere currents: the report's section draws the curves with
    # their knees, B(h) at those currents, and states B there from the file's own law
    from mrcal.io.output import save_figure
    from mrcal.report import calibration_figures as figures
    from mrcal.report.document import Figure, Heading
    from mrcal.config.schema.dynamics import resolved_scenario
    from mrcal.report.page import (_figure_blocks, draw_report_figures, paper_figures,
                                   saturation_blocks)

    study = Study.default().with_values({"current.low_A": 0.005, "current.high_A": 0.04,
                                         "materials.model": "nonlinear"})
    out = tmp_path / "run"
    shutil.copytree(nonlinear_run, out / "calibrate")
    law = InductionLaw.from_json(out / "calibrate" / "calibration.json")
    save_figure(figures.figure_bh_curves(materials_of(study)), out / "calibrate" /
                "bh_curves.png", dpi=40)
    draw_report_figures(study.with_values({"outputs.dpi": 40}), out)
    assert (out / "report" / "saturation_at_run_currents.png").read_bytes()[:4] == b"\x89PNG"
    scenario = resolved_scenario(study).summary()
    [paragraph] = saturation_blocks(out, scenario)
    for current in (0.005, 0.04):
        assert f"{current:g} A: {float(law.B(1e-3, current)):.3g} T" in paragraph.text
    knee = json.loads((out / "calibrate" / "calibration.json").read_text())["knee_B_T"]["steel"]
    assert f"knee {knee:.3g} T" in paragraph.text
    blocks = _figure_blocks(out, paper_figures({}), scenario)
    headings = [b.anchor for b in blocks if isinstance(b, Heading)]
    assert headings.index("sec-saturation") == headings.index("sec-fit") + 1
    shown = [b.anchor for b in blocks if isinstance(b, Figure)]
    assert {"bh-curves", "b-at-run"} <= set(shown)


def test_a_linear_report_has_no_saturation_section(quick_run):
    from mrcal.report.document import Heading
    from mrcal.report.page import _figure_blocks, paper_figures

    blocks = _figure_blocks(quick_run, paper_figures({}))
    assert "sec-saturation" not in [b.anchor for b in blocks if isinstance(b, Heading)]
