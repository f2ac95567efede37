"""Measures of a run-up's response, computed from its output columns.

Every function takes ``columns``: the ``{name: ndarray of shape (n,)}`` output columns of one
run-up (:func:`dynamics.rotor.integrate.outputs`), SI values with the unit in the name
(``time_s``, ``omega_rad_per_s``, ``y_m``, ``z_m``, ``current_A``,
``transmitted_force_y_<support>_N``, ``damper_force_y_B2_N``, ...), ``n`` samples in time order.
The paper's findings judge a run-up by these measures (mrcal.report.findings).
"""

import numpy as np


def orbit_radius(columns):
    """Radius of the rotor-centre orbit at every sample.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``y_m`` and ``z_m`` (m).

    Returns
    -------
    ndarray, shape (n,)
        sqrt(y^2 + z^2), m.
    """
    return np.hypot(columns["y_m"], columns["z_m"])


def transmitted_force(columns):
    """Largest magnitude over the supports of the force into the foundation, per sample.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``transmitted_force_y_<support>_N`` and
        ``transmitted_force_z_<support>_N`` (N) for every support.

    Returns
    -------
    ndarray, shape (n,)
        max over the supports of |F_y + i F_z|, N.
    """
    names = sorted({k[len("transmitted_force_y_"):-2] for k in columns
                    if k.startswith("transmitted_force_y_")})
    return np.max([np.hypot(columns[f"transmitted_force_y_{b}_N"],
                            columns[f"transmitted_force_z_{b}_N"]) for b in names], axis=0)


def damper_force_B2(columns):
    """Magnitude of the damper force at support B2 per sample (the paper's figs. 15-16).

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``damper_force_y_B2_N`` and ``damper_force_z_B2_N``.

    Returns
    -------
    ndarray, shape (n,)
        Damper force magnitude at B2, N.
    """
    return np.hypot(columns["damper_force_y_B2_N"], columns["damper_force_z_B2_N"])


def phase_lag(columns, speed):
    """Lag of the orbit behind the imbalance, unwrapped: 0 well below a critical speed, pi/2 at
    it, pi well above (forward synchronous whirl).

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``time_s`` (s), ``y_m`` and ``z_m`` (m).
    speed : speed profile
        The run's speed profile; its ``angle_at(t)`` (rad) is the imbalance's angle.

    Returns
    -------
    ndarray, shape (n,)
        Phase lag, rad.
    """
    angle = speed.angle_at(columns["time_s"])
    relative = (columns["y_m"] + 1j * columns["z_m"]) * np.exp(-1j * angle)
    return np.unwrap(-np.angle(relative))


def resonance_speed(columns, speed, floor=0.2):
    """Speed at which the phase lag first passes pi/2 while the orbit exceeds ``floor`` times
    its peak.

    Passing 90 degrees of lag is the usual run-up identification of a critical speed (beside
    the peak amplitude): unlike the peak, it is not pushed above the natural frequency by
    damping, and it moves little with the sweep rate.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``time_s``, ``omega_rad_per_s``, ``y_m``, ``z_m``.
    speed : speed profile
        The run's speed profile (see :func:`phase_lag`).
    floor : float
        Share of the peak orbit below which a passage is ignored (-): a small orbit's lag is
        noise.

    Returns
    -------
    float
        rad/s; NaN if the lag never passes pi/2 on a large enough orbit.
    """
    lag = phase_lag(columns, speed)
    radius = orbit_radius(columns)
    large = radius > floor * radius.max()
    i = np.flatnonzero(large[1:] & (lag[1:] >= np.pi / 2) & (lag[:-1] < np.pi / 2))
    return float(columns["omega_rad_per_s"][i[0] + 1]) if i.size else float("nan")


def peak(columns):
    """Peak orbit radius and peak transmitted force of a run-up, with the speeds there.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up (see :func:`orbit_radius`, :func:`transmitted_force`).

    Returns
    -------
    dict
        ``peak_amplitude_m`` (m), ``peak_amplitude_speed_rad_per_s`` (rad/s),
        ``peak_transmitted_force_N`` (N) and ``peak_force_speed_rad_per_s`` (rad/s).
    """
    radius, force = orbit_radius(columns), transmitted_force(columns)
    i, j = int(radius.argmax()), int(force.argmax())
    omega = columns["omega_rad_per_s"]
    return {"peak_amplitude_m": float(radius[i]), "peak_amplitude_speed_rad_per_s": float(omega[i]),
            "peak_transmitted_force_N": float(force[j]),
            "peak_force_speed_rad_per_s": float(omega[j])}


def in_band(columns, critical, band):
    """Samples whose speed lies within ``band`` (relative) of the speed ``critical``.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``omega_rad_per_s``.
    critical : float
        Centre of the band, rad/s.
    band : float
        Relative half-width of the band (-).

    Returns
    -------
    ndarray of bool, shape (n,)
    """
    return np.abs(columns["omega_rad_per_s"] / critical - 1.0) <= band


def top_speed_hold(columns):
    """Samples of the top-speed hold: the speed within 1e-6 (relative) of its largest value.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``omega_rad_per_s``.

    Returns
    -------
    ndarray of bool, shape (n,)
    """
    omega = columns["omega_rad_per_s"]
    return omega >= omega.max() * (1.0 - 1e-6)


def away_from_window(columns, low_current, settle_time):
    """Samples where the controlled current is ``low_current`` and has been so for at least
    ``settle_time``: the transients of the switch have died out there.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``time_s`` (s) and ``current_A`` (A).
    low_current : float
        The current away from the window, A.
    settle_time : float
        Time after a switch back to ``low_current`` left out, s.

    Returns
    -------
    ndarray of bool, shape (n,)
    """
    low = np.isclose(columns["current_A"], low_current)
    t = columns["time_s"]
    switches = t[1:][low[1:] & ~low[:-1]]
    settled = np.ones_like(low)
    for ts in switches:
        settled &= ~((t >= ts) & (t < ts + settle_time))
    return low & settled


def whirl_components(columns, window_s):
    """Forward and backward synchronous whirl amplitudes of the rotor centre over time.

    The orbit y + i z of an imbalance response is F e^{i phi_T} + B e^{-i phi_T}; demodulating
    with e^{-+i phi_T} and averaging over ``window_s`` (at least a revolution) separates F and B.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (n,)
        Output columns of a run-up, with ``time_s``, ``omega_rad_per_s``, ``y_m``, ``z_m``.
    window_s : float
        Length of the moving average, s.

    Returns
    -------
    forward, backward : ndarray, shape (n - k + 1,)
        Amplitudes, m, of the moving averages over ``k`` = window_s / (median sample spacing)
        samples (at least 1).
    """
    t, omega = columns["time_s"], columns["omega_rad_per_s"]
    phase = np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t))])
    orbit = columns["y_m"] + 1j * columns["z_m"]
    n = max(int(round(window_s / np.median(np.diff(t)))), 1)
    kernel = np.ones(n) / n
    forward = np.abs(np.convolve(orbit * np.exp(-1j * phase), kernel, mode="valid"))
    backward = np.abs(np.convolve(orbit * np.exp(1j * phase), kernel, mode="valid"))
    return forward, backward
