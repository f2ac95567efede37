"""The paper's findings judged by the amplitude peaks (mrcal.report.findings.finding_numbers), on
synthetic run-ups whose peaks, forces and currents are known by construction: each number against
its closed form, each verdict flipping where its bound is crossed, and the marginal band."""

import numpy as np
import pytest

from mrcal.report import findings

T = np.linspace(0.0, 11.0, 11001)
OMEGA = np.minimum(50.0 + 35.0 * T, 400.0)      # 50 -> 400 rad/s (0.035 per sample), then held
CRITICAL = 200.0
# the rotation angle: the orbits below whirl forward, synchronously
ANGLE = np.concatenate([[0.0], np.cumsum(0.5 * (OMEGA[1:] + OMEGA[:-1]) * np.diff(T))])
BAND = (CRITICAL * (1 - findings.NEAR_CRITICAL), CRITICAL * (1 + findings.NEAR_CRITICAL))


def hump(omega, centre, height, width=20.0, base=0.0):
    return base + height / (1.0 + ((omega - centre) / width) ** 2)


def band_peak(centre, height):
    """The largest value of a hump within the critical band, in closed form."""
    nearest = np.clip(centre, *BAND)
    return float(hump(nearest, centre, height))


def case(orbit, force, current):
    """Output columns with the orbit radius (m), the force into the foundation at B2 (N, all of
    it through the damper) and the current (A) given per sample; B1 carries half the force."""
    angle = ANGLE
    return {"time_s": T, "omega_rad_per_s": OMEGA, "current_A": current,
            "y_m": orbit * np.cos(angle), "z_m": orbit * np.sin(angle),
            "transmitted_force_y_B1_N": 0.5 * force, "transmitted_force_z_B1_N": 0 * force,
            "transmitted_force_y_B2_N": force * np.cos(angle),
            "transmitted_force_z_B2_N": force * np.sin(angle),
            "damper_force_y_B2_N": -force * np.cos(angle),
            "damper_force_z_B2_N": -force * np.sin(angle)}


def window(lo=180.0, hi=300.0, ramp=20.0, low=1.0, high=2.0):
    return np.interp(OMEGA, [0, lo - ramp, lo, hi, hi + ramp, 1e3], [low, low, high, high, low, low])


def rig(low_peak=210.0, high_top_force=150.0, controlled_peak=215.0, controlled_height=6e-5):
    ones = np.ones_like(T)
    low = case(hump(OMEGA, low_peak, 3e-4), hump(OMEGA, low_peak, 100.0, base=20.0), ones)
    # 2 A: a smaller, later orbit peak; its force is smaller near the critical speed and rises
    # to high_top_force at the top-speed hold
    high = case(hump(OMEGA, 260.0, 2e-4), 20.0 + (high_top_force - 20.0) * (OMEGA / 400.0) ** 8,
                2 * ones)
    controlled = case(hump(OMEGA, controlled_peak, controlled_height),
                      hump(OMEGA, low_peak, 100.0, base=20.0), window())
    return {"low": low, "high": high, "controlled": controlled}


def numbers(columns):
    return findings.finding_numbers(columns, None, [CRITICAL, 450.0], 1.0)


def test_the_numbers_are_those_built_in():
    n = numbers(rig())
    # the humps' tops fall up to half a sample (0.0175 rad/s) off the grid (< 1e-6 relative),
    # the band's last sample up to one sample (0.035 rad/s) inside its edge: there the 2 A hump
    # falls by 4.6 % per rad/s, so its band peak is low by up to 1.6e-3, hence rel=2e-3
    assert n["critical_rad_per_s"] == CRITICAL
    assert n["peak_vs_campbell"] == pytest.approx(0.05, abs=0.035 / CRITICAL)
    assert n["peak_amplitude_ratio_high_to_low"] == pytest.approx(2 / 3, rel=1e-5)
    low_top = hump(400.0, 210.0, 100.0, base=20.0)
    assert n["top_speed_force_ratio_high_to_low"] == pytest.approx(150.0 / low_top, rel=1e-9)
    bands = [band_peak(210.0, 3e-4), band_peak(260.0, 2e-4), band_peak(215.0, 6e-5)]
    assert [n["band_peaks_m"][k] for k in ("low", "high", "controlled")] == pytest.approx(
        bands, rel=2e-3)
    rho = (bands[0] - bands[2]) / (bands[0] - bands[1])
    assert n["control_band_share"] == pytest.approx(rho, rel=2e-3)
    assert n["control_band_peak_to_high_peak"] == pytest.approx(6e-5 / 2e-4, rel=1e-3)
    assert n["control_overall_peak_to_low_peak"] == pytest.approx(6e-5 / 3e-4, rel=1e-5)
    assert n["controlled_peak_in_window"] is True
    assert n["force_difference_controlled_vs_low_away"] == pytest.approx(0.0, abs=1e-12)
    # a purely forward orbit: what is left is the leak of the forward whirl through the
    # averaging window (one revolution at the lowest speed, not a whole number of them at the
    # others), measured 3.7 %
    assert n["backward_whirl_share"] < 0.05
    # the damper force at B2 beside the total, near the critical speed and at top speed
    top = n["forces"]["high"]
    assert top["top_speed_damper_B2_N"] == pytest.approx(150.0, rel=1e-9)
    assert top["top_speed_transmitted_N"] == pytest.approx(150.0, rel=1e-9)
    assert n["forces"]["low"]["near_critical_damper_B2_N"] == pytest.approx(120.0, rel=1e-5)
    assert set(findings.verdicts(n).values()) == {"holds"}
    margins = findings.margins(n)
    assert margins["campbell"] == pytest.approx(0.5, abs=2e-3)    # 1 - 0.05 / 0.1
    assert margins["control_band"] == pytest.approx((rho - 0.85) / 0.15, rel=1e-2)
    assert margins["control_band_vs_high"] == pytest.approx((1.15 - 0.3) / 0.15, rel=1e-2)


def test_each_finding_fails_where_it_should():
    assert findings.verdicts(numbers(rig(low_peak=240.0)))["campbell"] == "fails"   # 20 % above
    # the 2 A force at top speed below the 1 A one
    assert findings.verdicts(numbers(rig(high_top_force=15.0)))["force"] == "fails"
    # the controlled case resonates in the band as much as the low-current one
    v = findings.verdicts(numbers(rig(controlled_height=3e-4)))
    assert v["control_band"] == "fails" and v["control_band_vs_high"] == "fails"
    assert v["control_overall"] == "marginal"          # 3e-4 / 3e-4: on the bound


def test_a_margin_within_five_percent_of_the_bound_is_marginal():
    assert findings.verdict(0.049) == findings.verdict(-0.049) == "marginal"
    assert findings.verdict(0.051) == "holds" and findings.verdict(-0.051) == "fails"
    assert findings.verdict(None) is None
    # a peak ratio of 0.997 (the nonlinear run's) leaves 0.3 % of its bound: marginal
    assert findings.verdict(findings.FINDINGS["amplitude"].bound.margin(0.997)) == "marginal"


def test_a_run_up_that_never_nears_the_critical_speed_gives_a_reason():
    n = findings.finding_numbers(rig(), None, [1000.0], 1.0)
    assert n["control_band_share"] is None
    assert "within 15%" in n["control_band_share_reason"]
    v = findings.verdicts(n)
    assert v["control_band"] is None and "within 15%" in v["control_band_reason"]


def test_each_failing_or_marginal_finding_gets_one_sentence_saying_why():
    from mrcal.report.findings import verdict_rows, why_sentences
    n = numbers(rig(high_top_force=15.0, controlled_height=3e-4))
    summary = {"findings": n, "findings_verdicts": findings.verdicts(n),
               "findings_margins": findings.margins(n),
               "cases": {"low": {}, "high": {}, "controlled": {}},
               "scenario": {"cases": {"low": {"label": "1 A"}, "high": {"label": "2 A"}}}}
    why = dict(why_sentences(summary))
    failing = {findings.FINDINGS[k].claim for k, v in summary["findings_verdicts"].items()
               if v in ("fails", "marginal")}
    assert set(why) == failing and len(failing) == 4     # force, two control-band, overall
    force = why[findings.FINDINGS["force"].claim]
    assert "15 N at 2 A" in force and "21 N at 1 A" in force     # from the numbers
    rows = verdict_rows(summary)
    assert [r[1] for r in rows] == [f.claim for f in findings.FINDINGS.values()]
    assert rows[2][0].startswith("✘") and rows[5][0].startswith("≈")
