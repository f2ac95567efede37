"""Time integration of a run-up, with recording of the outputs and partial results on contact.

The solver is one of scipy's step-by-step integrators, driven one accepted step at a time so that
every recorded sample survives a failure: if the film closes, :class:`FilmContactError` carries
the :class:`RunUpResult` up to the last accepted step in ``partial``, and so does
:class:`IntegrationFailure` when the solver fails or stalls. Stiff methods (Radau, BDF,
LSODA) get the Jacobian of :func:`dynamics.rotor.runup.jacobian`, one vectorised right-hand side call.
"""

from __future__ import annotations

import dataclasses
import math
import os
import time as _time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy import integrate as _scipy

from dynamics import defaults
from dynamics.errors import DynamicsError, FilmContactError
from dynamics.rotor.rigid import journal_motion
from dynamics.rotor.runup import RunUp, check_film, damper_forces, jacobian, rhs
from dynamics.summary import Summarised

OUTPUT_THREADS = min(2, os.cpu_count() or 1)  # threads of the outputs' damper calls

METHODS = ("Radau", "BDF", "LSODA", "RK45", "DOP853")
_IMPLICIT = ("Radau", "BDF", "LSODA")

# velocity scale (1/s) turning the displacement tolerance into one for velocities: about the
# highest whirl frequency of interest, so a velocity error of atol * scale is a displacement
# error of atol over one radian of whirl
_RATE_SCALE = 1.0e3


class IntegrationFailure(DynamicsError):
    """The integration stopped before its end time for a numerical reason, not a bad input.

    ``field`` stays None (the command line must not report a bad parameter); ``setting`` names
    the :class:`IntegratorSettings` field to change, if one helps, and ``partial`` holds the
    :class:`RunUpResult` up to the last accepted step (set by :class:`Integration`).
    """

    def __init__(self, setting, message, partial=None):
        super().__init__(None, message)
        self.setting = setting
        self.partial = partial


class SolverStalled(IntegrationFailure):
    """The solver used up its budget of right-hand side evaluations (``setting`` "max_rhs")."""

    def __init__(self, message, partial=None):
        super().__init__("max_rhs", message, partial)


@dataclasses.dataclass(frozen=True)
class IntegratorSettings(Summarised):
    """Numerical settings of the time integration; the defaults are the command line's
    (:mod:`dynamics.defaults`).

    Parameters
    ----------
    method : str
        scipy integrator: "Radau", "BDF", "LSODA" (stiff-capable) or "RK45", "DOP853".
    rtol : float
        Relative tolerance (-).
    atol : float
        Absolute tolerance on the journal displacements, m; tilts get atol / l (l = largest
        support distance) and rates those times 1000 1/s.
    record_interval : float
        Time between recorded samples, s.
    max_step : float
        Largest time step, s (``math.inf``: no limit).
    max_rhs : int
        Budget of right-hand side evaluations; beyond it the run stops with an error instead of
        crawling (the pure Bingham film, which sticks, makes a stiff solver do that).
    """

    SUMMARY = {"method": "", "rtol": "", "atol": "m", "record_interval": "s", "max_step": "s",
               "max_rhs": ""}

    method: str = defaults.METHOD.value
    rtol: float = defaults.RTOL.value
    atol: float = defaults.ATOL.value
    record_interval: float = defaults.RECORD.value
    max_step: float = defaults.MAX_STEP.value
    max_rhs: int = defaults.MAX_RHS.value

    def __post_init__(self):
        if self.method not in METHODS:
            raise DynamicsError("method", f"must be one of {', '.join(METHODS)}, "
                                          f"got {self.method!r}")
        for name in ("rtol", "atol", "record_interval", "max_step", "max_rhs"):
            value = getattr(self, name)
            if not value > 0:
                raise DynamicsError(name, f"must be positive, got {value!r}")

    def tightened(self, factor: float = 10.0) -> "IntegratorSettings":
        """The same settings with both tolerances divided by ``factor``."""
        return dataclasses.replace(self, rtol=self.rtol / factor, atol=self.atol / factor)


@dataclasses.dataclass
class RunUpResult:
    """Recorded samples of a run-up and the integrator's statistics.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Sample times, s.
    state : ndarray, shape (8, n)
        (y, z, phi_y, phi_z) in m, m, rad, rad and their rates in m/s, rad/s.
    n_rhs : int
        Right-hand side evaluations by the solver (each a damper call for all supports); the
        Jacobian's vectorised calls are counted in ``n_jac``.
    n_jac, n_steps : int
        Jacobian evaluations and accepted steps.
    wall_time : float
        Wall-clock time of the integration, s.
    complete : bool
        False when the run stopped early (film contact).
    """

    time: np.ndarray
    state: np.ndarray
    n_rhs: int = 0
    n_jac: int = 0
    n_steps: int = 0
    wall_time: float = 0.0
    complete: bool = True

    def outputs(self, system: RunUp) -> dict[str, np.ndarray]:
        """The output columns of this run-up of ``system`` (:func:`outputs`)."""
        return outputs(system, self)


def record_grid_size(t_end, interval):
    """Number of recorded samples k * interval (k = 1, 2, ...) strictly inside (0, t_end).

    The samples are t = k * interval from integers k, so they do not drift with the number of
    steps; one closer to t_end than 1e-9 intervals is merged with the end sample t_end, which is
    always recorded. A run therefore records 1 + record_grid_size + 1 samples (with t = 0),
    whatever the steps of the solver.

    Parameters
    ----------
    t_end : float
        End time, s (>= 0).
    interval : float
        Record interval, s (> 0).

    Returns
    -------
    int
    """
    if not t_end > 0:
        return 0
    return max(math.ceil(t_end / interval - 1e-9) - 1, 0)


def tolerance_vector(system, settings):
    """Absolute tolerance per state component (m, rad, m/s, rad/s), shape (8,)."""
    lever = max(abs(x) for x in system.rotor.support_positions) or 1.0
    position = np.array([1.0, 1.0, 1.0 / lever, 1.0 / lever])
    return settings.atol * np.concatenate([position, _RATE_SCALE * position])


class Integration:
    """A run-up integration advanced piece by piece (``advance_to``), e.g. under a progress bar.

    Parameters
    ----------
    system : RunUp
    settings : IntegratorSettings
    t_end : float
        Final time, s.
    state0 : array-like, shape (8,), optional
        Initial state (SI); default the centred rotor at rest.
    """

    def __init__(self, system, settings, t_end, state0=None):
        self.system, self.settings, self.t_end = system, settings, float(t_end)
        self.state0 = np.zeros(8) if state0 is None else np.asarray(state0, dtype=float)
        self._times, self._states = [0.0], [self.state0.copy()]
        self._next_index = 1                     # of the next sample time to record
        self._grid_samples = record_grid_size(self.t_end, settings.record_interval)
        self._counts = {"n_jac": 0, "n_steps": 0}
        self._wall = 0.0
        self._solver = self._make_solver()

    def _make_solver(self):
        method = getattr(_scipy, self.settings.method)
        options = dict(rtol=self.settings.rtol, atol=tolerance_vector(self.system, self.settings),
                       max_step=self.settings.max_step)
        if self.settings.method in _IMPLICIT:
            options["jac"] = self._jacobian
        fun = lambda t, x: rhs(self.system, t, x)  # noqa: E731
        return method(fun, 0.0, self.state0, self.t_end, **options)

    def _jacobian(self, t, x):
        self._counts["n_jac"] += 1
        return jacobian(self.system, t, x)

    @property
    def t(self):
        """Time reached so far, s."""
        return self._solver.t

    def advance_to(self, t_stop):
        """Integrate up to ``min(t_stop, t_end)`` s (the solver may step slightly past it).

        Raises
        ------
        FilmContactError, IntegrationFailure
            With the samples recorded so far in ``partial``.
        """
        started = _time.perf_counter()
        try:
            while self._solver.status == "running" and self._solver.t < min(t_stop, self.t_end):
                self._step()
        except (FilmContactError, IntegrationFailure) as error:
            error.partial = self._partial(started)
            raise
        except DynamicsError as error:  # the model met a non-finite state: not a bad input
            raise IntegrationFailure(None, f"the state became invalid at t = "
                                     f"{self._solver.t:.6g} s: {error}",
                                     self._partial(started)) from error
        self._wall += _time.perf_counter() - started

    def _partial(self, started):
        self._wall += _time.perf_counter() - started
        return self.result(complete=False)

    def _step(self):
        t_old = self._solver.t
        message = self._solver.step()
        self._counts["n_steps"] += 1
        if self._solver.status == "failed":
            raise IntegrationFailure("method", f"the {self.settings.method} solver failed at "
                                     f"t = {t_old:.6g} s: {message}")
        if self._solver.nfev > self.settings.max_rhs:
            raise SolverStalled(f"more than max_rhs = {self.settings.max_rhs} right-hand side "
                                f"evaluations by t = {t_old:.6g} s (step "
                                f"{self._solver.step_size:.3g} s): a sticking (pure Bingham) "
                                f"film makes the solver crawl")
        self._record(t_old)
        check_film(self.system, self._solver.t, self._solver.y)

    def _record(self, t_old):
        """Record the sample times reached by the last step, from its dense output."""
        t_new, interval = self._solver.t, self.settings.record_interval
        last = min(math.floor(t_new / interval), self._grid_samples)
        while last < self._grid_samples and (last + 1) * interval <= t_new:
            last += 1                           # the floor of a quotient may round down ...
        while last >= self._next_index and last * interval > t_new:
            last -= 1                           # ... or up
        times = interval * np.arange(self._next_index, last + 1)
        self._next_index = max(self._next_index, last + 1)
        if t_new >= self.t_end > 0 and self._next_index == self._grid_samples + 1:
            times = np.append(times, self.t_end)     # the end sample, always recorded
            self._next_index += 1
        if times.size:
            dense = self._solver.dense_output()
            self._times.extend(times.tolist())
            self._states.extend(np.atleast_2d(dense(times).T))

    def result(self, complete=True):
        """The samples recorded so far as a :class:`RunUpResult`."""
        return RunUpResult(time=np.asarray(self._times), state=np.asarray(self._states).T,
                           n_rhs=int(self._solver.nfev), n_jac=self._counts["n_jac"],
                           n_steps=self._counts["n_steps"],
                           wall_time=self._wall, complete=complete)


def integrate(system: RunUp, t_end: float, settings: IntegratorSettings | None = None,
              state0: np.ndarray | None = None) -> RunUpResult:
    """Integrate a run-up from t = 0 to ``t_end`` (s) and return the :class:`RunUpResult`.

    Raises
    ------
    FilmContactError
        When the film closes; ``error.partial`` holds the result up to then.
    IntegrationFailure
        When the solver fails, stalls (:class:`SolverStalled`) or meets a non-finite state;
        ``error.partial`` likewise.
    """
    run = Integration(system, settings or IntegratorSettings(), t_end, state0)
    run.advance_to(t_end)
    return run.result()


def outputs(system: RunUp, result: RunUpResult) -> dict[str, np.ndarray]:
    """Output columns of a run-up, SI units in the names (for CSV files and figures).

    Returns
    -------
    dict of str -> ndarray, shape (n,)
        time, speed, current, the four coordinates, the journal displacement at each support and
        the damper and transmitted (spring plus damper, acting on the foundation) forces there.
    """
    t, x = result.time, result.state
    columns = {"time_s": t, "omega_rad_per_s": system.speed.omega_at(t)}
    columns["current_A"] = np.asarray(system.current(t, columns["omega_rad_per_s"]), dtype=float)
    for i, name in enumerate(("y_m", "z_m", "phi_y_rad", "phi_z_rad")):
        columns[name] = x[i]
    forces = _forces_per_sample(system, t, x, columns["current_A"])
    for i in range(system.rotor.n_supports):
        b = f"B{i + 1}"
        columns[f"journal_y_{b}_m"] = forces["y"][i]
        columns[f"journal_z_{b}_m"] = forces["z"][i]
        columns[f"damper_force_y_{b}_N"] = forces["damper_y"][i]
        columns[f"damper_force_z_{b}_N"] = forces["damper_z"][i]
        # the support pushes the rotor with spring + damper; the foundation gets the reaction
        columns[f"transmitted_force_y_{b}_N"] = -(forces["spring_y"][i] + forces["damper_y"][i])
        columns[f"transmitted_force_z_{b}_N"] = -(forces["spring_z"][i] + forces["damper_z"][i])
    return columns


def _forces_per_sample(system, t, x, currents, block=500, threads=OUTPUT_THREADS):
    """Support forces at every sample, in vectorised damper calls of ``block`` samples (the
    damper's cost per state grows beyond about a thousand states at once), spread over
    ``threads`` threads: the compiled damper kernel releases the GIL, so the blocks of one
    case run on both cores (a 2-core machine halves the outputs' 0.5 s per default case)."""
    y, z, vy, vz = journal_motion(system.rotor, x)
    k = np.asarray(system.rotor.cage_stiffness)[:, None]
    current = np.broadcast_to(currents, y.shape)
    dy, dz = np.empty_like(y), np.empty_like(y)

    def one_block(part):
        dy[:, part], dz[:, part] = damper_forces(system, y[:, part], z[:, part], vy[:, part],
                                                 vz[:, part], current[:, part])

    parts = [slice(start, start + block) for start in range(0, t.size, block)]
    if threads > 1 and len(parts) > 1:
        with ThreadPoolExecutor(threads) as pool:
            list(pool.map(one_block, parts))    # list(): re-raises a block's error here
    else:
        for part in parts:
            one_block(part)
    return {"y": y, "z": z, "spring_y": -k * y, "spring_z": -k * z,
            "damper_y": dy, "damper_z": dz}
