"""The documented example of the paper's section 5: rotor, dampers, speed ramp and currents.

The paper gives only the speeds (50 rad/s, a sine ramp to 400 rad/s), the currents (1 A, 2 A and a
controlled current) and the magnetic data; every other number below is our assumption, stated with
its reason beside the value (``Value.reason``). The configuration schema (mrcal/schema/dynamics.py)
takes its defaults from here, so the example and ``mrcal simulate`` cannot drift apart.

What drives the findings (:data:`FINDINGS`, judged by :func:`findings`; tests/test_example.py):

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
- The 2 A window of the controlled current (160-330 rad/s). It covers the critical band
  (+-15 % of 198 rad/s) in which the control findings compare the peaks (:data:`FINDINGS`).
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
    from dynamics.film.yield_stress import QuadraticYieldStress

    fields = {f.name for f in dataclasses.fields(ShortMRDamper)}
    geometry = {k: v for k, v in values(DAMPER).items() if k in fields}
    fluid = values(FLUID)
    return ShortMRDamper(**geometry, viscosity=fluid["viscosity"],
                         yield_stress=QuadraticYieldStress(fluid["k_tau"]),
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


# --------------------------------------------------------------------------- the findings
# The paper's findings, each judged by one measure against one bound (issue 21's table). The
# amplitude peak decides them; the 90 degree lag of the low-current orbit (resonance_speed) is
# reported beside the Campbell finding as a supplementary number, not as a second verdict.

NEAR_CRITICAL = 0.15
"""Half-width of the critical band about the forward critical speed, relative: within it a held
rotor transmits about m e omega^2 (it grows by only 1.15^2 = 1.32 across the band), so the
force finding is judged at the top-speed hold instead, and the control findings compare peaks
inside it."""

MARGINAL = 0.05
"""A finding whose margin lies within +-5 % of its bound is *marginal*: neither holds nor fails."""

SETTLE_TIME = 0.1
"""Time after a current switch left out of the controlled/low-current force comparison, s: five
time constants 1 / (zeta omega_c) of the switch transient (zeta ~ 0.25, 200 rad/s)."""


@dataclasses.dataclass(frozen=True)
class Bound:
    """The bound of one finding: its measure must lie below (or, ``above``, over) ``limit``.

    The margin is the share of the bound left, (limit - measure) / scale (below) or
    (measure - limit) / scale (above): 1 the whole bound, 0 on it, < 0 failed. ``scale`` is the
    limit itself for a ratio or a share, and the tolerance |limit - 1| for a bound that is a
    tolerance about 1 (the two control-band findings, 15 %).
    """

    limit: float
    above: bool = False
    scale: float = None

    def margin(self, value):
        """The share of the bound left by ``value`` (None stays None)."""
        if value is None:
            return None
        scale = abs(self.limit) if self.scale is None else self.scale
        return float(((value - self.limit) if self.above else (self.limit - value)) / scale)

    def text(self):
        return f"{'>' if self.above else '<'} {self.limit:g}"


@dataclasses.dataclass(frozen=True)
class Finding:
    """One of the paper's findings: the claim, the number of :func:`findings` that measures it
    (``measure``, described by ``measure_text``) and its :class:`Bound`."""

    key: str
    claim: str
    measure: str
    measure_text: str
    bound: Bound


FINDINGS = {f.key: f for f in (
    Finding("campbell", "The forward critical speed is passed where the Campbell diagram "
            "predicts", "peak_vs_campbell", "distance of the low-current peak speed from the "
            "forward critical speed (relative)", Bound(0.10)),
    Finding("amplitude", "More current gives a smaller vibration",
            "peak_amplitude_ratio_high_to_low", "peak orbit, high / low current", Bound(1.0)),
    Finding("force", "More current increases the force transmitted into the foundation",
            "top_speed_force_ratio_high_to_low", "largest transmitted force (spring plus damper, "
            "the larger support) over the top-speed hold, high / low current",
            Bound(1.0, above=True)),
    Finding("control_band", "The controlled current keeps the high current's reduction of the "
            "peak at the critical speed", "control_band_share", "share ρ of the high current's "
            f"reduction of the peak within ±{100 * NEAR_CRITICAL:g} % of the critical speed "
            "that the controlled case achieves, (X_low − X_ctrl) / (X_low − X_high)",
            Bound(0.85, above=True, scale=0.15)),
    Finding("control_band_vs_high", "The controlled peak at the critical speed is as small as "
            "the high current's", "control_band_peak_to_high_peak", "controlled peak within the "
            "band / high-current overall peak", Bound(1.15, scale=0.15)),
    Finding("control_overall", "The controlled current gives a smaller vibration than the low "
            "one overall", "control_overall_peak_to_low_peak", "controlled overall peak / "
            "low-current overall peak", Bound(1.0)),
    Finding("control_away", "Away from the window the controlled force is the low-current one",
            "force_difference_controlled_vs_low_away", "largest relative difference of the "
            "transmitted force from the low-current case away from the window (where the latter "
            "exceeds 10 % of its peak)", Bound(0.10)),
    Finding("backward", "The counter-rotating critical speed has no influence on the vibration",
            "backward_whirl_share", "largest backward whirl component of the low-current orbit "
            "/ largest forward one", Bound(0.10)),
)}
"""The findings in the order of the report, by key."""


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


def whirl_components(columns, window_s):
    """Forward and backward synchronous whirl amplitudes (m) of the rotor centre over time.

    The orbit y + i z of an imbalance response is F e^{i phi_T} + B e^{-i phi_T}; demodulating
    with e^{-+i phi_T} and averaging over ``window_s`` (at least a revolution) separates F and B.
    """
    t, omega = columns["time_s"], columns["omega_rad_per_s"]
    phase = np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t))])
    orbit = columns["y_m"] + 1j * columns["z_m"]
    n = max(int(round(window_s / np.median(np.diff(t)))), 1)
    kernel = np.ones(n) / n
    forward = np.abs(np.convolve(orbit * np.exp(-1j * phase), kernel, mode="valid"))
    backward = np.abs(np.convolve(orbit * np.exp(1j * phase), kernel, mode="valid"))
    return forward, backward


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


def in_band(columns, critical, band=NEAR_CRITICAL):
    """Samples within ``band`` (relative) of the speed ``critical`` (rad/s)."""
    near = np.abs(columns["omega_rad_per_s"] / critical - 1.0) <= band
    if not near.any():
        raise _Missing(f"the run-up never runs within {band:.0%} of the critical speed")
    return near


def top_speed_hold(columns):
    """Samples of the top-speed hold: the speed within 1e-6 of its largest value."""
    omega = columns["omega_rad_per_s"]
    return omega >= omega.max() * (1.0 - 1e-6)


def damper_force_B2(columns):
    """Magnitude of the damper force at support B2 per sample, N (the paper's figs. 15-16)."""
    return np.hypot(columns["damper_force_y_B2_N"], columns["damper_force_z_B2_N"])


def _band_peaks(low, high, controlled, critical):
    """The largest orbit of each case within the critical band, m."""
    return [float(orbit_radius(c)[in_band(c, critical)].max()) for c in (low, high, controlled)]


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
    for where, samples in (("near_critical", lambda: in_band(columns, critical)),
                           ("top_speed", lambda: top_speed_hold(columns))):
        try:
            chosen = samples()
        except _Missing:
            continue
        parts[f"{where}_transmitted_N"] = float(total[chosen].max())
        if "damper_force_y_B2_N" in columns:
            parts[f"{where}_damper_B2_N"] = float(damper_force_B2(columns)[chosen].max())
    return parts


def findings(columns, speed, forward_critical, low_current, settle_time=SETTLE_TIME,
             band=NEAR_CRITICAL):
    """The numbers behind the paper's findings (:data:`FINDINGS`), judged by the peaks.

    Parameters
    ----------
    columns : dict
        ``{"1A": ..., "2A": ..., "controlled": ...}`` output columns of the low-current,
        high-current and controlled cases (SI), in that order of roles whatever the currents.
    speed : speed profile of the run, or None
        For the supplementary 90 degree lag speed (:func:`resonance_speed`).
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
    low, high, controlled = columns["1A"], columns["2A"], columns["controlled"]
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


def verdict(margin):
    """"holds", "fails" or "marginal" (``|margin|`` < :data:`MARGINAL`); None without one."""
    if margin is None:
        return None
    if abs(margin) < MARGINAL:
        return "marginal"
    return "holds" if margin > 0 else "fails"


def margins(numbers):
    """``{finding key: margin}`` of the numbers of :func:`findings` (see :class:`Bound`)."""
    return {k: f.bound.margin(numbers.get(f.measure)) for k, f in FINDINGS.items()}


def verdicts(numbers):
    """``{finding key: "holds" | "fails" | "marginal" | None}``, with ``<key>_reason`` beside a
    None (the reason its measure could not be computed)."""
    out = {}
    for key, margin in margins(numbers).items():
        out[key] = verdict(margin)
        if margin is None:
            measure = FINDINGS[key].measure
            out[f"{key}_reason"] = numbers.get(f"{measure}_reason", f"{measure} was not computed")
    return out
