"""Speed and current profiles of a run-up.

A speed profile gives, in closed form, the angular speed omega(t) [rad/s], the angular
acceleration epsilon(t) = d omega / dt [rad/s^2] and the rotation angle of the imbalance
phi_T(t) = phi_T(0) + integral_0^t omega dt [rad]; equations 15-18 need all three at every time.
Each speed profile also knows the range of speeds a run up to t_end reaches (``speed_range``).
A current profile gives the coil current I(t, omega) [A].

Every method accepts a scalar time or a numpy array of times (s) and returns the same shape.
The contracts are :class:`dynamics.protocols.SpeedProfile` (``omega_at``, ``epsilon_at``,
``angle_at``, ``speed_range``; ``state_at`` optional) and :class:`dynamics.protocols.CurrentProfile`;
a profile of a user's own becomes a ``speed.profile`` choice through
``mrcal.plugins.speed_profiles`` (docs/extending.md).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike

from dynamics.errors import DynamicsError
from dynamics.summary import Summarised


def _table(field, xs, ys, increasing_name):
    """Check a (x, value) table: equal lengths, at least two rows, strictly increasing x."""
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    if xs.ndim != 1 or xs.shape != ys.shape or xs.size < 2:
        raise DynamicsError(field, f"needs two equal-length lists of at least 2 values, "
                                   f"got {xs.size} and {ys.size}")
    if not (np.all(np.isfinite(xs)) and np.all(np.isfinite(ys))):
        raise DynamicsError(field, "values must be finite")
    if np.any(np.diff(xs) <= 0):
        raise DynamicsError(field, f"{increasing_name} must be strictly increasing")
    return xs, ys


def _check_end(t_end):
    """A run end time must be a finite number >= 0 s."""
    if not (isinstance(t_end, (int, float, np.integer, np.floating)) and math.isfinite(t_end)
            and t_end >= 0):
        raise DynamicsError("t_end", f"must be a finite time >= 0 s, got {t_end!r}")


# --------------------------------------------------------------------------- speed profiles


@dataclasses.dataclass(frozen=True)
class ConstantSpeed(Summarised):
    """omega(t) = omega, epsilon = 0, phi_T = phi_T0 + omega t.

    Parameters
    ----------
    omega : float
        Angular speed, rad/s.
    phi_T0 : float
        Angle of the imbalance at t = 0, rad.
    """

    SUMMARY = {"omega": "rad_per_s"}

    omega: float
    phi_T0: float = 0.0

    def __post_init__(self):
        if not math.isfinite(self.omega):
            raise DynamicsError("omega", f"must be finite, got {self.omega!r}")

    def omega_at(self, t: ArrayLike) -> np.ndarray:
        """Angular speed at ``t`` (s), rad/s."""
        return np.full_like(np.asarray(t, dtype=float), self.omega)

    def epsilon_at(self, t: ArrayLike) -> np.ndarray:
        """Angular acceleration at ``t`` (s), rad/s^2."""
        return np.zeros_like(np.asarray(t, dtype=float))

    def angle_at(self, t: ArrayLike) -> np.ndarray:
        """Imbalance angle phi_T at ``t`` (s), rad."""
        return self.phi_T0 + self.omega * np.asarray(t, dtype=float)

    @property
    def end_time(self) -> float:
        """Time after which the speed no longer changes, s."""
        return 0.0

    def speed_range(self, t_end: float) -> tuple[float, float]:
        """Speeds reached on [0, t_end]: (omega, omega).

        Parameters
        ----------
        t_end : float
            End of the run, s (>= 0); the run starts at t = 0.

        Returns
        -------
        omega_min, omega_max : float
            Lowest and highest angular speed reached on [0, t_end], rad/s.
        """
        _check_end(t_end)
        return float(self.omega), float(self.omega)


@dataclasses.dataclass(frozen=True)
class SineRamp(Summarised):
    """The paper's profile: omega_0, then a sine ramp to omega_1, then omega_1 (figure 11).

    With T = ramp_duration, tau = (t - ramp_start) / T in [0, 1] and d = omega_1 - omega_0:

        omega   = omega_0 + d (1 - cos(pi tau)) / 2
        epsilon = d pi / (2 T) sin(pi tau)            (a half sine: zero at both ends)
        phi_T   = phi_T0 + omega_0 t + d/2 (tau T - T/pi sin(pi tau))

    before the ramp omega = omega_0, after it omega = omega_1 and phi_T grows linearly from its
    value at the end of the ramp. The acceleration is continuous, so the imbalance load is too.

    Parameters
    ----------
    omega_start, omega_end : float
        Speeds before and after the ramp, rad/s.
    ramp_start : float
        Time at which the ramp starts, s.
    ramp_duration : float
        Length of the ramp, s (> 0).
    phi_T0 : float
        Angle of the imbalance at t = 0, rad.
    """

    SUMMARY = {"omega_start": "rad_per_s", "omega_end": "rad_per_s", "ramp_start": "s",
               "ramp_duration": "s"}

    omega_start: float
    omega_end: float
    ramp_start: float
    ramp_duration: float
    phi_T0: float = 0.0

    def __post_init__(self):
        if not self.ramp_duration > 0:
            raise DynamicsError("ramp_duration", f"must be positive, got {self.ramp_duration!r}")
        if not self.ramp_start >= 0:
            raise DynamicsError("ramp_start", f"must be >= 0 s, got {self.ramp_start!r}")

    def _tau(self, t):
        tau = (np.asarray(t, dtype=float) - self.ramp_start) / self.ramp_duration
        return np.clip(tau, 0.0, 1.0)

    def omega_at(self, t: ArrayLike) -> np.ndarray:
        """Angular speed at ``t`` (s), rad/s."""
        d = self.omega_end - self.omega_start
        return self.omega_start + 0.5 * d * (1.0 - np.cos(np.pi * self._tau(t)))

    def epsilon_at(self, t: ArrayLike) -> np.ndarray:
        """Angular acceleration at ``t`` (s), rad/s^2 (zero outside the ramp)."""
        d = self.omega_end - self.omega_start
        tau = self._tau(t)
        inside = (tau > 0.0) & (tau < 1.0)
        return np.where(inside, 0.5 * d * np.pi / self.ramp_duration * np.sin(np.pi * tau), 0.0)

    def angle_at(self, t: ArrayLike) -> np.ndarray:
        """Imbalance angle phi_T at ``t`` (s), rad: the exact integral of omega."""
        t = np.asarray(t, dtype=float)
        d = self.omega_end - self.omega_start
        tau = self._tau(t)
        elapsed = tau * self.ramp_duration  # time spent in the ramp so far
        ramp = 0.5 * d * (elapsed - self.ramp_duration / np.pi * np.sin(np.pi * tau))
        after = np.maximum(t - self.ramp_start - self.ramp_duration, 0.0)
        return self.phi_T0 + self.omega_start * t + ramp + d * after

    def state_at(self, t: float) -> tuple[float, float, float]:
        """(omega rad/s, epsilon rad/s^2, phi_T rad) at one time ``t`` (s), as floats: the
        same formulas as the array methods in scalar arithmetic, for the integrators, which ask
        for one time at every step (three numpy calls cost about 20 us, this 1 us)."""
        d, duration = self.omega_end - self.omega_start, self.ramp_duration
        tau = min(max((t - self.ramp_start) / duration, 0.0), 1.0)
        cos, sin = math.cos(math.pi * tau), math.sin(math.pi * tau)
        omega = self.omega_start + 0.5 * d * (1.0 - cos)
        epsilon = 0.5 * d * math.pi / duration * sin if 0.0 < tau < 1.0 else 0.0
        ramp = 0.5 * d * (tau * duration - duration / math.pi * sin)
        after = max(t - self.ramp_start - duration, 0.0)
        return omega, epsilon, self.phi_T0 + self.omega_start * t + ramp + d * after

    @property
    def end_time(self) -> float:
        """Time at which the ramp ends, s."""
        return self.ramp_start + self.ramp_duration

    def speed_range(self, t_end: float) -> tuple[float, float]:
        """Speeds reached on [0, t_end]: omega is monotonic in t, so its ends bound it.

        Parameters
        ----------
        t_end : float
            End of the run, s (>= 0); the run starts at t = 0.

        Returns
        -------
        omega_min, omega_max : float
            Lowest and highest angular speed reached on [0, t_end], rad/s.
        """
        _check_end(t_end)
        ends = (float(self.omega_at(0.0)), float(self.omega_at(t_end)))
        return min(ends), max(ends)


@dataclasses.dataclass(frozen=True)
class SpeedTable(Summarised):
    """omega(t) linear between the rows of a table (t_i, omega_i); constant outside it.

    epsilon is the slope of the segment (piecewise constant) and phi_T the exact integral of the
    piecewise-linear omega. Before t_0 the speed is omega_0, after the last row the last speed.

    Parameters
    ----------
    times : sequence of float
        Strictly increasing times, s (t_0 >= 0).
    omegas : sequence of float
        Angular speed at each time, rad/s.
    phi_T0 : float
        Angle of the imbalance at t = 0, rad.
    """

    SUMMARY = {"times": "s", "omegas": "rad_per_s"}

    times: tuple
    omegas: tuple
    phi_T0: float = 0.0

    def __post_init__(self):
        t, w = _table("speed_table", self.times, self.omegas, "times")
        if t[0] < 0:
            raise DynamicsError("speed_table", f"times must start at 0 s or later, got {t[0]!r}")
        object.__setattr__(self, "times", tuple(t))
        object.__setattr__(self, "omegas", tuple(w))

    def _arrays(self):
        t = np.concatenate(([0.0], self.times)) if self.times[0] > 0 else np.asarray(self.times)
        w = np.concatenate(([self.omegas[0]], self.omegas)) if self.times[0] > 0 \
            else np.asarray(self.omegas)
        return t, w

    def omega_at(self, t: ArrayLike) -> np.ndarray:
        """Angular speed at ``t`` (s), rad/s."""
        return np.interp(np.asarray(t, dtype=float), self.times, self.omegas)

    def epsilon_at(self, t: ArrayLike) -> np.ndarray:
        """Angular acceleration at ``t`` (s), rad/s^2: slope of the current segment."""
        tt, ww = np.asarray(self.times), np.asarray(self.omegas)
        slopes = np.concatenate(([0.0], np.diff(ww) / np.diff(tt), [0.0]))
        return slopes[np.searchsorted(tt, np.asarray(t, dtype=float), side="right")]

    def angle_at(self, t: ArrayLike) -> np.ndarray:
        """Imbalance angle phi_T at ``t`` (s), rad: exact integral of the piecewise-linear omega."""
        t = np.asarray(t, dtype=float)
        tt, ww = self._arrays()
        cumulative = np.concatenate(([0.0], np.cumsum(0.5 * (ww[1:] + ww[:-1]) * np.diff(tt))))
        i = np.clip(np.searchsorted(tt, t, side="right") - 1, 0, len(tt) - 1)
        dt = t - tt[i]
        w_here = self.omega_at(t)
        # trapezoid from the row start to t (exact for linear omega), constant past the last row
        return self.phi_T0 + cumulative[i] + 0.5 * (ww[i] + w_here) * dt

    @property
    def end_time(self) -> float:
        """Time of the last row, s."""
        return self.times[-1]

    def speed_range(self, t_end: float) -> tuple[float, float]:
        """Speeds reached on [0, t_end]: omega is linear between rows, so its extremes lie at
        t = 0, t_end or a row inside the run.

        Parameters
        ----------
        t_end : float
            End of the run, s (>= 0); the run starts at t = 0.

        Returns
        -------
        omega_min, omega_max : float
            Lowest and highest angular speed reached on [0, t_end], rad/s.
        """
        _check_end(t_end)
        inside = [w for t, w in zip(self.times, self.omegas) if t <= t_end]
        speeds = [float(self.omega_at(0.0)), float(self.omega_at(t_end)), *inside]
        return min(speeds), max(speeds)


# --------------------------------------------------------------------------- current profiles


@dataclasses.dataclass(frozen=True)
class ConstantCurrent(Summarised):
    """I = current (A) at all times and speeds."""

    SUMMARY = {"current": "A"}

    current: float

    def __post_init__(self):
        if not (math.isfinite(self.current) and self.current >= 0):
            raise DynamicsError("current", f"must be finite and >= 0 A, got {self.current!r}")

    def __call__(self, t: ArrayLike, omega: ArrayLike) -> float | np.ndarray:
        """Current at time ``t`` (s) and speed ``omega`` (rad/s), A."""
        if isinstance(omega, float):          # one time of an integrator: no array
            return float(self.current)
        return np.full_like(np.asarray(omega, dtype=float), self.current)


@dataclasses.dataclass(frozen=True)
class CurrentVsSpeed(Summarised):
    """I(omega) linear between the rows of (omega_i, I_i); the end values outside the table.

    The paper's controlled case (figure 17) raises the current only while the rotor passes the
    critical speed: a table that is 1 A, then 2 A over a speed window, then 1 A again.
    """

    SUMMARY = {"speeds": "rad_per_s", "currents": "A"}

    speeds: tuple
    currents: tuple

    def __post_init__(self):
        w, i = _table("current_table", self.speeds, self.currents, "speeds")
        if np.any(i < 0):
            raise DynamicsError("current_table", "currents must be >= 0 A")
        object.__setattr__(self, "speeds", tuple(w))
        object.__setattr__(self, "currents", tuple(i))

    def __call__(self, t: ArrayLike, omega: ArrayLike) -> float | np.ndarray:
        """Current at time ``t`` (s) and speed ``omega`` (rad/s), A."""
        return np.interp(np.asarray(omega, dtype=float), self.speeds, self.currents)


@dataclasses.dataclass(frozen=True)
class CurrentVsTime(Summarised):
    """I(t) linear between the rows of (t_i, I_i); the end values outside the table."""

    SUMMARY = {"times": "s", "currents": "A"}

    times: tuple
    currents: tuple

    def __post_init__(self):
        t, i = _table("current_table", self.times, self.currents, "times")
        if np.any(i < 0):
            raise DynamicsError("current_table", "currents must be >= 0 A")
        object.__setattr__(self, "times", tuple(t))
        object.__setattr__(self, "currents", tuple(i))

    def __call__(self, t: ArrayLike, omega: ArrayLike) -> float | np.ndarray:
        """Current at time ``t`` (s) and speed ``omega`` (rad/s), A."""
        return np.interp(np.asarray(t, dtype=float), self.times, self.currents) + 0.0 * np.asarray(
            omega, dtype=float)
