"""``mrcal simulate`` and ``mrcal campbell`` end to end (quick run-ups on tmp_path)."""

import dataclasses
import json

import numpy as np
import pytest

from dynamics import example
from dynamics.errors import DynamicsError
from dynamics.rotor.integrate import IntegrationFailure, IntegratorSettings, integrate
from dynamics.film.linear_damper import LinearDamper
from dynamics.rotor.profiles import ConstantCurrent, ConstantSpeed
from dynamics.rotor.runup import RunUp
from mrcal.cli import main
from mrcal.io.output import read_csv

COLUMNS = ["time_s", "omega_rad_per_s", "current_A", "y_m", "z_m", "phi_y_rad", "phi_z_rad"] + [
    f"{what}_{b}_{unit}" for b in ("B1", "B2")
    for what, unit in (("journal_y", "m"), ("journal_z", "m"), ("damper_force_y", "N"),
                       ("damper_force_z", "N"), ("transmitted_force_y", "N"),
                       ("transmitted_force_z", "N"))]


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("simulate")
    assert main(["simulate", "--quick", "-q", "--out", str(out)]) == 0
    return out


def test_simulate_writes_every_case_the_summary_and_the_figures(quick_run):
    for case in ("low", "high", "controlled"):
        data = read_csv(quick_run / f"case_{case}.csv")
        assert sorted(data) == sorted(COLUMNS)
        assert all(np.all(np.isfinite(v)) for v in data.values())
        assert data["time_s"][-1] == pytest.approx(0.9)   # --quick: 3.6 s scaled by 0.25
    summary = json.loads((quick_run / "summary.json").read_text())
    assert set(summary["cases"]) == {"low", "high", "controlled"}
    assert summary["critical_speeds"]["forward_rad_per_s"][0] == pytest.approx(198.5, rel=1e-3)
    for case in summary["cases"].values():
        assert case["complete"] and case["peak_amplitude_m"] > 0
        assert 50.0 <= case["peak_amplitude_speed_rad_per_s"] <= 400.0
    for name in ("speed", "current_vs_speed", "overlay", "displacement_low",
                 "displacement_controlled", "transmitted_force_B2_high"):
        assert (quick_run / f"{name}.png").read_bytes()[:4] == b"\x89PNG"


def test_controlled_current_follows_the_speed_table(quick_run):
    data = read_csv(quick_run / "case_controlled.csv")
    window = (data["omega_rad_per_s"] > 170) & (data["omega_rad_per_s"] < 320)
    assert np.all(data["current_A"][window] == 2.0)
    assert np.all(data["current_A"][data["omega_rad_per_s"] < 130] == 1.0)


def test_calibration_file_replaces_the_law(tmp_path):
    calibration = tmp_path / "calibration.json"
    calibration.write_text(json.dumps({"X1": 0.5, "X2": 700.0}))
    out = tmp_path / "out"
    assert main(["simulate", "--quick", "-q", "--out", str(out), "--calibration",
                 str(calibration), "--set", "current.cases=low"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["law"] == {"X1_A_per_T": 0.5, "X2_A_per_T_m": 700.0}
    assert list(summary["cases"]) == ["low"] and "findings" not in summary


def test_film_contact_keeps_the_partial_result_and_fails(tmp_path, capsys):
    # a nearly inviscid, non-MR film cannot stop the undamped resonance of a 0.5 mm imbalance
    # eccentricity (a real squeeze film resists contact with a force growing like 1/h^3)
    out = tmp_path / "contact"
    status = main(["simulate", "--quick", "-q", "--out", str(out), "--set",
                   "rotor.eccentricity_um=500", "--set", "fluid.viscosity_Pa_s=1e-5",
                   "--set", "fluid.k_tau_Pa_per_T2=0", "--set", "current.cases=low"])
    assert status == 1
    message = capsys.readouterr().err
    assert "film" in message and "case_low.csv" in message
    data = read_csv(out / "case_low.csv")
    summary = json.loads((out / "summary.json").read_text())
    assert not summary["cases"]["low"]["complete"] and "error" in summary["cases"]["low"]
    assert 0 < data["time_s"][-1] < 0.9


@pytest.mark.parametrize("setting, key", [
    ("rotor.cage_stiffness_N_per_m=[4e5]", "rotor.cage_stiffness_N_per_m"),
    ("speed.ramp_duration_s=0", "speed.ramp_duration_s"),
    ("current.control_speeds_rad_per_s=[0, 100, 50, 200, 300, 400]",
     "current.control_speeds_rad_per_s"),
    ("damper.p_cavitation_kPa=200", "damper.p_cavitation_kPa"),
])
def test_bad_configuration_names_the_key(tmp_path, capsys, setting, key):
    assert main(["simulate", "--quick", "-q", "--out", str(tmp_path), "--set", setting]) == 2
    assert key in capsys.readouterr().err


def test_campbell_writes_the_diagram(tmp_path):
    assert main(["campbell", "-q", "--out", str(tmp_path)]) == 0
    critical = json.loads((tmp_path / "critical_speeds.json").read_text())
    data = read_csv(tmp_path / "campbell.csv")
    assert data["omega_rad_per_s"][-1] == pytest.approx(600.0)
    # forward branch 1 meets the synchronous line at the first forward critical speed
    w = critical["forward_rad_per_s"][0]
    assert np.interp(w, data["omega_rad_per_s"], data["forward_1_rad_per_s"]) == pytest.approx(
        w, rel=1e-3)
    assert critical["locked_forward_rad_per_s"][0] > 5 * w   # stiff bearings: far above
    assert (tmp_path / "campbell.png").read_bytes()[:4] == b"\x89PNG"


def test_a_crawling_run_is_a_failed_computation_naming_the_budget(tmp_path, capsys):
    # the pure Bingham film sticks from rest: the stiff solver crawls and hits the budget; that
    # is a failed run (exit 1, partial samples kept), not a bad input (exit 2). The whole
    # quick run takes 1854 right-hand sides (issue 21's integrator): 1000 stops it halfway
    status = main(["simulate", "--quick", "-q", "--out", str(tmp_path), "--set",
                   "damper.model=bingham", "--set", "integrator.max_rhs=1000",
                   "--set", "current.cases=high"])
    assert status == 1
    message = capsys.readouterr().err
    assert "integrator.max_rhs" in message and 'damper.model = "bilinear"' in message
    assert "case_high.csv" in message and len(message.strip().splitlines()) == 1
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert not summary["cases"]["high"]["complete"]
    assert summary["cases"]["high"]["rhs_evaluations"] > 1000
    assert read_csv(tmp_path / "case_high.csv")["time_s"][-1] < 0.9


@dataclasses.dataclass(frozen=True)
class BreakingDamper(LinearDamper):
    """A linear damper whose model refuses any journal displacement beyond 1 um, as the MR
    damper refuses a non-finite state (a DynamicsError naming the coordinate)."""

    def force(self, y, z, vy, vz, current=0.0):
        if np.any(np.abs(y) > 1e-6):   # reached a little after the start from rest
            raise DynamicsError("y", "must be finite, got nan (state 0)")
        return super().force(y, z, vy, vz, current)


def test_an_invalid_state_during_integration_is_not_a_bad_input():
    rotor = example.rotor_example()
    damper = BreakingDamper(1000.0)
    system = RunUp(rotor, (damper, damper), ConstantSpeed(200.0), ConstantCurrent(0.0))
    with pytest.raises(IntegrationFailure) as info:
        integrate(system, 0.5, IntegratorSettings(method="RK45"))
    assert info.value.field is None and "state became invalid" in str(info.value)
    assert not info.value.partial.complete and info.value.partial.time[-1] < 0.5


def test_cases_integrated_at_the_same_time_equal_those_integrated_in_turn(monkeypatch):
    # the forked workers run the same arithmetic on the same inputs: equal to the last bit
    import mrcal
    from mrcal.stages import simulate as stage
    study = mrcal.Study.default()
    options = stage.SimulateOptions(quick=True)
    together = stage.simulate(study, options=options)
    assert len(together) == 3
    monkeypatch.setattr(stage, "_integrate_concurrently", lambda *args: {})
    in_turn = stage.simulate(study, options=options)
    for name, case in in_turn.items():
        assert together[name].columns.keys() == case.columns.keys()
        for key, column in case.columns.items():
            np.testing.assert_array_equal(together[name].columns[key], column)
    assert together.summary["findings"] == in_turn.summary["findings"]
