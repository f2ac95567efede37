"""The documented example of the paper's section 5: rotor, dampers, speed ramp and currents.

The paper gives only the speeds (50 rad/s, a sine ramp to 400 rad/s), the currents (1 A, 2 A and a
controlled current) and the magnetic data; every other number below is our assumption, stated with
its reason beside the value (``Value.reason``). The configuration schema (mrcal/schema/dynamics.py)
takes its defaults from here, so the example and ``mrcal simulate`` cannot drift apart.

What drives the findings (see :func:`findings` and tests/test_example.py):

- The yield force of the films against the imbalance force at the critical speed,
  m e_T omega_c^2 = 160 N. The yield force is set by k_tau, B(c, I)^2 from the law, and the film
  size R L^2 / c. At 1 A (about a quarter of the 2 A value) the films yield from about 70 rad/s
  and the rotor resonates on its cage springs. At 2 A they stick up to about 140 rad/s and then
  damp the passage like dry friction: the hump is lower and later. The rate-independent yield
  force also adds to the force into the housing at top speed, so the 2 A peak force (at
  400 rad/s) exceeds the 1 A one (just past the critical speed).
- The Newtonian film damping, eta R L^3 / c^3 against 2 m omega_c (a damping ratio of about
  0.25). It bounds the 1 A resonance, so that its spring force stays below the 2 A force at top
  speed. It is the reason for the 1 mm clearance.
- The cage stiffness and the mass, which put the forward critical speed (198 rad/s) mid-ramp, at
  half the top speed: the imbalance force at 400 rad/s is four times that at the critical speed.
- The 2 A window of the controlled current (160-330 rad/s). It must last until the 1 A orbit
  has come down to within 15 % of the 2 A peak.
"""

import dataclasses

import numpy as np

from dynamics.defaults import (ATOL, KAPPA, MAX_RHS, MAX_STEP, METHOD, RECORD, RTOL,  # noqa: F401
                               Value)
from dynamics.errors import DynamicsError
from dynamics.film.yield_stress import mrf_132dg
from dynamics.rotor.profiles import ConstantCurrent, CurrentVsSpeed, SineRamp
from dynamics.rotor.rigid import RigidRotor


ROTOR = {
    "mass": Value(20.0, "a shaft with two discs of a laboratory rig, 20 kg"),
    "diametral_inertia": Value(0.4, "about a diameter through the centre of gravity: "
                               "radius of gyration 0.14 m, a rotor about 0.45 m long"),
    "axial_inertia": Value(0.2, "polar: discs of about 0.2 m radius; half of J_D, so "
                           "the forward conical critical speed (453 rad/s) lies above the ramp"),
    "eccentricity": Value(2.0e-4, "imbalance eccentricity 0.2 mm (m e_T = 4 g m, a test "
                          "imbalance mass; ISO G80 at 400 rad/s), so the imbalance force at the "
                          "critical speed (160 N) exceeds the 2 A yield force of the films"),
    "support_positions": Value((-0.20, 0.25), "B1 and B2 from the centre of gravity: the "
                               "centre of gravity is off-centre so the modes couple"),
    "cage_stiffness": Value((4.0e5, 4.0e5), "radial stiffness of each cage spring: puts "
                            "the forward critical speed at 198 rad/s, mid-ramp"),
    "bearing_stiffness": Value(5.0e7, "radial stiffness of each ball bearing with its housing "
                               "(a 6206-size bearing is ~1e8 N/m); used only for the "
                               "locked-damper bound of the Campbell diagram"),
}

DAMPER = {
    "radius": Value(0.035, "inner ring radius R: the magnetic model's ring_radius"),
    "length": Value(0.030, "film length L: the magnetic model's damper_length (L/2R = 0.43)"),
    "clearance": Value(0.0010, "radial clearance c: NOT the magnetic model's nominal 2.5 mm "
                       "but inside its calibrated range 0.25-4.75 mm; the Newtonian film damping "
                       "goes as 1/c^3, and at 2.5 mm it would be 16 times smaller (about "
                       "60 N s/m), too little to bound the 1 A resonance"),
    "p_ambient": Value(1.0e5, "pressure at both film ends: atmospheric (absolute)"),
    "min_film": Value(1.0e-5, "thinnest film before the run stops as contact: 10 um, about "
                      "the size of the largest carbonyl-iron particles of an MR fluid"),
    "p_cavitation": Value(3.0e3, "pressure in the cavitated film (absolute): gas release in "
                          "an oil-based fluid"),
}

COMPARISON_INDUCTION_T = 1.0
"""Induction at which the example fluid is compared with a commercial one, T: the paper's law
gives about 1 T per ampere in the 1 mm film, so the films see about 1 T at 1 A."""


def commercial_k_tau(b=COMPARISON_INDUCTION_T):
    """The k_tau (Pa/T^2) that gives the built-in commercial fluid's yield stress at ``b`` (T):
    tau_y(b) / b^2 of LORD MRF-132DG (dynamics.film.yield_stress, its source named there).
    The one figure every statement of how weak the example fluid is comes from."""
    return float(mrf_132dg().tau_y(b)) / b ** 2


def weaker_than_commercial(k_tau, b=COMPARISON_INDUCTION_T):
    """How many times a fluid of ``k_tau`` (Pa/T^2) falls short of the commercial one at
    ``b`` (T) in yield stress."""
    return commercial_k_tau(b) / k_tau


FLUID = {
    "viscosity": Value(0.33, "plastic viscosity of the MR fluid (MRF-140CG: 0.28 Pa s at "
                       "40 C): with c = 1 mm, about 1000 N s/m per film, a damping ratio of 0.25"),
    "k_tau": Value(150.0, "tau_y = k_tau B^2: a very weak MR fluid (tau_y = 0.15 kPa at "
                   f"1 T, {weaker_than_commercial(150.0):.0f} times less than LORD MRF-132DG's "
                   f"{commercial_k_tau() * 1e-3:.1f} kPa there). With the paper's law (B = 1 T per "
                   "ampere at 1 mm, no saturation) a commercial fluid locks the films at 1 A far "
                   "beyond this rig's imbalance forces; this value puts the 2 A yield force of "
                   "both films (about 80 N) at half the imbalance force at the critical speed, "
                   "the regime of the paper's findings"),
}

SPEED = {
    "omega_start": Value(50.0, "speed before the ramp", source="paper"),
    "omega_end": Value(400.0, "speed after the ramp", source="paper"),
    "ramp_start": Value(0.3, "time at which the ramp starts: the 50 rad/s response settles"),
    "ramp_duration": Value(3.0, "length of the sine ramp (peak acceleration 183 rad/s^2)"),
    "end_time": Value(3.6, "end of the simulation: 0.3 s at 400 rad/s after the ramp"),
}

CURRENT = {
    "low": Value(1.0, "current of the first case", source="paper"),
    "high": Value(2.0, "current of the second case (the coil's maximum)", source="paper"),
    "control_speeds": Value((0.0, 140.0, 160.0, 330.0, 370.0, 1000.0),
                            "speeds of the controlled-current table: 2 A from 160 to "
                            "330 rad/s, where the 1 A orbit exceeds its value at 400 rad/s; "
                            "ramped over 20-40 rad/s so the switch excites no transient"),
    "control_currents": Value((1.0, 1.0, 2.0, 2.0, 1.0, 1.0),
                              "currents of the controlled-current table (paper fig. 17: "
                              "raised only while passing the critical speed)"),
}


def values(table):
    """``{name: SI value}`` of one table of the example."""
    return {name: v.value for name, v in table.items()}


def rotor_example():
    """The example rotor (every value assumed, see :data:`ROTOR`)."""
    fields = {f.name for f in dataclasses.fields(RigidRotor)}
    return RigidRotor(**{k: v for k, v in values(ROTOR).items() if k in fields})


def speed_example(time_scale=1.0):
    """The paper's speed profile 50 -> 400 rad/s; ``time_scale`` < 1 shortens it (quick runs)."""
    if not time_scale > 0:
        raise DynamicsError("time_scale", f"must be positive, got {time_scale!r}")
    s = values(SPEED)
    return SineRamp(s["omega_start"], s["omega_end"], s["ramp_start"] * time_scale,
                    s["ramp_duration"] * time_scale)


def end_time_example(time_scale=1.0):
    """End time of the example simulation, s."""
    return SPEED["end_time"].value * time_scale


def current_cases():
    """The three cases of the paper: ``{"1A": ..., "2A": ..., "controlled": ...}`` profiles."""
    c = values(CURRENT)
    return {
        "1A": ConstantCurrent(c["low"]),
        "2A": ConstantCurrent(c["high"]),
        "controlled": CurrentVsSpeed(c["control_speeds"], c["control_currents"]),
    }


# numerical choices of the example run (source "choice"): KAPPA, METHOD, RTOL, ATOL, RECORD,
# MAX_RHS, MAX_STEP live in dynamics/defaults.py, shared with the library's defaults


def damper_example(law=None, model="bilinear", kappa=None):
    """The example's MR damper at both supports.

    Parameters
    ----------
    law : InductionLaw, optional
        B(h, I); default the paper's constants.
    model : str
        Rheology name, a key of :data:`dynamics.film.rheology.RHEOLOGIES` ("bilinear" or
        "bingham").
    kappa : float, optional
        Viscosity ratio of the bilinear core (-); default :data:`dynamics.defaults.KAPPA`.

    Returns
    -------
    ShortMRDamper
    """
    from dynamics.film.damper import ShortMRDamper
    from dynamics.film.law import InductionLaw
    from dynamics.film.rheology import rheology

    fields = {f.name for f in dataclasses.fields(ShortMRDamper)}
    geometry = {k: v for k, v in values(DAMPER).items() if k in fields}
    return ShortMRDamper(**geometry, **values(FLUID),
                         law=InductionLaw.paper() if law is None else law,
                         rheology=rheology(model, KAPPA.value if kappa is None else kappa))


# --------------------------------------------------------------------------- response measures


def orbit_radius(columns):
    """Radius of the rotor-centre orbit sqrt(y^2 + z^2) at every sample, m."""
    return np.hypot(columns["y_m"], columns["z_m"])


def transmitted_force(columns):
    """Largest magnitude over the supports of the force into the foundation, per sample, N."""
    names = sorted({k[len("transmitted_force_y_"):-2] for k in columns
                    if k.startswith("transmitted_force_y_")})
    return np.max([np.hypot(columns[f"transmitted_force_y_{b}_N"],
                            columns[f"transmitted_force_z_{b}_N"]) for b in names], axis=0)


def phase_lag(columns, speed):
    """Lag of the orbit behind the imbalance, rad, unwrapped: 0 well below a critical speed,
    pi/2 at it, pi well above (forward synchronous whirl)."""
    angle = speed.angle_at(columns["time_s"])
    relative = (columns["y_m"] + 1j * columns["z_m"]) * np.exp(-1j * angle)
    return np.unwrap(-np.angle(relative))


def resonance_speed(columns, speed, floor=0.2):
    """Speed at which the phase lag first passes pi/2 while the orbit exceeds ``floor`` times its
    peak, rad/s; NaN if it never does.

    Passing 90 degrees of lag is the usual run-up identification of a critical speed (beside
    the peak amplitude): unlike the peak, it is not pushed above the natural frequency by
    damping, and it moves little with the sweep rate.
    """
    lag = phase_lag(columns, speed)
    radius = orbit_radius(columns)
    large = radius > floor * radius.max()
    i = np.flatnonzero(large[1:] & (lag[1:] >= np.pi / 2) & (lag[:-1] < np.pi / 2))
    return float(columns["omega_rad_per_s"][i[0] + 1]) if i.size else float("nan")


def peak(columns):
    """Peak orbit radius (m), the speed there (rad/s), peak transmitted force (N) and its speed."""
    radius, force = orbit_radius(columns), transmitted_force(columns)
    i, j = int(radius.argmax()), int(force.argmax())
    omega = columns["omega_rad_per_s"]
    return {"peak_amplitude_m": float(radius[i]), "peak_amplitude_speed_rad_per_s": float(omega[i]),
            "peak_transmitted_force_N": float(force[j]),
            "peak_force_speed_rad_per_s": float(omega[j])}


def away_from_window(columns, low_current, settle_time):
    """Samples where the controlled current is ``low_current`` (A) and has been so for at
    least ``settle_time`` (s): the transients of the switch have died out there."""
    low = np.isclose(columns["current_A"], low_current)
    t = columns["time_s"]
    switches = t[1:][low[1:] & ~low[:-1]]
    settled = np.ones_like(low)
    for ts in switches:
        settled &= ~((t >= ts) & (t < ts + settle_time))
    return low & settled


# The bounds of the paper's findings (the criteria), one source for the verdicts and the
# report's sentences: Campbell distance, controlled peak against the high-current one, and the
# controlled force against the low-current one away from the window (relative).
BOUNDS = {"campbell": 0.10, "controlled_peak": 0.15, "controlled_force": 0.10}


class _Missing(Exception):
    """A finding's number that cannot be computed; the message is the reason."""


def _relative_to_nearest(speed, critical):
    """The forward critical speed nearest to ``speed`` (rad/s) and their relative distance."""
    if not np.isfinite(speed):
        raise _Missing("the speed was not reached in the run-up")
    if not critical.size:
        raise _Missing("the Campbell diagram has no forward critical speed")
    nearest = critical[np.abs(critical - speed).argmin()]
    return float(nearest), float(abs(speed - nearest) / nearest)


def _ratio(numerator, denominator, what):
    if not (np.isfinite(numerator) and np.isfinite(denominator)) or denominator <= 0:
        raise _Missing(f"{what} is zero or not finite")
    return float(numerator / denominator)


def _record(numbers, key, compute):
    """``numbers[key] = compute()``, or None with ``numbers[key + "_reason"]``."""
    try:
        numbers[key] = compute()
    except _Missing as why:
        numbers[key], numbers[f"{key}_reason"] = None, str(why)


def findings(columns, speed, forward_critical, low_current, settle_time=0.1):
    """The numbers behind the paper's four findings, from the three cases' output columns.

    Parameters
    ----------
    columns : dict
        ``{"1A": ..., "2A": ..., "controlled": ...}`` output columns of the low-current,
        high-current and controlled cases (SI), in that order of roles whatever the currents.
    speed : speed profile of the run
    forward_critical : sequence of float
        Forward critical speeds of the Campbell diagram, rad/s.
    low_current : float
        The controlled case's current away from the critical window, A.
    settle_time : float
        Time after a current switch left out of the comparison with the low-current case, s:
        five time constants 1 / (zeta omega_c) of the switch transient (zeta ~ 0.25, 200 rad/s).

    Returns
    -------
    dict
        ``resonance_speed_rad_per_s`` (90 degrees of lag in the low-current case) and its
        relative distance to the nearest forward critical speed; the same for the speed of the
        largest low-current orbit (``peak_amplitude_speed_low_rad_per_s``, ``peak_vs_campbell``);
        peak ratios high / low and controlled / high; the largest relative difference of the
        transmitted force between the controlled and the low-current case away from the window
        (where the low-current force exceeds 10 % of its peak).
    """
    low, high, controlled = columns["1A"], columns["2A"], columns["controlled"]
    critical = np.asarray(forward_critical, dtype=float)
    p_low, p_high, p_ctrl = peak(low), peak(high), peak(controlled)
    numbers = {"resonance_speed_rad_per_s": resonance_speed(low, speed)}
    if not np.isfinite(numbers["resonance_speed_rad_per_s"]):
        numbers["resonance_speed_rad_per_s"] = None
        numbers["resonance_speed_rad_per_s_reason"] = ("the orbit lag of the low-current case "
                                                       "never passes 90 degrees")
    resonance = numbers["resonance_speed_rad_per_s"]
    _record(numbers, "nearest_forward_critical_rad_per_s",
            lambda: _relative_to_nearest(_given(resonance), critical)[0])
    _record(numbers, "resonance_vs_campbell",
            lambda: _relative_to_nearest(_given(resonance), critical)[1])
    numbers["peak_amplitude_speed_low_rad_per_s"] = p_low["peak_amplitude_speed_rad_per_s"]
    _record(numbers, "peak_vs_campbell", lambda: _relative_to_nearest(
        p_low["peak_amplitude_speed_rad_per_s"], critical)[1])
    _record(numbers, "peak_amplitude_ratio_high_to_low", lambda: _ratio(
        p_high["peak_amplitude_m"], p_low["peak_amplitude_m"], "the low-current peak orbit"))
    _record(numbers, "peak_force_ratio_high_to_low", lambda: _ratio(
        p_high["peak_transmitted_force_N"], p_low["peak_transmitted_force_N"],
        "the low-current peak force"))
    _record(numbers, "peak_amplitude_ratio_controlled_to_high", lambda: _ratio(
        p_ctrl["peak_amplitude_m"], p_high["peak_amplitude_m"], "the high-current peak orbit"))
    away = _away_samples(low, controlled, low_current, settle_time)
    numbers["samples_away_from_window"] = int(away.sum())
    _record(numbers, "force_difference_controlled_vs_low_away",
            lambda: _force_difference(low, controlled, away))
    return numbers


def _given(value):
    if value is None:
        raise _Missing("the low-current case shows no resonance (no 90 degree lag)")
    return value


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


def _holds(value, criterion):
    return None if value is None else bool(criterion(value))


# each verdict and the number of :func:`findings` it judges
CRITERIA = {
    "forward_critical_passed_within_10_percent": "resonance_vs_campbell",
    "high_current_smaller_peak_amplitude": "peak_amplitude_ratio_high_to_low",
    "high_current_larger_peak_transmitted_force": "peak_force_ratio_high_to_low",
    "controlled_peak_within_15_percent_of_high": "peak_amplitude_ratio_controlled_to_high",
    "controlled_force_matches_low_away_within_10_percent":
        "force_difference_controlled_vs_low_away",
}


# each verdict's criterion, for a reader
CRITERIA_TEXT = {
    "forward_critical_passed_within_10_percent":
        f"the low-current orbit lag passes 90° within {100 * BOUNDS['campbell']:g} % of a "
        "forward critical speed of the Campbell diagram",
    "high_current_smaller_peak_amplitude": "peak orbit at the high current / at the low < 1",
    "high_current_larger_peak_transmitted_force":
        "peak transmitted force at the high current / at the low > 1",
    "controlled_peak_within_15_percent_of_high":
        f"controlled peak orbit / high-current peak within 1 ± {BOUNDS['controlled_peak']:g}",
    "controlled_force_matches_low_away_within_10_percent":
        "away from the control window, the controlled force differs from the low-current one by "
        f"less than {100 * BOUNDS['controlled_force']:g} % (where the latter exceeds 10 % of its "
        "peak)",
}


def findings_hold(numbers):
    """Whether each of the paper's findings holds by the criteria of :data:`BOUNDS` (see
    :func:`findings`); None where its number could not be computed, with ``<flag>_reason``."""
    b = BOUNDS
    tests = {
        "forward_critical_passed_within_10_percent": lambda v: v < b["campbell"],
        "high_current_smaller_peak_amplitude": lambda v: v < 1.0,
        "high_current_larger_peak_transmitted_force": lambda v: v > 1.0,
        "controlled_peak_within_15_percent_of_high": lambda v: abs(v - 1.0) < b["controlled_peak"],
        "controlled_force_matches_low_away_within_10_percent":
            lambda v: v < b["controlled_force"],
    }
    holds = {}
    for flag, criterion in tests.items():
        key = CRITERIA[flag]
        holds[flag] = _holds(numbers[key], criterion)
        if holds[flag] is None:
            holds[f"{flag}_reason"] = numbers.get(f"{key}_reason", f"{key} was not computed")
    return holds


# --------------------------------------------------------------------------- by the amplitude peak
# The findings judged by the peaks rather than by the 90 degree lag (issue 12): a separate set of
# numbers, so that those of :func:`findings` (and the default rig's golden values) do not move.

NEAR_CRITICAL = 0.15
"""Half-width of the band about the forward critical speed in which the peak transmitted forces
of the high- and low-current cases are compared (relative)."""


def _window_peak(controlled):
    """Speed of the controlled case's largest orbit (rad/s) and whether it lies inside the
    control window: where the current is at its raised (largest) value, not on the ramps."""
    i = int(orbit_radius(controlled).argmax())
    current = controlled["current_A"]
    return float(controlled["omega_rad_per_s"][i]), bool(np.isclose(current[i], current.max()))


def _near_critical_force(columns, critical, band):
    """Largest transmitted force (N) at speeds within ``band`` (relative) of ``critical``."""
    omega = columns["omega_rad_per_s"]
    near = np.abs(omega / critical - 1.0) <= band
    if not near.any():
        raise _Missing(f"the run-up never runs within {band:.0%} of the critical speed")
    return float(transmitted_force(columns)[near].max())


def findings_by_peak(columns, speed, forward_critical, low_current, settle_time=0.1,
                     band=NEAR_CRITICAL):
    """The numbers behind the paper's findings judged by the amplitude peaks.

    Parameters as in :func:`findings`; ``band`` is the relative half-width about the forward
    critical speed nearest to the low-current peak in which peak forces are compared.

    Returns
    -------
    dict
        ``peak_vs_campbell`` (relative distance of the low-current peak's speed to the nearest
        forward critical speed ``critical_rad_per_s``), ``peak_amplitude_ratio_high_to_low``,
        ``near_critical_force_ratio_high_to_low`` (largest transmitted forces within ``band`` of
        the critical speed), ``controlled_peak_speed_rad_per_s`` and
        ``controlled_peak_in_window`` (its current there is the raised one, not on a ramp),
        ``peak_amplitude_ratio_controlled_to_high`` and
        ``force_difference_controlled_vs_low_away`` (as in :func:`findings`); None with a
        ``_reason`` where a number cannot be computed.
    """
    low, high, controlled = columns["1A"], columns["2A"], columns["controlled"]
    critical = np.asarray(forward_critical, dtype=float)
    p_low, p_high, p_ctrl = peak(low), peak(high), peak(controlled)
    numbers = {}
    _record(numbers, "critical_rad_per_s", lambda: _relative_to_nearest(
        p_low["peak_amplitude_speed_rad_per_s"], critical)[0])
    _record(numbers, "peak_vs_campbell", lambda: _relative_to_nearest(
        p_low["peak_amplitude_speed_rad_per_s"], critical)[1])
    _record(numbers, "peak_amplitude_ratio_high_to_low", lambda: _ratio(
        p_high["peak_amplitude_m"], p_low["peak_amplitude_m"], "the low-current peak orbit"))
    _record(numbers, "near_critical_force_ratio_high_to_low", lambda: _ratio(
        _near_critical_force(high, _given_critical(numbers), band),
        _near_critical_force(low, _given_critical(numbers), band),
        "the low-current force near the critical speed"))
    speed_ctrl, inside = _window_peak(controlled)
    numbers["controlled_peak_speed_rad_per_s"] = speed_ctrl
    numbers["controlled_peak_in_window"] = inside
    _record(numbers, "peak_amplitude_ratio_controlled_to_high", lambda: _ratio(
        p_ctrl["peak_amplitude_m"], p_high["peak_amplitude_m"], "the high-current peak orbit"))
    away = _away_samples(low, controlled, low_current, settle_time)
    _record(numbers, "force_difference_controlled_vs_low_away",
            lambda: _force_difference(low, controlled, away))
    return numbers


def _given_critical(numbers):
    if numbers.get("critical_rad_per_s") is None:
        raise _Missing("no forward critical speed near the low-current peak")
    return numbers["critical_rad_per_s"]


def findings_by_peak_hold(numbers):
    """Whether each finding holds by the peaks (see :func:`findings_by_peak`), None where its
    number could not be computed."""
    b = BOUNDS
    ratio = numbers["peak_amplitude_ratio_controlled_to_high"]
    return {
        "low_current_peak_within_10_percent_of_campbell":
            _holds(numbers["peak_vs_campbell"], lambda v: v < b["campbell"]),
        "high_current_smaller_peak_amplitude":
            _holds(numbers["peak_amplitude_ratio_high_to_low"], lambda v: v < 1.0),
        "high_current_larger_force_near_critical":
            _holds(numbers["near_critical_force_ratio_high_to_low"], lambda v: v > 1.0),
        "controlled_peak_in_window_within_15_percent_of_high":
            None if ratio is None else bool(numbers["controlled_peak_in_window"]
                                            and abs(ratio - 1.0) < b["controlled_peak"]),
        "controlled_force_matches_low_away_within_10_percent":
            _holds(numbers["force_difference_controlled_vs_low_away"],
                   lambda v: v < b["controlled_force"]),
    }


def findings_by_peak_margins(numbers):
    """The share of each bound left by the numbers of :func:`findings_by_peak` (1: the whole
    bound, 0: on it, < 0: failed); for the two ratios against 1, their distance from 1."""
    b = BOUNDS

    def share(value, bound):
        return None if value is None else float(1.0 - value / bound)
    ratio = numbers["peak_amplitude_ratio_controlled_to_high"]
    return {
        "low_current_peak_within_10_percent_of_campbell":
            share(numbers["peak_vs_campbell"], b["campbell"]),
        "high_current_smaller_peak_amplitude":
            None if numbers["peak_amplitude_ratio_high_to_low"] is None
            else float(1.0 - numbers["peak_amplitude_ratio_high_to_low"]),
        "high_current_larger_force_near_critical":
            None if numbers["near_critical_force_ratio_high_to_low"] is None
            else float(numbers["near_critical_force_ratio_high_to_low"] - 1.0),
        "controlled_peak_in_window_within_15_percent_of_high":
            None if ratio is None else share(abs(ratio - 1.0), b["controlled_peak"]),
        "controlled_force_matches_low_away_within_10_percent":
            share(numbers["force_difference_controlled_vs_low_away"], b["controlled_force"]),
    }
