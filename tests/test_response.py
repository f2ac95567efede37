"""The response measures of a run-up (dynamics.rotor.response) on synthetic columns whose orbit,
forces and current are known in closed form."""

import numpy as np
import pytest

from dynamics.rotor import response
from dynamics.rotor.profiles import ConstantSpeed, SineRamp

OMEGA = 100.0                                   # rad/s
PER_REVOLUTION = 200                            # samples per revolution, exactly
T = np.arange(20 * PER_REVOLUTION) * (2 * np.pi / OMEGA / PER_REVOLUTION)


def spinning(orbit, t=T, omega=OMEGA, **extra):
    return {"time_s": t, "omega_rad_per_s": np.broadcast_to(omega, t.shape).astype(float),
            "y_m": orbit.real, "z_m": orbit.imag, **extra}


def test_orbit_radius_and_phase_lag_of_a_lagging_synchronous_whirl():
    speed, lag = ConstantSpeed(OMEGA, phi_T0=0.3), 2.0
    columns = spinning(1e-4 * np.exp(1j * (speed.angle_at(T) - lag)))
    # tolerances: rounding of exp and angle of O(1) arguments over 4000 samples, << 1e-9
    assert response.orbit_radius(columns) == pytest.approx(1e-4, rel=1e-12)
    # the lag is defined modulo 2 pi; unwrapped it stays on one branch over the whole run
    lags = response.phase_lag(columns, speed)
    assert np.ptp(lags) < 1e-9
    assert np.angle(np.exp(1j * (lags[0] - lag))) == pytest.approx(0.0, abs=1e-9)


def test_whirl_components_separate_forward_from_backward():
    # y + i z = F e^{i phi} + B e^{-i phi}; a window of exactly one revolution of uniform samples
    # averages e^{-+2 i phi} to zero (a sum of roots of unity), so F and B come out to rounding:
    # about 1e-16 * F per sample summed over 200, 1e-12 of B at most; 1e-9 and 1e-7 leave room
    phi = OMEGA * T
    columns = spinning(3e-5 * np.exp(1j * phi) + 1e-6 * np.exp(-1j * phi))
    forward, backward = response.whirl_components(columns, 2 * np.pi / OMEGA)
    assert forward.size == T.size - PER_REVOLUTION + 1
    assert forward == pytest.approx(3e-5, rel=1e-9)
    assert backward == pytest.approx(1e-6, rel=1e-7)


def test_resonance_speed_is_where_the_lag_first_passes_ninety_degrees():
    # a ramp 50 -> 400 rad/s; the orbit lags by pi/2 * omega / 220: the lag reaches pi/2 at
    # 220 rad/s, to within one sample of speed
    speed = SineRamp(50.0, 400.0, 0.0, 2.0)
    t = np.linspace(0.0, 2.0, 20001)
    omega = speed.omega_at(t)
    orbit = 1e-4 * np.exp(1j * (speed.angle_at(t) - np.pi / 2 * omega / 220.0))
    columns = spinning(orbit, t=t, omega=omega)
    step = np.abs(np.diff(omega)).max()
    assert response.resonance_speed(columns, speed) == pytest.approx(220.0, abs=step)
    # below the floor (a share of the peak orbit) the passage is ignored
    small = spinning(orbit * np.where(omega < 300.0, 0.1, 1.0), t=t, omega=omega)
    assert np.isnan(response.resonance_speed(small, speed))


def test_peak_and_transmitted_force_take_the_larger_support():
    t = np.linspace(0.0, 1.0, 101)
    omega = 50.0 + 350.0 * t
    radius = 1e-4 * np.exp(-((omega - 200.0) / 30.0) ** 2)
    columns = spinning(radius + 0j, t=t, omega=omega,
                       transmitted_force_y_B1_N=3.0 * t, transmitted_force_z_B1_N=4.0 * t,
                       transmitted_force_y_B2_N=np.full_like(t, 2.0),
                       transmitted_force_z_B2_N=np.zeros_like(t))
    force = response.transmitted_force(columns)
    assert force == pytest.approx(np.maximum(5.0 * t, 2.0), rel=1e-12)
    p = response.peak(columns)
    i = int(np.argmin(np.abs(omega - 200.0)))
    assert p["peak_amplitude_m"] == pytest.approx(radius[i]) and p[
        "peak_amplitude_speed_rad_per_s"] == pytest.approx(omega[i])
    assert p["peak_transmitted_force_N"] == pytest.approx(5.0)
    assert p["peak_force_speed_rad_per_s"] == pytest.approx(400.0)


def test_band_hold_and_away_from_window_select_the_right_samples():
    t = np.linspace(0.0, 1.0, 11)
    omega = np.array([100, 175, 190, 200, 210, 225, 300, 400, 400, 400, 400], dtype=float)
    current = np.array([1, 1, 2, 2, 2, 1, 1, 1, 1, 1, 1], dtype=float)
    columns = {"time_s": t, "omega_rad_per_s": omega, "current_A": current}
    assert list(np.flatnonzero(response.in_band(columns, 200.0, 0.15))) == [1, 2, 3, 4, 5]
    assert list(np.flatnonzero(response.top_speed_hold(columns))) == [7, 8, 9, 10]
    # the switch back to 1 A at t = 0.5 s: 0.25 s of settling leaves out t = 0.5 and 0.6, 0.7
    away = response.away_from_window(columns, 1.0, 0.25)
    assert list(np.flatnonzero(away)) == [0, 1, 8, 9, 10]
