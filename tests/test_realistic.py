"""The realistic rig of examples/realistic.toml (issues 12 and 21): a commercial MR fluid,
saturating magnetics and the exact Bingham film. The paper's findings as the rotor's momentum
balance allows them (mrcal.report.findings.FINDINGS, judged by the amplitude peak, the force at the
top-speed hold) each hold with at least a third of their bound left (the margin), at the
nominal imbalance and at +-10 % of it.

The default run checks the design's premise on a quick calibration (about 15 s) and the honest
texts (the fluid caveat, the saved viscosity); the run-ups (a 15 s calibration, then about 7 s
of CPU per set of three exact Bingham run-ups, integrated at the same time) are marked slow.
"""

from pathlib import Path

import numpy as np
import pytest

import mrcal
from dynamics import InductionLaw, example
from dynamics.film.yield_stress import MRF_132DG_VISCOSITY
from mrcal.config.schema.dynamics import build_scenario, fluid_viscosity
from mrcal.report.findings import FINDINGS, findings
from mrcal.stages.calibrate import CalibrateOptions, calibrate
from mrcal.stages.simulate import simulate

REALISTIC = Path(__file__).parents[1] / "examples" / "realistic.toml"

MARGIN = 1 / 3     # the issue's: every finding keeps at least a third of its bound


def realistic(**values):
    return mrcal.Study.from_toml(REALISTIC).with_values(values)


def test_the_realistic_rig_is_the_documented_design():
    study = realistic()
    assert study.si("materials")["model"] == "nonlinear"
    assert study.si("damper")["model"] == "bingham"
    assert study.si("fluid")["yield_stress"] == "MRF-132DG"
    assert fluid_viscosity(study) == MRF_132DG_VISCOSITY       # the fluid's own viscosity
    sweep, clearance = study.si("sweep"), study.si("damper")["clearance"]
    assert sweep["film_min"] < clearance < sweep["film_max"]     # inside the calibrated films
    # the calibration at the run-ups' resolution (the file's [sweep]: measured to move B by
    # 1.1e-3 and the margins by 0.007 at most): five positions, the rows up to 0.25 A that the
    # 3-40 mA law rests on, 1 A and 2 A for the figures and the saturation argument, and 1.5 A,
    # on which the law's slope above 2 A rests (the R-L drive's Psi(I) up to 3 A)
    from mrcal.config.schema.magnetics import sweep_of
    assert sweep_of(study).solved_currents == (0.01, 0.03, 0.1, 0.25, 1.0, 1.5, 2.0)
    assert sweep["positions"] == 5
    # the paper rig stays the default
    assert mrcal.Study.default().si("damper")["model"] == "bilinear"


def test_the_fluid_caveat_describes_the_yield_stress_law_the_run_used():
    from mrcal.config.schema.dynamics import resolved_scenario
    from mrcal.report.page import fluid_caveat
    text = fluid_caveat(resolved_scenario(realistic()).summary())
    # MRF-132DG's curve gives 28 kPa at 0.5 T (issue 21; 27.9 kPa on the table's 0.1 T rows,
    # whose zero-field row drops the fit's 0.14 kPa offset), not the paper rig's k_tau B^2
    assert "MRF-132DG" in text and "27.9 kPa at 0.5 T" in text and "k_tau" not in text
    assert "0.112 Pa s" in text
    paper = fluid_caveat(resolved_scenario(mrcal.Study.default()).summary())
    assert "k_tau = 150 Pa/T²" in paper and "0.33 Pa s" in paper


def test_the_saved_configuration_shows_the_viscosity_the_run_used(tmp_path):
    from mrcal.io.provenance import write_run_info
    study = realistic()
    write_run_info(tmp_path, study)
    saved = mrcal.Study.from_toml(tmp_path / "config.toml")
    assert saved.si("fluid")["viscosity"] == MRF_132DG_VISCOSITY == fluid_viscosity(study)
    # the run it describes is the same run
    assert fluid_viscosity(saved) == fluid_viscosity(study)
    assert build_scenario(saved, InductionLaw.paper()).damper.viscosity == MRF_132DG_VISCOSITY


def _yield_force(damper, current):
    """Yield force of both films at the centre, N: the smallest plug-limit force over the
    directions (the films slip when the force on them exceeds it in some direction)."""
    angles = np.linspace(0.0, 2 * np.pi, 256, endpoint=False)
    fy, fz = damper.plug_limit_forces(0.0, 0.0, angles, current)
    return 2.0 * float(np.min(np.hypot(fy, fz)))


@pytest.fixture(scope="module")
def quick_law():
    return calibrate(realistic(), CalibrateOptions(quick=True)).law


def test_the_films_slip_at_the_low_current_and_hold_at_the_high_one(quick_law):
    # the premise of examples/realistic.toml, against the imbalance force at the forward
    # critical speed (the quick calibration's B differs from the full one's by 0.2 % here)
    study = realistic()
    setup = build_scenario(study, quick_law)
    from mrcal.stages.simulate import critical_speeds
    critical = critical_speeds(setup)["forward_rad_per_s"][0]
    rotor = study.si("rotor")
    imbalance = rotor["mass"] * rotor["eccentricity"] * critical**2          # 118 N
    current = study.si("current")
    low, high = (_yield_force(setup.damper, current[k]) for k in ("low", "high"))
    # measured 13.5 N (3 mA) and 175 N (40 mA): the low-current films yield at a ninth of the
    # imbalance force, the high-current ones hold 1.5 times it
    assert low < 0.25 * imbalance and high > 1.2 * imbalance
    # the paper's 1 A and 2 A would lock the films far beyond this rotor's imbalance (measured
    # 1660 N and 1865 N) and differ by 12 % only: the steel path saturates
    one, two = _yield_force(setup.damper, 1.0), _yield_force(setup.damper, 2.0)
    assert one > 10 * imbalance and two / one < 1.2


# --------------------------------------------------------------------------- the run-ups


@pytest.fixture(scope="module")
def law():
    return calibrate(realistic()).law


def _margins(runs):
    assert all(case.summary["complete"] for case in runs.values())
    return runs.summary["findings_margins"], runs.summary["findings_verdicts"]


@pytest.fixture(scope="module")
def nominal(law):
    study = realistic()
    return study, simulate(study, law)


@pytest.mark.slow
def test_every_finding_holds_with_a_third_of_its_bound_left(nominal):
    _, runs = nominal
    margins, verdicts = _margins(runs)
    assert set(margins) == set(FINDINGS)
    # measured (nominal): Campbell 0.48 (the peak 5.2 % above 198.5 rad/s), amplitude 0.67,
    # force 0.70 (1.70 at the top-speed hold), control band 0.97, band against the high peak
    # 7.6, control overall 0.58, away 0.996, backward 0.63
    low = {k: m for k, m in margins.items() if not m >= MARGIN}
    assert not low, f"findings with less than a third of their bound left: {low}"
    assert set(verdicts[k] for k in FINDINGS) == {"holds"}


@pytest.mark.slow
def test_the_report_states_every_finding_with_its_margin(nominal, tmp_path):
    _, runs = nominal
    runs.save(tmp_path / "simulate")
    sentences = findings(tmp_path)
    for f in FINDINGS.values():
        sentence = next(s for s in sentences if s.startswith(f"“{f.claim}”"))
        assert "**holds**" in sentence and "margin +" in sentence


@pytest.mark.slow
@pytest.mark.parametrize("scale", [0.9, 1.1])
def test_ten_percent_on_the_imbalance_keeps_every_margin(law, scale):
    # measured: the worst margin is the Campbell one, 0.482 at 0.9 and 0.471 at 1.1 (nominal
    # 0.482); the force margin moves most, 0.78 and 0.64
    e = realistic().si("rotor")["eccentricity"]
    study = realistic(**{"rotor.eccentricity_um": scale * e * 1e6})
    margins, _ = _margins(simulate(study, law))
    low = {k: m for k, m in margins.items() if not m >= MARGIN}
    assert not low, f"at {scale} x the imbalance: {low}"


@pytest.mark.slow
def test_the_bilinear_run_up_converges_to_the_exact_bingham_run_up(nominal, law):
    # at the default kappa = 1e3 the bilinear film's peaks lie within 1 % of the exact run-up
    # (measured 0.09 % at most); the paper rig's check is in tests/test_nonsmooth.py
    study, exact = nominal
    bilinear = simulate(study.with_values({"damper.model": "bilinear", "damper.kappa": 1e3}),
                        law)
    for name, case in exact.items():
        for key in ("peak_amplitude_m", "peak_transmitted_force_N"):
            assert bilinear[name].summary[key] == pytest.approx(case.summary[key], rel=1e-2)
    assert example.KAPPA.value == 1e3
