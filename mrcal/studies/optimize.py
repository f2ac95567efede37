"""The optimised current schedule: differential evolution over the control window.

The paper chooses by hand when the controlled current rises (its fig. 17). Here the window's
start and end speeds and the high and low currents (optionally the widths of the rise and the
fall) are chosen by :func:`scipy.optimize.differential_evolution` to minimise the peak orbit
radius of the controlled run-up, with a penalty when the peak transmitted force exceeds a cap.
Each generation is evaluated on the executor (``workers=`` is the executor's ``map``, with
``updating="deferred"``), so a process pool or a Dask cluster evaluates the candidates in
parallel. The objective is an object: any picklable callable with ``names`` and ``bounds``
goes through the same path (the tests pass an analytic one).
"""

from __future__ import annotations

import dataclasses
import logging
import math
import os
import time
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from mrcal.errors import ConfigError
from mrcal.io import interrupts, progress
from mrcal.io.notebook import Displayed, inline

if TYPE_CHECKING:  # names of the annotations only (matplotlib loads on first figure)
    from matplotlib.figure import Figure

log = logging.getLogger("mrcal")

# An infeasible schedule (window shorter than its ramps, low not below high) costs more than
# any feasible one: feasible values are about 1 (amplitude over the reference's) plus penalty
INFEASIBLE = 1.0e3
# A run-up that stops (film contact, solver failure) is worse than any infeasible schedule
STOPPED = 1.0e4


class Evaluation(float):
    """The objective value of one candidate (a float, for the optimiser) with its ``record``
    (the numbers behind it: peak amplitude and force, status, error, wall time)."""

    def __new__(cls, value, record=None):
        self = super().__new__(cls, value)
        self.record = dict(record or {})
        return self

    def __reduce__(self):
        return (Evaluation, (float(self), self.record))


# --------------------------------------------------------------------------- the schedule


@dataclasses.dataclass(frozen=True)
class ControlWindow:
    """A controlled current: ``low`` outside the speed window, ``high`` inside, linear ramps.

    The current table of ``CurrentVsSpeed`` (docs: mrcal/config/schema/dynamics.py) is
    speeds [0, start, start + rise, end - fall, end, top] with currents [low, low, high, high,
    low, low]; the paper's hand choice is start 140, rise 20, end 370, fall 40 rad/s, 1 A / 2 A.

    Parameters
    ----------
    start_rad_per_s, end_rad_per_s : float
        Speeds where the current leaves ``low`` and where it is back at ``low``, rad/s.
    high_A, low_A : float
        Currents inside and outside the window, A.
    rise_rad_per_s, fall_rad_per_s : float
        Widths of the ramp up and of the ramp down, rad/s.
    top_rad_per_s : float
        Last speed of the table (the current stays ``low`` up to it), rad/s.
    """

    start_rad_per_s: float
    end_rad_per_s: float
    high_A: float
    low_A: float
    rise_rad_per_s: float = 20.0
    fall_rad_per_s: float = 40.0
    top_rad_per_s: float = 1000.0

    def violation(self):
        """How far the window is from feasible (0 when feasible): its ramps overlapping, in
        units of 100 rad/s, and low not below high, in A."""
        overlap = self.start_rad_per_s + self.rise_rad_per_s - \
            (self.end_rad_per_s - self.fall_rad_per_s)
        return max(overlap, 0.0) / 100.0 + max(self.low_A - self.high_A + 1e-3, 0.0)

    def values(self):
        """The [current] keys of this schedule, for :meth:`Study.with_values`."""
        top = max(self.top_rad_per_s, self.end_rad_per_s + 1.0)
        speeds = [0.0, self.start_rad_per_s, self.start_rad_per_s + self.rise_rad_per_s,
                  self.end_rad_per_s - self.fall_rad_per_s, self.end_rad_per_s, top]
        low, high = self.low_A, self.high_A
        return {"current.low_A": _tidy(low), "current.high_A": _tidy(high),
                "current.control_speeds_rad_per_s": [_tidy(s) for s in speeds],
                "current.control_currents_A": [_tidy(c) for c in (low, low, high, high, low,
                                                                   low)]}

    def fragment(self):
        """The schedule as a TOML configuration fragment (a [current] table)."""
        lines = ["# the optimised current schedule (mrcal optimize); use with --config", "",
                 "[current]"]
        for key, value in self.values().items():
            text = "[" + ", ".join(repr(v) for v in value) + "]" if isinstance(value, list) \
                else repr(value)
            lines.append(f"{key.partition('.')[2]} = {text}")
        return "\n".join(lines) + "\n"

    @classmethod
    def from_study(cls, study):
        """The window of the study's own controlled current, or None when its table is not of
        the form [0, start, start + rise, end - fall, end, top] / [low, low, high, high, low,
        low]."""
        from mrcal.config.schema.dynamics import resolved_scenario
        return cls.from_schedule(resolved_scenario(study).levels.schedule)

    @classmethod
    def from_schedule(cls, schedule):
        """The window of a controlled schedule (a CurrentVsSpeed), or None when it is not of
        the window form."""
        speeds, currents = schedule.speeds, schedule.currents
        if len(speeds) != 6 or len(currents) != 6:
            return None
        low, high = currents[0], currents[2]
        if not (currents[1] == low == currents[4] == currents[5] and currents[3] == high):
            return None
        return cls(speeds[1], speeds[4], high, low, speeds[2] - speeds[1],
                   speeds[4] - speeds[3], speeds[5])


def _tidy(value):
    return float(f"{float(value):.6g}")


VARIABLES = ("start_rad_per_s", "end_rad_per_s", "high_A", "low_A")
RAMP_VARIABLES = ("rise_rad_per_s", "fall_rad_per_s")


@dataclasses.dataclass(frozen=True)
class ScheduleSpace:
    """The decision variables of the schedule and their bounds.

    Parameters
    ----------
    bounds : dict
        ``{variable: (low, high)}`` for the variables of :data:`VARIABLES` (and
        :data:`RAMP_VARIABLES` when the ramp shape is optimised too).
    fixed : ControlWindow
        The values of the variables that are not optimised (the ramp widths, the top speed).
    """

    bounds: dict
    fixed: ControlWindow

    @property
    def names(self):
        return tuple(self.bounds)

    def window(self, x):
        """The schedule of the decision vector ``x`` (in the order of :attr:`names`)."""
        return dataclasses.replace(self.fixed, **dict(zip(self.names, map(float, x))))

    def x_of(self, window):
        """The decision vector of ``window``, or None when it lies outside the bounds."""
        x = [getattr(window, n) for n in self.names]
        inside = all(lo <= v <= hi for v, (lo, hi) in zip(x, self.bounds.values()))
        return np.array(x) if inside else None


def default_space(study, ramp=False, overrides=None):
    """The default bounds over the speed range of the run-up and the coil's current range.

    Speeds within the range the speed profile reaches (the resolved scenario's: a table that
    stops at 250 rad/s bounds the window there); the low current within [0, max/2] and the high
    one within [max/2, max] of geometry.max_current; ramp widths within [5, 100] rad/s.
    ``overrides`` replaces bounds by variable name.
    """
    from mrcal.config.schema.dynamics import resolved_scenario

    scenario = resolved_scenario(study)
    top, (slow, fast) = scenario.levels.maximum, scenario.speed_range
    # a schedule not of the window form starts from the 140-370 rad/s window of the default
    # 50-400 rad/s ramp, scaled to the range the profile reaches
    fixed = ControlWindow.from_schedule(scenario.levels.schedule) or ControlWindow(
        slow + 9 / 35 * (fast - slow), slow + 32 / 35 * (fast - slow), top, top / 2)
    bounds = {"start_rad_per_s": (slow, fast), "end_rad_per_s": (slow, fast),
              "high_A": (top / 2, top), "low_A": (0.0, top / 2)}
    if ramp:
        bounds.update(rise_rad_per_s=(5.0, 100.0), fall_rad_per_s=(5.0, 100.0))
    limits = _limits(scenario, study)
    for name, (lo, hi) in (overrides or {}).items():
        if name not in bounds:
            raise ConfigError(f"--bound {name}: unknown variable; use one of "
                              f"{', '.join(bounds)}" + ("" if ramp else " (or --ramp for "
                                                         f"{', '.join(RAMP_VARIABLES)})"))
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ConfigError(f"--bound {name}: expected LOW:HIGH with LOW < HIGH, got "
                              f"{lo:g}:{hi:g}")
        _check_bound(limits[name], name, lo, hi)
        bounds[name] = (lo, hi)
    return ScheduleSpace(bounds, fixed)


def bound_limits(study):
    """What each variable may span in ``study``: the currents within [0, geometry.max_current],
    the window's speeds within the speed profile's own range, the ramp widths positive and
    within that range's width. ``{variable: (low, high, what)}``."""
    from mrcal.config.schema.dynamics import resolved_scenario
    return _limits(resolved_scenario(study), study)


def _limits(scenario, study):
    """:func:`bound_limits` of the resolved ``scenario`` of ``study`` (``study`` names keys)."""
    top, (slow, fast) = scenario.levels.maximum, scenario.speed_range
    speeds = (slow, fast, f"the speed range of the run-up ({slow:g} to {fast:g} rad/s, [speed])")
    current = (0.0, top, f"0 to {study.key('geometry', 'max_current')} = {top:g} A")
    width = (0.0, fast - slow, f"0 to the width of the speed range ({fast - slow:g} rad/s)")
    return {"start_rad_per_s": speeds, "end_rad_per_s": speeds, "high_A": current,
            "low_A": current, "rise_rad_per_s": width, "fall_rad_per_s": width}


def _check_bound(limit, name, lo, hi):
    low, high, what = limit
    slack = 1e-9 * max(abs(low), abs(high), 1.0)  # a bound written from a rounded value
    if lo < low - slack or hi > high + slack or (name.startswith(("rise", "fall")) and lo <= 0):
        raise ConfigError(f"--bound {name}={lo:g}:{hi:g}: outside what the configuration "
                          f"allows: {what}")


# --------------------------------------------------------------------------- the objective


@dataclasses.dataclass(frozen=True)
class ScheduleObjective:
    """Peak orbit radius of the controlled run-up, with a penalty above a force cap.

    value = A / A_ref + penalty * max(0, F / F_cap - 1), where A is the peak orbit radius and F
    the peak force transmitted at either support. Dimensionless, about 1 near the reference.

    Parameters
    ----------
    base : mrcal.config.Study
        The study; only its controlled case is run (``current.cases = "controlled"``).
    space : ScheduleSpace
    law : dynamics.InductionLaw or None
        The induction law (None: the [damper] X1, X2).
    quick : bool
        Run-ups in quick mode.
    force_cap_N : float
        The cap on the peak transmitted force, N.
    amplitude_scale_m : float
        The reference peak orbit A_ref, m.
    penalty : float
        Weight of the relative excess of force: 10 makes 1 % above the cap cost as much as
        10 % more amplitude, so the optimum sits on the cap, not beyond it.
    """

    base: object
    space: ScheduleSpace
    law: object = None
    quick: bool = False
    force_cap_N: float = math.inf
    amplitude_scale_m: float = 1.0e-4
    penalty: float = 10.0

    def __post_init__(self):
        from dynamics import InductionLaw
        from mrcal.config.study import Study

        for name, kind in (("base", Study), ("space", ScheduleSpace),
                           ("law", (InductionLaw, type(None)))):
            if not isinstance(getattr(self, name), kind):
                raise ConfigError(f"{name}: expected {getattr(kind, '__name__', 'InductionLaw')}"
                                  f", got {type(getattr(self, name)).__name__}")
        for name in ("force_cap_N", "amplitude_scale_m", "penalty"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                    not value > 0 or math.isnan(value):
                raise ConfigError(f"{name}: expected a positive number, got {value!r}")

    @property
    def names(self):
        return self.space.names

    @property
    def bounds(self):
        return tuple(self.space.bounds.values())

    def study(self, x):
        """The study of the candidate ``x`` (its schedule, the controlled case only)."""
        return self.base.with_values({**self.space.window(x).values(),
                                      "current.cases": "controlled"})

    def __call__(self, x):
        from mrcal.stages.simulate import RunStopped, SimulateOptions, simulate
        from mrcal.studies.table import support_peaks

        start = time.perf_counter()
        window = self.space.window(x)
        violation = window.violation()
        if violation > 0:
            return Evaluation(INFEASIBLE * (1.0 + violation), {
                "status": "infeasible", "error": "ramps overlap or low >= high",
                "wall_time_s": time.perf_counter() - start})
        try:
            study = self.study(x)  # validated by with_values, as the command line does
            runs = simulate(study, self.law, SimulateOptions(quick=self.quick))
        except ConfigError as error:
            return Evaluation(INFEASIBLE * 2.0, {"status": "infeasible", "error": str(error),
                                                 "wall_time_s": time.perf_counter() - start})
        except RunStopped as error:
            return Evaluation(STOPPED, {"status": "stopped", "error": str(error),
                                        "wall_time_s": time.perf_counter() - start})
        case = runs["controlled"]
        amplitude = case.summary["peak_amplitude_m"]
        peaks = support_peaks(case.columns)
        force = max(peaks.values())
        value = amplitude / self.amplitude_scale_m + \
            self.penalty * max(0.0, force / self.force_cap_N - 1.0)
        return Evaluation(value, {
            "status": "done", "error": "", "peak_amplitude_m": amplitude,
            "peak_amplitude_speed_rad_per_s": case.summary["peak_amplitude_speed_rad_per_s"],
            **{f"peak_force_{b}_N": f for b, f in peaks.items()},
            "peak_force_N": force, "wall_time_s": time.perf_counter() - start})


# --------------------------------------------------------------------------- optimising


@dataclasses.dataclass(frozen=True)
class OptimizeOptions:
    """Settings of the differential evolution.

    Parameters
    ----------
    popsize : int
        Population per decision variable (scipy's ``popsize``): 4 variables and 5 give 20
        candidates per generation.
    maxiter : int
        Most generations after the initial one.
    seed : int
        Seed of the optimiser (the same seed gives the same candidates).
    tol : float
        Relative convergence tolerance of the population's objective values.
    """

    popsize: int = 5
    maxiter: int = 8
    seed: int = 0
    tol: float = 1e-3

    def __post_init__(self):
        from mrcal.studies.executors import positive_integer

        for name in ("popsize", "maxiter"):
            object.__setattr__(self, name, positive_integer(getattr(self, name), f"--{name}"))
        object.__setattr__(self, "seed", positive_integer(self.seed, "--seed", low=0))
        if isinstance(self.tol, bool) or not isinstance(self.tol, (int, float)) or \
                not (math.isfinite(self.tol) and self.tol > 0):
            raise ConfigError(f"tol: expected a positive number, got {self.tol!r}")

    def evaluations(self, variables: int) -> int:
        """The most run-ups of an optimisation over ``variables`` decision variables: scipy's
        population (popsize x variables) in the first generation and in each of ``maxiter``."""
        return self.popsize * variables * (self.maxiter + 1)


class RecordingMap:
    """The ``workers=`` of differential evolution: each generation mapped on the executor,
    every candidate and its record appended to ``history``."""

    def __init__(self, executor, names, history, generations=None):
        self.executor, self.names, self.history = executor, names, history
        self.generation = 0
        self.bar = progress.bar(generations, desc="optimize", unit="generations",
                                number_format="d")

    def __call__(self, func, candidates):
        candidates = [np.asarray(x, dtype=float) for x in candidates]
        values = self.executor.map(func, candidates)
        for x, value in zip(candidates, values):
            self.history.append({"evaluation": len(self.history), "generation": self.generation,
                                 **dict(zip(self.names, map(float, x))),
                                 "objective": float(value), **getattr(value, "record", {})})
        self.generation += 1
        best = min(h["objective"] for h in self.history)
        self.bar.update(1)
        self.bar.set_postfix_str(f"best {best:.4g}")
        # a line per generation where no bar shows it (a log file, a pipe)
        log.log(logging.DEBUG if progress.enabled() else logging.INFO,
                "generation %d: %d candidates, best objective so far %.4g", self.generation - 1,
                len(candidates), best)
        return [float(v) for v in values]


@dataclasses.dataclass(frozen=True, repr=False)
class OptimizationResult(Displayed):
    """The best candidate, its value and record, and every evaluation.

    Attributes
    ----------
    x : ndarray, shape (variables,)
    value : float
    names : tuple of str
    record : dict
        The record of the best evaluation.
    history : list of dict
        One entry per evaluation: generation, variables, objective and its record.
    message : str
        scipy's termination message.
    converged : bool
        False when differential evolution stopped at ``maxiter`` before its tolerance.
    """

    x: np.ndarray
    value: float
    names: tuple
    record: dict
    history: list
    message: str
    converged: bool = True

    @property
    def best(self) -> dict[str, float]:
        """``{variable: value}`` of the best candidate."""
        return dict(zip(self.names, map(float, self.x)))

    def plot(self) -> Figure:
        """Every evaluation's objective and the best so far, a matplotlib Figure."""
        from matplotlib.figure import Figure

        values = np.array([h["objective"] for h in self.history])
        fig = Figure(figsize=(6.4, 4.0))
        ax = fig.subplots()
        feasible = values < 1e3
        ax.plot(np.flatnonzero(feasible), values[feasible], ".", color="0.6", label="evaluations")
        ax.plot(np.minimum.accumulate(values), "-", color="C3", label="best so far")
        ax.set_xlabel("evaluation")
        ax.set_ylabel("peak orbit / reference + force penalty")
        ax.set_title("differential evolution")
        ax.grid(alpha=0.3)
        ax.legend()
        return inline(fig)

    def _headline(self):
        state = "converged" if self.converged else "not converged"
        return (f"best {self.value:.4g} after {len(self.history)} evaluations ({state}): "
                + ", ".join(f"{k}={v:.4g}" for k, v in self.best.items()))

    def _summary_rows(self):
        return [("objective", self.value, ""), ("evaluations", len(self.history), ""),
                ("converged", self.converged, ""), *((k, v, "SI") for k, v in self.best.items())]


def optimize(objective, executor, options=OptimizeOptions(), x0=None):
    """Minimise ``objective`` over its ``bounds`` with differential evolution on ``executor``.

    Parameters
    ----------
    objective : callable
        ``objective(x) -> float`` (an :class:`Evaluation` to keep a record), picklable, with
        ``names`` and ``bounds`` (one (low, high) per variable).
    executor : LocalExecutor or DaskExecutor
        Not yet entered: entered here for the whole optimisation.
    options : OptimizeOptions
    x0 : array_like, optional
        A candidate put into the first generation (the hand-chosen schedule), so the result is
        never worse than it.

    Returns
    -------
    OptimizationResult
    """
    from scipy.optimize import differential_evolution

    history = []
    # the initial population and at most maxiter generations after it
    mapper = RecordingMap(executor, tuple(objective.names), history, options.maxiter + 1)
    try:
        with executor:
            result = differential_evolution(
                objective, objective.bounds, workers=mapper, updating="deferred",
                popsize=options.popsize, maxiter=options.maxiter, seed=options.seed,
                tol=options.tol, polish=False, init="latinhypercube", x0=x0)
    finally:
        mapper.bar.close()
    best = min(history, key=lambda h: h["objective"])
    if not result.success:
        # said once the command has ended whole: an interrupted one did not stop by itself
        interrupts.warn_at_end(
            log, "optimize: stopped after %d generations without converging (%s); the best "
            "schedule so far is kept: raise --maxiter to go on", mapper.generation - 1,
            result.message)
    return OptimizationResult(np.asarray(result.x), float(result.fun), tuple(objective.names),
                              best, history, str(result.message), bool(result.success))
