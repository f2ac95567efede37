"""The shipped example reproduces the paper's findings (section 5), judged by the peaks.

The three run-ups take ~15 s together, so they are run once per module. The convergence checks
(tolerances tenfold tighter, kappa tenfold larger) need three more runs each and are marked slow;
benchmarks/bench_rotor.py prints the same numbers.
"""

import numpy as np
import pytest

from dynamics import example
from dynamics.rotor import response
from dynamics.rotor.campbell import campbell
from dynamics.rotor.integrate import IntegratorSettings, integrate, outputs
from dynamics.rotor.runup import RunUp
from mrcal.report import findings

SETTINGS = IntegratorSettings(method="LSODA", rtol=example.RTOL.value, atol=example.ATOL.value,
                              record_interval=example.RECORD.value,
                              max_step=example.MAX_STEP.value)


def run_cases(settings=SETTINGS, kappa=None):
    rotor, damper = example.rotor_example(), example.damper_example(kappa=kappa)
    speed = example.speed_example()
    columns = {}
    for name, current in example.current_cases().items():
        system = RunUp(rotor, (damper, damper), speed, current)
        columns[name] = outputs(system, integrate(system, example.end_time_example(), settings))
    return columns


@pytest.fixture(scope="module")
def cases():
    return run_cases()


@pytest.fixture(scope="module")
def numbers(cases):
    critical = campbell(example.rotor_example(), np.linspace(0, 600, 601)).forward_critical
    return findings.finding_numbers(cases, example.speed_example(), critical,
                                    example.CURRENT["low"].value)


def test_example_values_are_documented():
    for table in (example.ROTOR, example.DAMPER, example.FLUID, example.SPEED, example.CURRENT):
        for name, value in table.items():
            assert value.source in ("paper", "assumed") and len(value.reason) > 10, name
    assert example.DAMPER["clearance"].source == "assumed"


def test_the_rotor_passes_a_forward_critical_speed_near_the_campbell_prediction(numbers):
    # supplementary: 90 degrees of phase lag in the 1 A case, against the Campbell forward
    # critical speed (measured 1.4 %)
    assert numbers["resonance_vs_campbell"] < 0.10
    ramp = example.speed_example()
    assert ramp.omega_start < numbers["resonance_speed_rad_per_s"] < ramp.omega_end


def test_the_campbell_finding_is_judged_by_the_peak_speed(cases, numbers):
    # the largest 1 A orbit comes after the critical speed (damping and the sweep rate push it
    # up, 234 against 198 rad/s): on the paper rig this finding fails by the peak (a
    # reproduction: no margin asked), while its lag passes 90 degrees at the critical speed
    peak_speed = response.peak(cases["low"])["peak_amplitude_speed_rad_per_s"]
    assert numbers["peak_amplitude_speed_low_rad_per_s"] == peak_speed
    critical = numbers["critical_rad_per_s"]
    assert numbers["peak_vs_campbell"] == pytest.approx(abs(peak_speed - critical) / critical)
    assert critical < peak_speed < example.speed_example().omega_end
    assert findings.verdicts(numbers)["campbell"] == "fails"


def test_2A_gives_a_smaller_peak_and_a_larger_force_at_top_speed(numbers):
    # measured 0.761 and 1.169 (the 1.17)
    assert numbers["peak_amplitude_ratio_high_to_low"] < 1.0
    assert numbers["top_speed_force_ratio_high_to_low"] > 1.0
    # the damper force at B2 alone beside the total, near the critical speed and at top speed
    forces = numbers["forces"]
    assert all(f[k] > 0 for f in forces.values() for k in (
        "near_critical_damper_B2_N", "near_critical_transmitted_N", "top_speed_damper_B2_N",
        "top_speed_transmitted_N"))
    # the figures: at top speed the 2 A damper force at B2 exceeds the 1 A one by more
    # than the total does (1.30 against 1.17)
    assert forces["high"]["top_speed_damper_B2_N"] > forces["low"]["top_speed_damper_B2_N"]


def test_controlled_current_keeps_the_2A_band_peak_and_the_1A_force(numbers):
    # in the band the controlled case runs at 2 A: its band peak is the 2 A one (rho = 1 to
    # the integrator's tolerance, measured 1 - 6e-7)
    assert numbers["control_band_share"] == pytest.approx(1.0, abs=1e-3)
    assert numbers["force_difference_controlled_vs_low_away"] < 0.10
    assert numbers["samples_away_from_window"] > 1000   # both sides of the window are compared


def test_every_finding_but_the_campbell_one_holds_on_the_paper_rig(numbers):
    verdicts = findings.verdicts(numbers)
    assert set(verdicts) == set(findings.FINDINGS)
    assert {k for k, v in verdicts.items() if v != "holds"} == {"campbell"}


def test_the_films_stay_open_and_the_backward_critical_speed_is_not_excited(cases):
    # orbit well inside the 1 mm clearance; the lag passes 90 degrees once, at the forward
    # critical speed, not a second time at the backward one (263 rad/s): no resonance there
    clearance = example.DAMPER["clearance"].value
    speed = example.speed_example()
    for col in cases.values():
        assert response.orbit_radius(col).max() < 0.5 * clearance
    lag = response.phase_lag(cases["low"], speed)
    radius = response.orbit_radius(cases["low"])
    large = radius[1:] > 0.2 * radius.max()   # below that the film sticks and the lag is noise
    assert np.count_nonzero(large & (lag[1:] >= np.pi / 2) & (lag[:-1] < np.pi / 2)) == 1
    assert lag[-1] > 0.75 * np.pi   # well past the critical speed: towards anti-phase


def _peaks(columns):
    return np.array([response.peak(c)["peak_amplitude_m"] for c in columns.values()])


@pytest.mark.slow
def test_peaks_change_less_than_2_percent_with_tenfold_tighter_tolerances(cases):
    tight = run_cases(SETTINGS.tightened(10.0))
    np.testing.assert_allclose(_peaks(tight), _peaks(cases), rtol=0.02)


@pytest.mark.slow
def test_peaks_change_less_than_2_percent_with_tenfold_kappa(cases):
    stiffer = run_cases(kappa=10.0 * example.KAPPA.value)
    np.testing.assert_allclose(_peaks(stiffer), _peaks(cases), rtol=0.02)
