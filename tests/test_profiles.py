"""Speed and current profiles: closed forms checked against numerical derivative and integral."""

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from dynamics.errors import DynamicsError
from dynamics.rotor.profiles import (ConstantCurrent, ConstantSpeed, CurrentVsSpeed, CurrentVsTime,
                               SineRamp, SpeedTable)

PROFILES = [
    ConstantSpeed(120.0, phi_T0=0.3),
    SineRamp(50.0, 400.0, ramp_start=0.2, ramp_duration=1.5, phi_T0=0.1),
    SpeedTable((0.1, 0.5, 1.0, 1.2), (30.0, 200.0, 200.0, 50.0), phi_T0=-0.2),
]


@pytest.mark.parametrize("profile", PROFILES, ids=lambda p: type(p).__name__)
def test_angle_is_the_integral_of_omega(profile):
    t = np.linspace(0.0, 2.0, 200001)
    reference = profile.angle_at(0.0) + cumulative_trapezoid(profile.omega_at(t), t, initial=0.0)
    # trapezoid error ~ dt^2/12 * max|eps'| * T ~ 1e-10 * 1e4 = 1e-6 rad; kinks of the table add
    # O(dt^2 * slope jump) = 1e-8: 1e-5 rad is a strict bound on angles of hundreds of radians
    np.testing.assert_allclose(profile.angle_at(t), reference, atol=1e-5, rtol=0)


@pytest.mark.parametrize("profile", PROFILES, ids=lambda p: type(p).__name__)
def test_epsilon_is_the_derivative_of_omega(profile):
    t = np.linspace(0.0, 2.0, 4001)[1:-1]
    dt = 1e-6
    numeric = (profile.omega_at(t + dt) - profile.omega_at(t - dt)) / (2 * dt)
    # central difference error ~ dt^2 * (third derivative) ~ 1e-8; where epsilon has a kink (the
    # ramp ends) it is dt * |jump of d(epsilon)/dt| / 4 ~ 2e-4 rad/s^2; table rows are skipped
    kinks = np.asarray(getattr(profile, "times", ()))
    smooth = (np.all(np.abs(t[:, None] - kinks[None, :]) > 2 * dt, axis=1) if kinks.size
              else slice(None))
    np.testing.assert_allclose(profile.epsilon_at(t)[smooth], numeric[smooth], atol=1e-3)


def test_sine_ramp_end_points_and_formula():
    ramp = SineRamp(50.0, 400.0, ramp_start=1.0, ramp_duration=2.0)
    assert ramp.omega_at(0.5) == pytest.approx(50.0)
    assert ramp.omega_at(2.0) == pytest.approx(225.0)          # half way: the mean speed
    assert ramp.omega_at(5.0) == pytest.approx(400.0)
    assert ramp.epsilon_at(2.0) == pytest.approx(350.0 * np.pi / 4.0)   # d pi / (2 T), peak
    assert ramp.epsilon_at(0.5) == 0.0 and ramp.epsilon_at(3.5) == 0.0
    # angle after the ramp: 50*3 + the mean speed 225 over the 2 s ramp + 400 after
    assert ramp.angle_at(4.0) == pytest.approx(50.0 * 1.0 + 225.0 * 2.0 + 400.0 * 1.0)


def test_profiles_accept_arrays_and_scalars():
    ramp = PROFILES[1]
    assert np.shape(ramp.omega_at(0.3)) == ()
    assert ramp.angle_at(np.zeros((2, 3))).shape == (2, 3)


def test_current_profiles():
    assert ConstantCurrent(1.5)(0.7, 123.0) == 1.5
    by_speed = CurrentVsSpeed((0.0, 150.0, 160.0, 250.0, 260.0), (1.0, 1.0, 2.0, 2.0, 1.0))
    np.testing.assert_allclose(by_speed(0.0, np.array([100.0, 155.0, 200.0, 300.0])),
                               [1.0, 1.5, 2.0, 1.0])
    by_time = CurrentVsTime((0.0, 1.0), (0.0, 2.0))
    assert by_time(0.25, 999.0) == pytest.approx(0.5)
    assert by_time(5.0, 0.0) == pytest.approx(2.0)


@pytest.mark.parametrize("make", [
    lambda: SineRamp(50.0, 400.0, 0.0, 0.0),
    lambda: SpeedTable((0.0, 1.0, 1.0), (1.0, 2.0, 3.0)),
    lambda: SpeedTable((0.0,), (1.0,)),
    lambda: CurrentVsSpeed((0.0, 1.0), (1.0, -1.0)),
    lambda: ConstantCurrent(float("nan")),
])
def test_bad_profiles_raise_typed_errors(make):
    with pytest.raises(DynamicsError) as info:
        make()
    assert info.value.field


SPEED_RANGE_CASES = [
    (ConstantSpeed(120.0), 5.0),
    (ConstantSpeed(0.0), 1.0),
    (SineRamp(50.0, 400.0, ramp_start=0.2, ramp_duration=1.5), 3.0),    # the whole ramp
    (SineRamp(50.0, 400.0, ramp_start=0.2, ramp_duration=1.5), 0.8),    # stopped mid-ramp
    (SineRamp(50.0, 400.0, ramp_start=0.2, ramp_duration=1.5), 0.1),    # before the ramp
    (SineRamp(400.0, 50.0, ramp_start=0.2, ramp_duration=1.5), 1.0),    # a run-down
    (SpeedTable((0.0, 3.0), (50.0, 400.0)), 1.71),                     # up to 250 rad/s only
    (SpeedTable((0.1, 0.5, 1.0, 1.2), (30.0, 200.0, 200.0, 50.0)), 2.0),   # peak inside the run
    (SpeedTable((0.1, 0.5, 1.0, 1.2), (30.0, 200.0, 200.0, 10.0)), 1.1),
    (SpeedTable((0.5, 1.0), (80.0, 20.0)), 0.3),                       # before the first row
]


@pytest.mark.parametrize("profile, t_end", SPEED_RANGE_CASES)
def test_speed_range_is_the_range_of_omega_over_the_run(profile, t_end):
    # independent reference: omega on a dense grid that contains every table row and both ends
    t = np.linspace(0.0, t_end, 100001)
    rows = [x for x in getattr(profile, "times", ()) if x <= t_end]
    omega = profile.omega_at(np.concatenate([t, rows]))
    lo, hi = profile.speed_range(t_end)
    assert (lo, hi) == pytest.approx((omega.min(), omega.max()), rel=1e-12, abs=1e-12)


def test_speed_range_of_a_table_stops_at_the_end_of_the_run():
    # the case: a table 50 -> 400 rad/s over 3 s, run for 1.71 s, reaches 249.5 rad/s
    lo, hi = SpeedTable((0.0, 3.0), (50.0, 400.0)).speed_range(1.71)
    assert lo == 50.0 and hi == pytest.approx(50.0 + 350.0 * 1.71 / 3.0, rel=1e-14)


@pytest.mark.parametrize("t_end", [-1.0, float("nan"), float("inf")])
def test_speed_range_refuses_a_bad_end_time(t_end):
    with pytest.raises(DynamicsError) as error:
        SineRamp(50.0, 400.0, 0.2, 1.5).speed_range(t_end)
    assert error.value.field == "t_end"


def test_the_sine_ramp_scalar_path_equals_its_array_methods():
    from dynamics.rotor.profiles import SineRamp
    ramp = SineRamp(50.0, 400.0, 0.3, 3.0, phi_T0=0.2)
    t = np.concatenate(([0.0, 0.3, 3.3], np.linspace(0.0, 4.0, 97)))
    arrays = np.array([ramp.omega_at(t), ramp.epsilon_at(t), ramp.angle_at(t)])
    scalars = np.array([ramp.state_at(float(x)) for x in t]).T
    # the same formulas, math's libm against numpy's: a few ulps (angle up to ~1e3 rad)
    np.testing.assert_allclose(scalars, arrays, rtol=1e-14, atol=1e-12)
