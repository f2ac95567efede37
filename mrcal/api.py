"""The public library API: the same chain as the command line, for scripts and notebooks.

Each function computes and returns a result object; nothing is written until that object's
``save(folder)``, which writes exactly the files of the matching subcommand::

    import mrcal
    study = mrcal.Study.default().with_values({"rotor.mass_kg": 25})
    cal = mrcal.calibrate(study)               # Calibration: .X1, .X2 (SI), .law, .table, .fit
    camp = mrcal.campbell(study)               # CampbellResult: .speeds, .critical_speeds, ...
    runs = mrcal.simulate(study, law=cal.law)  # RunUps: runs["low"].column("journal_y_B2_m")
    cal.save("out/cal"); runs.save("out/sim")
    fig = runs.plot_overlay()                  # a matplotlib Figure; pyplot is never touched

Every result has ``.plot()`` (a matplotlib Figure that shows itself inline in a notebook), a
one-line ``repr`` and a notebook display (summary table and figure): mrcal.io.notebook.

``mrcal.run(study, out)`` is the whole chain with its report and resume; it writes as it goes.
Parameter studies and the optimised schedule run on an executor (a process pool or Dask)::

    spec = mrcal.parse_study_file("study.toml")
    result = mrcal.run_study(spec, "out/study", mrcal.LocalExecutor(4))  # .rows, .page

A user's own speed profile, rheology, yield-stress law, B-H curve, coil model or executor
becomes a configuration choice through :mod:`mrcal.plugins` (``mrcal.plugins.speed_profiles
.register(name, builder)``, or an entry point of an installed package): docs/extending.md.
"""

from __future__ import annotations

import functools
import inspect
import operator
import os
from collections.abc import Callable
from typing import Any

from dynamics import InductionLaw
from mrcal.config import Study
from mrcal.errors import ArgumentError, ConfigError, short_repr
from mrcal.stages import calibrate as _calibrate, campbell as _campbell, compare as _compare
from mrcal.stages import bearing as _bearing, mesh as _mesh, run as _run, simulate as _simulate
from mrcal.stages.bearing import BearingMap
from mrcal.stages.calibrate import CalibrateOptions, Calibration
from mrcal.stages.campbell import CampbellResult
from mrcal.stages.compare import Comparison
from mrcal.stages.mesh import MeshOptions, MeshResult
from mrcal.scenario import CurrentCase, Scenario
from mrcal.stages.run import RunOptions
from mrcal.stages.simulate import RunStopped, RunUpCase, RunUps, SimulateOptions
from mrcal import plugins
from mrcal import studies as _studies
from mrcal.studies import (DaskExecutor, LocalExecutor, StudyOptions, StudyResult, StudySpec)
from mrcal.studies.executors import Executor
from mrcal.studies import optimize as _optimize
from mrcal.studies.optimize import (ControlWindow, OptimizationResult, OptimizeOptions,
                                    ScheduleObjective, ScheduleSpace, default_space)

# --------------------------------------------------------------------------- argument checks
# Every public function checks its arguments at entry and raises ArgumentError (a ValueError
# and a TypeError) naming the argument; the configuration itself is checked by the same
# validation as the command line (Study.with_values, mrcal.config.schema.validate).


Check = Callable[[str, Any], Any]
"""An argument check: ``check(argument name, value) -> value`` or ArgumentError; its
``annotation`` (what it accepts) becomes the argument's type hint in :func:`_checked`."""


def _accepts(annotation: Any) -> Callable[[Check], Check]:
    """Decorator: the check accepts values of ``annotation``."""
    def mark(check):
        check.annotation = annotation
        return check
    return mark


def _kind(*kinds: type, hint: str = "") -> Check:
    """A check that the argument is an instance of one of ``kinds``."""
    names = " or ".join("None" if k is type(None) else k.__name__ for k in kinds)

    def check(name, value):
        if not isinstance(value, kinds):
            raise ArgumentError(f"{name}: expected {names}{hint}, got "
                                f"{type(value).__name__} {short_repr(value)}")
        return value
    check.annotation = functools.reduce(operator.or_, kinds)
    return check


_STUDY = _kind(Study, hint=" (e.g. mrcal.Study.default() or mrcal.Study.from_toml(path))")


@_accepts(Executor)
def _executor(name: str, value: Any) -> Executor:
    """An executor: mrcal.LocalExecutor, mrcal.DaskExecutor or any object of the Executor
    contract (a context manager with ``completed`` and ``map``)."""
    return _kind(Executor, hint=" (mrcal.LocalExecutor, mrcal.DaskExecutor or an object with "
                 "__enter__, __exit__, completed and map)")(name, value)


_EXECUTOR = _executor


@_accepts(str | os.PathLike)
def _folder(name: str, value: Any) -> str | os.PathLike:
    """A folder argument: a non-empty str or path-like."""
    if not isinstance(value, (str, os.PathLike)) or not os.fspath(value):
        raise ArgumentError(f"{name}: expected the path of a folder (str or pathlib.Path), "
                            f"got {short_repr(value)}")
    return value


@_accepts(InductionLaw | Calibration | None)
def _law(name: str, value: Any) -> InductionLaw | None:
    """An induction law, or a Calibration (its ``.law``), or None."""
    if isinstance(value, Calibration):
        return value.law
    return _kind(InductionLaw, type(None), hint=" (e.g. mrcal.calibrate(study).law)")(name,
                                                                                      value)


@_accepts(Calibration | dict | str | os.PathLike)
def _calibration(name: str, value: Any) -> Calibration | dict | str | os.PathLike:
    """A Calibration, a calibration record (checked as a calibration.json is) or its path."""
    from mrcal.calibration.record import check_record

    _kind(Calibration, dict, str, os.PathLike,
          hint=" (a Calibration, its record or its file)")(name, value)
    if isinstance(value, dict):
        check_record(value, option=name)
    return value


@_accepts(MeshOptions)
def _mesh_options(name: str, value: Any) -> MeshOptions:
    _kind(MeshOptions)(name, value)
    _kind(int, float, hint=" (m)")(f"{name}.eccentricity", value.eccentricity)
    return value


@_accepts(Callable[..., float])
def _objective(name: str, value: Any) -> Callable[..., float]:
    """An objective of :func:`optimize`: a callable with ``names`` and ``bounds``."""
    if not callable(value) or not all(hasattr(value, a) for a in ("names", "bounds")):
        raise ArgumentError(f"{name}: expected a callable with names and bounds (e.g. "
                            f"mrcal.ScheduleObjective), got {type(value).__name__}")
    return value


def _checked(function: Callable[..., Any], returns: Any, **checks: Check) -> Callable[..., Any]:
    """``function`` with its arguments checked by ``checks`` (argument name -> check), typed:
    each checked argument is annotated with what its check accepts, the result with
    ``returns`` (the signature ``help()`` and an editor show, and ``typing.get_type_hints``)."""
    signature = inspect.signature(function)

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        try:
            bound = signature.bind(*args, **kwargs)
        except TypeError as error:
            raise ArgumentError(f"{function.__name__}: {error}") from None
        bound.apply_defaults()
        for name, check in checks.items():
            bound.arguments[name] = check(name, bound.arguments[name])
        return function(*bound.args, **bound.kwargs)

    hints = {name: check.annotation for name, check in checks.items()}
    wrapper.__signature__ = signature.replace(
        parameters=[p.replace(annotation=hints.get(p.name, p.annotation))
                    for p in signature.parameters.values()], return_annotation=returns)
    wrapper.__annotations__ = {**function.__annotations__, **hints, "return": returns}
    return wrapper


calibrate = _checked(_calibrate.calibrate, Calibration, study=_STUDY,
                     options=_kind(CalibrateOptions))
campbell = _checked(_campbell.campbell, CampbellResult, study=_STUDY)
compare = _checked(_compare.compare, Comparison, calibration=_calibration)
mesh = _checked(_mesh.mesh, MeshResult, study=_STUDY, options=_mesh_options)
simulate = _checked(_simulate.simulate, RunUps, study=_STUDY, law=_law,
                    options=_kind(SimulateOptions))
resolve_scenario = _checked(_simulate.resolve_scenario, Scenario, study=_STUDY, law=_law,
                            options=_kind(SimulateOptions))
run = _checked(_run.run, dict, study=_STUDY, out=_folder, options=_kind(RunOptions))
parse_study_file = _checked(_studies.parse_study_file, StudySpec, path=_kind(str, os.PathLike))
run_study = _checked(_studies.run_study, StudyResult, spec=_kind(StudySpec), out=_folder,
                     executor=_EXECUTOR, options=_kind(StudyOptions))
default_space = _checked(default_space, ScheduleSpace, study=_STUDY)
bearing_coefficients = _checked(_bearing.bearing_coefficients, BearingMap, study=_STUDY,
                                law=_law)
ross_bearing = _checked(_bearing.ross_bearing, Any, study=_STUDY, law=_law)  # ross.BearingElement
optimize = _checked(_optimize.optimize, OptimizationResult, objective=_objective,
                    executor=_EXECUTOR, options=_kind(OptimizeOptions))

__all__ = ["ArgumentError", "CalibrateOptions", "Calibration", "CampbellResult", "Comparison",
           "ConfigError", "ControlWindow", "DaskExecutor", "LocalExecutor", "MeshOptions",
           "MeshResult", "OptimizationResult", "OptimizeOptions", "RunOptions", "RunStopped",
           "RunUpCase", "RunUps", "ScheduleObjective", "SimulateOptions", "Study",
           "StudyOptions", "StudyResult", "StudySpec", "calibrate", "campbell", "compare",
           "default_space", "mesh", "optimize", "parse_study_file", "run", "run_study",
           "simulate", "BearingMap", "bearing_coefficients", "ross_bearing", "Executor",
           "plugins", "Scenario", "CurrentCase", "resolve_scenario"]
