"""The numbers behind the paper's findings, measured on the run-ups of the three cases.

The stage ``simulate`` computes them into summary.json; the report reads them back from there
(:mod:`mrcal.report.findings.paragraph`). Each number is the measure of one criterion of
:data:`~mrcal.report.findings.criteria.FINDINGS`, from the response measures of
:mod:`dynamics.rotor.response`; a number that cannot be computed is None, with the reason
beside it (``<key>_reason``).
"""

import numpy as np

from dynamics.rotor.response import (away_from_window, damper_force_B2, in_band, orbit_radius,
                                     peak, resonance_speed, top_speed_hold, transmitted_force,
                                     whirl_components)
from mrcal.report.findings.criteria import NEAR_CRITICAL, SETTLE_TIME


class _Missing(Exception):
    """A finding's number that cannot be computed; the message is the reason."""


def _record(numbers, key, compute):
    """``numbers[key] = compute()``, or None with ``numbers[key + "_reason"]``."""
    try:
        numbers[key] = compute()
    except _Missing as why:
        numbers[key], numbers[f"{key}_reason"] = None, str(why)


def _ratio(numerator, denominator, what):
    if not (np.isfinite(numerator) and np.isfinite(denominator)) or denominator <= 0:
        raise _Missing(f"{what} is zero or not finite")
    return float(numerator / denominator)


def _nearest_critical(speed, critical):
    """The forward critical speed nearest to ``speed`` (rad/s)."""
    if not critical.size:
        raise _Missing("the Campbell diagram has no forward critical speed")
    return float(critical[np.abs(critical - speed).argmin()])


def _backward_share(low):
    """Largest backward whirl / largest forward whirl, averaged over one revolution at the
    lowest speed (which the run must last)."""
    t, slowest = low["time_s"], float(np.abs(low["omega_rad_per_s"]).min())
    if not slowest > 0 or 2 * np.pi / slowest > t[-1] - t[0]:
        raise _Missing("the run-up does not last one revolution at its lowest speed, over which "
                       "the whirl components are averaged")
    forward, backward = whirl_components(low, 2 * np.pi / slowest)
    if not forward.size or not forward.max() > 0:
        raise _Missing("the low-current run-up has no forward whirl to compare with")
    return float(backward.max() / forward.max())


def _in_band(columns, critical, band=NEAR_CRITICAL):
    """Samples within ``band`` (relative) of the speed ``critical`` (rad/s); :class:`_Missing`
    when the run-up never runs there."""
    near = in_band(columns, critical, band)
    if not near.any():
        raise _Missing(f"the run-up never runs within {band:.0%} of the critical speed")
    return near


def _band_peaks(low, high, controlled, critical):
    """The largest orbit of each case within the critical band, m."""
    return [float(orbit_radius(c)[_in_band(c, critical)].max()) for c in (low, high, controlled)]


def _band_share(peaks):
    x_low, x_high, x_ctrl = peaks
    if not x_low > x_high:
        raise _Missing("the high current does not reduce the peak within the critical band")
    return float((x_low - x_ctrl) / (x_low - x_high))


def _forces(columns, critical):
    """Largest damper force at B2 and total transmitted force near the critical speed and at the
    top-speed hold, N (the last two where the columns allow)."""
    total = transmitted_force(columns)
    parts = {}
    for where, samples in (("near_critical", lambda: _in_band(columns, critical)),
                           ("top_speed", lambda: top_speed_hold(columns))):
        try:
            chosen = samples()
        except _Missing:
            continue
        parts[f"{where}_transmitted_N"] = float(total[chosen].max())
        if "damper_force_y_B2_N" in columns:
            parts[f"{where}_damper_B2_N"] = float(damper_force_B2(columns)[chosen].max())
    return parts


def finding_numbers(columns, speed, forward_critical, low_current, settle_time=SETTLE_TIME,
                    band=NEAR_CRITICAL):
    """The numbers behind the paper's findings
    (:data:`~mrcal.report.findings.criteria.FINDINGS`), judged by the peaks.

    Parameters
    ----------
    columns : dict
        ``{"low": ..., "high": ..., "controlled": ...}`` output columns of the low-current,
        high-current and controlled cases (SI), in that order of roles whatever the currents.
    speed : speed profile of the run, or None
        For the supplementary 90 degree lag speed
        (:func:`dynamics.rotor.response.resonance_speed`).
    forward_critical : sequence of float
        Forward critical speeds of the Campbell diagram, rad/s.
    low_current : float
        The controlled case's current away from the critical window, A.
    settle_time : float
        Time after a current switch left out of the away-from-window comparison, s.
    band : float
        Relative half-width of the critical band about the forward critical speed nearest to
        the low-current peak (``critical_rad_per_s``).

    Returns
    -------
    dict
        The measure of each finding (``FINDINGS[k].measure``), the band and overall peaks
        they use (m), ``critical_rad_per_s``, the controlled peak's speed and whether its
        current is the raised one there, the damper force at B2 and the total transmitted force
        near the critical speed and at top speed per case (``forces``, N), and the 90 degree lag
        speed of the low-current case with its distance from the critical speed (supplementary,
        ``resonance_speed_rad_per_s``, ``resonance_vs_campbell``); None with a ``_reason``
        where a number cannot be computed.
    """
    low, high, controlled = columns["low"], columns["high"], columns["controlled"]
    critical = np.asarray(forward_critical, dtype=float)
    p_low, p_high, p_ctrl = peak(low), peak(high), peak(controlled)
    numbers = {"peak_amplitude_speed_low_rad_per_s": p_low["peak_amplitude_speed_rad_per_s"]}
    _record(numbers, "critical_rad_per_s", lambda: _nearest_critical(
        p_low["peak_amplitude_speed_rad_per_s"], critical))
    omega_c = numbers["critical_rad_per_s"]
    near = lambda: _known(numbers, "critical_rad_per_s")  # noqa: E731 -- the reason, if none
    _record(numbers, "peak_vs_campbell", lambda: abs(
        p_low["peak_amplitude_speed_rad_per_s"] / near() - 1.0))
    _record(numbers, "peak_amplitude_ratio_high_to_low", lambda: _ratio(
        p_high["peak_amplitude_m"], p_low["peak_amplitude_m"], "the low-current peak orbit"))
    top = [transmitted_force(c)[top_speed_hold(c)].max() for c in (low, high)]
    numbers["top_speed_force_low_N"], numbers["top_speed_force_high_N"] = map(float, top)
    _record(numbers, "top_speed_force_ratio_high_to_low", lambda: _ratio(
        top[1], top[0], "the low-current force at top speed"))
    _record(numbers, "band_peaks_m", lambda: dict(zip(
        ("low", "high", "controlled"), _band_peaks(low, high, controlled, near()))))
    bands = lambda: _known(numbers, "band_peaks_m")  # noqa: E731 -- the reason, if none
    _record(numbers, "control_band_share", lambda: _band_share(
        [bands()[k] for k in ("low", "high", "controlled")]))
    _record(numbers, "control_band_peak_to_high_peak", lambda: _ratio(
        bands()["controlled"], p_high["peak_amplitude_m"], "the high-current peak orbit"))
    _record(numbers, "control_overall_peak_to_low_peak", lambda: _ratio(
        p_ctrl["peak_amplitude_m"], p_low["peak_amplitude_m"], "the low-current peak orbit"))
    numbers["controlled_peak_speed_rad_per_s"] = p_ctrl["peak_amplitude_speed_rad_per_s"]
    i = int(orbit_radius(controlled).argmax())
    numbers["controlled_peak_in_window"] = bool(np.isclose(
        controlled["current_A"][i], controlled["current_A"].max()))
    away = _away_samples(low, controlled, low_current, settle_time)
    numbers["samples_away_from_window"] = int(away.sum())
    _record(numbers, "force_difference_controlled_vs_low_away",
            lambda: _force_difference(low, controlled, away))
    _record(numbers, "backward_whirl_share", lambda: _backward_share(low))
    numbers["forces"] = {role: _forces(c, omega_c) if omega_c else {}
                         for role, c in zip(("low", "high", "controlled"),
                                            (low, high, controlled))}
    _supplementary_lag(numbers, low, speed, omega_c)
    return numbers


def _known(numbers, key):
    """``numbers[key]``, or :class:`_Missing` with the reason it was not computed."""
    if numbers.get(key) is None:
        raise _Missing(numbers.get(f"{key}_reason", f"{key} was not computed"))
    return numbers[key]


def _supplementary_lag(numbers, low, speed, omega_c):
    """The 90 degree lag speed of the low-current orbit and its distance from ``omega_c``."""
    lag = resonance_speed(low, speed) if speed is not None else float("nan")
    if not np.isfinite(lag) or omega_c is None:
        numbers["resonance_speed_rad_per_s"] = numbers["resonance_vs_campbell"] = None
        numbers["resonance_speed_rad_per_s_reason"] = (
            "the orbit lag of the low-current case never passes 90 degrees")
        return
    numbers["resonance_speed_rad_per_s"] = lag
    numbers["resonance_vs_campbell"] = float(abs(lag / omega_c - 1.0))


def _away_samples(low, controlled, low_current, settle_time):
    """Samples away from the control window where the low-current force is significant."""
    if low["time_s"].size != controlled["time_s"].size:
        return np.zeros(0, dtype=bool)
    away = away_from_window(controlled, low_current, settle_time)
    f_low = transmitted_force(low)
    return away & (f_low > 0.1 * f_low.max())


def _force_difference(low, controlled, away):
    if not away.any():
        raise _Missing("the controlled case never runs at the low current away from its window "
                       "with a significant force")
    f_low, f_ctrl = transmitted_force(low)[away], transmitted_force(controlled)[away]
    return float(np.max(np.abs(f_ctrl - f_low) / f_low))
