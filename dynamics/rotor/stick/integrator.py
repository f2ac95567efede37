"""Event-driven stick-slip integration of a rotor on Bingham films (docs/theory.md §8).

Between events the motion is smooth and a scipy solver (the ``IntegratorSettings`` method,
tolerances and budget) integrates it: the slipping journals feel the Bingham film force, the
stuck ones are held at rest by a constraint force lam (:func:`mechanics.hold_forces`). Two
kinds of event switch the set of stuck journals, each located on the solver's dense output:

- stick: a slipping journal's speed falls to ``stick_velocity``; it sticks if the force needed
  to hold it at rest then lies in its film's friction set (gauge <= 1), its velocity set to 0
  by the smallest (kinetic-energy norm) impulse; otherwise it slips on, and is tested again at
  the end of every step while its speed stays that low;
- slip: a stuck journal's hold force leaves the friction set (gauge crosses 1); it starts to
  slip at ``release_velocity`` in the direction the gauge names (the outer normal of the set).

Each event restarts the solver. While any journal is stuck the steps are kept below
``rotation_per_step`` of the rotor at the present speed (the solver restarts when the speed has
grown by SPEED_HEADROOM), so that a hold force turning with the imbalance cannot step over a
release.
"""

import dataclasses
import math
import time as _time

import numpy as np
from scipy import integrate as _scipy
from scipy.optimize import brentq

from dynamics.errors import DynamicsError, FilmContactError
from dynamics.rotor.integrate import (IntegrationFailure, RunUpResult, SolverStalled,
                                      outputs, record_grid_size, tolerance_vector)
from dynamics.rotor.stick.friction_set import DIRECTIONS
from dynamics.rotor.stick.mechanics import Mode, RotorOnFilms, velocity_change

_IMPLICIT = ("Radau", "BDF", "LSODA")
BAND_EXIT = 2.0   # speed (in stick velocities) above which a slipping journal leaves the band
SPEED_HEADROOM = 1.25   # a stuck journal's solver keeps rotation_per_step up to 1.25 x its speed


@dataclasses.dataclass(frozen=True)
class StickSlipSettings:
    """Settings of the stick-slip switching.

    Parameters
    ----------
    stick_velocity : float
        Journal speed below which a journal may stick, and at which a released one starts to
        slip, m/s. 1e-6 m/s is 1e-3 of the slowest whirl of interest (50 rad/s on a 20 um
        orbit): the impulse that stops the journal removes ~ m v^2 / 2 ~ 1e-11 J.
    release_velocity : float
        Speed at which a released journal starts to slip, m/s: its film force is then the plug
        limit in that direction (the film force at rest is set-valued). The exact motion starts
        from rest, so this speed offsets the journal by about release_velocity times the slip
        time: 1e-9 m/s gives ~1e-10 m per release (1e-6 m/s gave 1.4e-7 m against the analytic
        dry-friction solution of tests/test_nonsmooth.py).
    rotation_per_step : float
        Largest rotation of the rotor per step while a journal is stuck, rad.
    directions : int
        Velocity directions sampled for each friction set.
    samples_per_step : int
        Interior points of each step at which the journal speeds are searched for a stick.
    event_time_tolerance : float
        Tolerance on the time of an event, s.
    set_tolerance : float
        Relative change of a stuck journal's position (per clearance) or of the current (per
        ampere) below which its friction set is reused.
    """

    stick_velocity: float = 1.0e-6
    release_velocity: float = 1.0e-9
    rotation_per_step: float = 0.25
    directions: int = DIRECTIONS
    samples_per_step: int = 4
    event_time_tolerance: float = 1.0e-9
    set_tolerance: float = 1.0e-9

    def __post_init__(self):
        for name in ("stick_velocity", "release_velocity", "rotation_per_step",
                     "event_time_tolerance", "set_tolerance"):
            if not getattr(self, name) > 0:
                raise DynamicsError(name, f"must be positive, got {getattr(self, name)!r}")
        for name in ("directions", "samples_per_step"):
            value = getattr(self, name)
            if not isinstance(value, int) or value < (8 if name == "directions" else 1):
                raise DynamicsError(name, f"must be an integer >= 8 (directions) or >= 1, "
                                    f"got {value!r}")


@dataclasses.dataclass
class StickSlipResult(RunUpResult):
    """A :class:`RunUpResult` with the stick-slip record; ``n_rhs`` counts the solver's
    right-hand sides and the hold-force evaluations of the switching tests (the Jacobian's
    vectorised calls are counted in ``n_jac``).

    Attributes
    ----------
    stuck : ndarray of bool, shape (n_supports, n)
        Whether each support's journal is stuck at each sample.
    hold_force : ndarray, shape (n_supports, 2, n)
        Film force holding a stuck journal (y, z), N; NaN where it slips.
    events : list of (float, int, str)
        (time in s, support index from 0, "stick" or "slip") of every switch.
    """

    stuck: np.ndarray = None
    hold_force: np.ndarray = None
    events: list = dataclasses.field(default_factory=list)

    def outputs(self, system):
        """The columns of :func:`dynamics.rotor.integrate.outputs`, with the hold forces as the
        damper forces of stuck journals, and ``stuck_B<i>`` (1 stuck, 0 slipping) per support."""
        columns = outputs(system, self)
        for i, stiffness in enumerate(system.rotor.cage_stiffness):
            b, stuck = f"B{i + 1}", self.stuck[i]
            for axis, row in (("y", 0), ("z", 1)):
                damper = columns[f"damper_force_{axis}_{b}_N"]
                damper[stuck] = self.hold_force[i, row, stuck]
                spring = -stiffness * columns[f"journal_{axis}_{b}_m"]
                columns[f"transmitted_force_{axis}_{b}_N"] = -(spring + damper)
            columns[f"stuck_{b}"] = stuck.astype(float)
        return columns


class StickSlipIntegration:
    """A run-up on Bingham films, integrated exactly through stick and slip; advanced piece by
    piece like :class:`dynamics.rotor.integrate.Integration` (``advance_to``, ``result``).

    Parameters
    ----------
    system : RunUp
        Its dampers need ``plug_limit_forces``.
    settings : IntegratorSettings
        Method, tolerances, record interval, largest step, budget of right-hand sides.
    t_end : float
        Final time, s.
    state0 : array-like, shape (8,), optional
        Initial state (SI); default the centred rotor at rest.
    stick : StickSlipSettings
    mechanics : object, optional
        The system as in :mod:`dynamics.rotor.stick.mechanics`; default
        ``RotorOnFilms(system)``.
    """

    def __init__(self, system, settings, t_end, state0=None, stick=StickSlipSettings(),
                 mechanics=None):
        self.system, self.settings, self.t_end, self.stick = system, settings, float(t_end), stick
        self.mech = RotorOnFilms(system, stick.directions) if mechanics is None else mechanics
        n = self.mech.n_dof
        x0 = np.zeros(2 * n) if state0 is None else np.asarray(state0, dtype=float)
        self._t, self._x = 0.0, x0.copy()
        self._stuck, self._band, self._sets = frozenset(), set(), {}
        self._modes = {}                     # stuck set -> its Mode
        self._times, self._states, self._stuck_rec = [], [], []
        self._next_index = 1
        self._grid = record_grid_size(self.t_end, settings.record_interval)
        self._counts = {"n_rhs": 0, "n_jac": 0, "n_steps": 0}
        self._events, self._wall = [], 0.0
        # where each step is sampled for a journal slowing to the stick speed (both ends in)
        self._fractions = np.linspace(0.0, 1.0, stick.samples_per_step + 2)
        self._atol = (self.mech.tolerance(settings) if hasattr(self.mech, "tolerance")
                      else tolerance_vector(system, settings))
        self._top_speed = self._top()
        self._speed_cap = math.inf          # the speed the present solver's steps are kept for
        started = _time.perf_counter()
        self._settle(self._candidates(self._x))
        self._record_at(np.array([0.0]), self._x[:, None])
        self._solver = self._make_solver()
        self._wall += _time.perf_counter() - started

    # ------------------------------------------------------------------ set-up

    def _top(self):
        """The largest rotor speed of the run, rad/s."""
        times = np.linspace(0.0, self.t_end, 400)
        return float(np.max(np.abs(self.mech.speed(times)[0]))) if self.t_end > 0 else 0.0

    def _stuck_max_step(self):
        """Largest step while a journal is stuck: ``rotation_per_step`` at SPEED_HEADROOM times
        the present speed (at most the top speed), which the solver is then kept for: a stuck
        journal at 100 rad/s steps four times longer than at 400 rad/s."""
        omega = abs(float(self.mech.speed(self._t)[0]))
        self._speed_cap = min(self._top_speed,
                              SPEED_HEADROOM * max(omega, 1e-3 * self._top_speed))
        return (self.stick.rotation_per_step / self._speed_cap if self._speed_cap > 0
                else math.inf)

    def _candidates(self, x):
        """Contacts at rest (speed <= stick_velocity) in state ``x``."""
        return {i for i in range(self.mech.n_contacts)
                if self._speed(i, x) <= self.stick.stick_velocity}

    def _speed(self, i, x):
        n = self.mech.n_dof
        return float(np.hypot(*(self.mech.maps[i] @ x[n:])))

    def _mode(self, stuck):
        """The :class:`Mode` of the stuck set ``stuck`` (the system's own, if it has one),
        kept: a run visits a few sets many times."""
        found = self._modes.get(stuck)
        if found is None:
            make = getattr(self.mech, "mode", None)
            found = self._modes[stuck] = make(stuck) if make is not None else Mode(self.mech,
                                                                                stuck)
        return found

    def _rhs(self, t, x):
        self._counts["n_rhs"] += 1
        return self._mode(self._stuck).rhs(t, x)

    def _jacobian(self, t, x):
        """Finite-difference d(rhs)/dx from one vectorised call, as
        :func:`dynamics.rotor.runup.jacobian` (kinematic rows exact)."""
        self._counts["n_jac"] += 1
        n = self.mech.n_dof
        step = 1e-7 * np.maximum(np.abs(x), 100 * self._atol)
        values = self._mode(self._stuck).rhs(t, np.column_stack([x, x[:, None]
                                                                  + np.diag(step)]))
        jac = (values[:, 1:] - values[:, :1]) / step[None, :]
        jac[:n] = np.hstack([np.zeros((n, n)), np.eye(n)])
        return jac

    def _make_solver(self):
        method = getattr(_scipy, self.settings.method)
        max_step = min(self.settings.max_step,
                       self._stuck_max_step() if self._stuck else math.inf)
        options = dict(rtol=self.settings.rtol, atol=self._atol, max_step=max_step)
        if self.settings.method in _IMPLICIT:
            options["jac"] = self._jacobian
        return method(self._rhs, self._t, self._x, self.t_end, **options)

    # ------------------------------------------------------------------ friction sets

    def _set(self, i, t, x):
        """The friction set of stuck contact i, reused while its position and current stay."""
        key = self.mech.set_key(i, t, x)
        cached = self._sets.get(i)
        if cached is not None and np.all(np.abs(cached[0] - key) <=
                                         self.stick.set_tolerance * self.mech.key_scale(i)):
            return cached[1]
        friction = self.mech.friction_set(i, t, x)
        self._sets[i] = (key, friction)
        return friction

    def _gauges(self, t, x, stuck):
        """``{i: (gauge, slip direction in rad)}`` of the stuck contacts at (t, x)."""
        if not stuck:
            return {}
        mode = self._mode(stuck)
        self._counts["n_rhs"] += 1
        lam = mode.hold_forces(t, x)
        return {i: self._set(i, t, x).gauge(lam[k]) for k, i in enumerate(mode.order)}

    # ------------------------------------------------------------------ switching

    def _held(self, x, stuck):
        """``x`` with every contact of ``stuck`` brought to rest (the frictional impulse)."""
        if not stuck:
            return x
        n, order = self.mech.n_dof, sorted(stuck)
        v = np.concatenate([self.mech.maps[i] @ x[n:] for i in order])
        x = x.copy()
        if 2 * len(order) >= n:            # every coordinate locked: at rest exactly
            x[n:] = 0.0
            return x
        x[n:] += velocity_change(self.mech, order, -v)
        return x

    def _released(self, x, stuck, i, angle):
        """``x`` with contact i (leaving ``stuck``) slipping at release_velocity along ``angle``,
        the others of ``stuck`` at rest."""
        n, order = self.mech.n_dof, [i] + sorted(stuck - {i})
        target = np.zeros(2 * len(order))
        target[:2] = self.stick.release_velocity * np.array([np.cos(angle), np.sin(angle)])
        v = np.concatenate([self.mech.maps[j] @ x[n:] for j in order])
        x = x.copy()
        x[n:] += velocity_change(self.mech, order, target - v)
        return x

    def _settle(self, candidates, release=None):
        """Make the stuck set consistent at the present time: release the contact ``release``
        (its gauge reached 1), try to stick ``candidates`` (rejected ones enter the low-speed
        band), then release, one at a time, any stuck contact whose hold force lies outside its
        friction set."""
        t = self._t
        if release is not None and release in self._stuck:
            self._release(release, self._gauges(t, self._x, self._stuck)[release][1])
        for i in sorted(candidates - self._stuck):
            trial = self._stuck | {i}
            x = self._held(self._x, trial)
            if self._gauges(t, x, trial)[i][0] <= 1.0:
                self._stuck, self._x = frozenset(trial), x
                self._band.discard(i)
                self._events.append((t, i, "stick"))
            else:
                self._band.add(i)
        for _ in range(self.mech.n_contacts):
            gauges = self._gauges(t, self._x, self._stuck)
            worst = max(gauges, key=lambda j: gauges[j][0], default=None)
            if worst is None or gauges[worst][0] <= 1.0:
                return
            self._release(worst, gauges[worst][1])

    def _release(self, i, angle):
        """Stuck contact i starts to slip along ``angle`` (rad)."""
        self._x = self._released(self._x, self._stuck, i, angle)
        self._stuck = self._stuck - {i}
        self._band.add(i)                 # it slips below the stick speed: tested every step
        self._events.append((self._t, i, "slip"))

    # ------------------------------------------------------------------ stepping

    @property
    def t(self):
        """Time reached so far, s."""
        return self._t

    def advance_to(self, t_stop):
        """Integrate up to ``min(t_stop, t_end)`` s.

        Raises
        ------
        FilmContactError, IntegrationFailure
            With the samples recorded so far in ``partial``.
        """
        started = _time.perf_counter()
        try:
            while self._t < min(t_stop, self.t_end):
                self._step()
        except (FilmContactError, IntegrationFailure) as error:
            self._wall += _time.perf_counter() - started
            error.partial = self.result(complete=False)
            raise
        except DynamicsError as error:
            self._wall += _time.perf_counter() - started
            raise IntegrationFailure(None, f"the state became invalid at t = {self._t:.6g} s: "
                                     f"{error}", self.result(complete=False)) from error
        self._wall += _time.perf_counter() - started

    def _step(self):
        t_old = self._t
        message = self._solver.step()
        self._counts["n_steps"] += 1
        if self._solver.status == "failed":
            raise IntegrationFailure("method", f"the {self.settings.method} solver failed at "
                                     f"t = {t_old:.6g} s: {message}")
        if self._counts["n_rhs"] > self.settings.max_rhs:
            raise SolverStalled(f"more than max_rhs = {self.settings.max_rhs} right-hand side "
                                f"evaluations by t = {t_old:.6g} s (step "
                                f"{self._solver.step_size:.3g} s)")
        dense = self._solver.dense_output()
        t_new, event = self._first_event(t_old, self._solver.t, dense)
        self._record(t_new, dense)
        self._t, self._x = t_new, (self._solver.y.copy() if event is None else dense(t_new))
        self.mech.check(self._t, self._x)
        candidates = self._band_candidates()
        restart = False
        if event is not None or candidates:
            before = self._stuck
            kind, contact = event if event is not None else (None, None)
            self._settle(candidates | ({contact} if kind == "stick" else set()),
                         release=contact if kind == "slip" else None)
            restart = event is not None or self._stuck != before
        # a stuck journal's steps follow the speed: restart when it has outgrown them
        if restart or (self._stuck and abs(float(self.mech.speed(self._t)[0]))
                       > self._speed_cap):
            self._solver = self._make_solver()
        # a rejected journal stays tested until it is clearly slipping (twice the stick speed),
        # so that one slowing just above the stick speed is not taken for a new arrival
        self._band = {i for i in self._band if i not in self._stuck
                      and self._speed(i, self._x) <= BAND_EXIT * self.stick.stick_velocity}

    def _band_candidates(self):
        """Slipping contacts still at stick speed at the end of a step: tested again."""
        return {i for i in self._band if i not in self._stuck
                and self._speed(i, self._x) <= self.stick.stick_velocity}

    def _first_event(self, t_old, t_new, dense):
        """The end of the step or the earliest event in it: (time, None) or
        (time, ("stick" | "slip", contact))."""
        events = []
        if self._stuck:
            at_end = self._gauges(t_new, dense(t_new), self._stuck)
            events += [self._slip_time(i, t_old, t_new, dense) for i in sorted(self._stuck)
                       if at_end[i][0] > 1.0]
        watched = [i for i in range(self.mech.n_contacts)
                   if i not in self._stuck and i not in self._band]
        if watched:
            times = t_old + (t_new - t_old) * self._fractions
            velocities = dense(times)[self.mech.n_dof:]
            events += [self._stick_time(i, times, velocities, dense) for i in watched]
        events = [e for e in events if e is not None]
        if not events:
            return t_new, None
        first = min(events, key=lambda e: e[0])
        return first[0], first[1:]

    def _slip_time(self, i, t_old, t_new, dense):
        """Time at which stuck contact i's gauge reaches 1 in the step (its gauge at t_new
        is above 1)."""
        def excess(t):
            return self._gauges(t, dense(t), self._stuck)[i][0] - 1.0
        if excess(t_old) >= 0:
            return (t_old, "slip", i)
        return (brentq(excess, t_old, t_new, xtol=self.stick.event_time_tolerance), "slip", i)

    def _stick_time(self, i, times, velocities, dense):
        """First time in the step at which slipping contact i slows to stick_velocity, or
        None; ``velocities`` (n_dof, len(times)) are q' at the step's ``times``."""
        n, limit = self.mech.n_dof, self.stick.stick_velocity
        speeds = np.hypot(*(self.mech.maps[i] @ velocities))
        below = np.flatnonzero(speeds[1:] <= limit)
        if below.size == 0:
            return None
        k = int(below[0]) + 1

        def margin(t):
            return float(np.hypot(*(self.mech.maps[i] @ dense(t)[n:]))) - limit
        if margin(times[k - 1]) <= 0:
            return (times[k - 1], "stick", i)
        return (brentq(margin, times[k - 1], times[k], xtol=self.stick.event_time_tolerance),
                "stick", i)

    # ------------------------------------------------------------------ recording

    def _record(self, t_new, dense):
        """Record the grid times reached by the step (up to ``t_new``) from its dense output."""
        interval = self.settings.record_interval
        last = min(math.floor(t_new / interval), self._grid)
        while last < self._grid and (last + 1) * interval <= t_new:
            last += 1
        while last >= self._next_index and last * interval > t_new:
            last -= 1
        times = interval * np.arange(self._next_index, last + 1)
        self._next_index = max(self._next_index, last + 1)
        if t_new >= self.t_end > 0 and self._next_index == self._grid + 1:
            times = np.append(times, self.t_end)
            self._next_index += 1
        if times.size:
            self._record_at(times, dense(times))

    def _record_at(self, times, states):
        """Append samples (states of shape (2 n_dof, m)) with the stuck set; their hold
        forces are found in :meth:`result`, per stuck set in one vectorised call."""
        self._times.extend(times.tolist())
        self._states.extend(states.T)
        self._stuck_rec.extend([self._stuck] * times.size)

    def _hold_record(self, times, states):
        """Stuck flags (n_contacts, n) and hold forces (n_contacts, 2, n) of the samples."""
        nc, m = self.mech.n_contacts, times.size
        stuck = np.zeros((nc, m), dtype=bool)
        hold = np.full((nc, 2, m), np.nan)
        for stuck_set in set(self._stuck_rec) - {frozenset()}:
            columns = np.flatnonzero([s == stuck_set for s in self._stuck_rec])
            mode = self._mode(stuck_set)
            stuck[mode.order, columns[:, None]] = True
            try:
                lam = mode.hold_forces(times[columns], states[:, columns])
            except DynamicsError:       # a sample the films refuse (a stopped run's last):
                lam = np.stack([self._hold_or_nan(mode, times[c], states[:, c])
                                for c in columns], axis=-1)       # NaN there, kept elsewhere
            for k, i in enumerate(mode.order):
                hold[i][:, columns] = lam[k]
        return stuck, hold

    @staticmethod
    def _hold_or_nan(mode, t, x):
        try:
            return mode.hold_forces(np.array([t]), x[:, None])[..., 0]
        except DynamicsError:
            return np.full((len(mode.order), 2), np.nan)

    def result(self, complete=True):
        """The samples recorded so far as a :class:`StickSlipResult`."""
        time, state = np.asarray(self._times), np.asarray(self._states).T
        stuck, hold = self._hold_record(time, state)
        return StickSlipResult(
            time=time, state=state, n_rhs=self._counts["n_rhs"], n_jac=self._counts["n_jac"],
            n_steps=self._counts["n_steps"], wall_time=self._wall, complete=complete,
            stuck=stuck, hold_force=hold, events=list(self._events))
