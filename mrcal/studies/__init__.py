"""Parameter studies and the optimised current schedule, on a process pool or a Dask cluster.

- :func:`parse_study_file` reads a study file into a :class:`StudySpec` (grid, random or
  Latin-hypercube sample over configuration keys);
- :func:`run_study` runs it on an executor (:class:`LocalExecutor`, :class:`DaskExecutor`);
- :func:`optimize` minimises an objective object (:class:`ScheduleObjective`: the peak orbit
  of the controlled run-up under a cap on the transmitted force) with differential evolution,
  evaluating each generation on the same executors.

The names are imported on first use: the subcommands ``mrcal study`` and ``mrcal optimize``
(:mod:`mrcal.studies.study_command`, :mod:`mrcal.studies.optimize_command`) live in this
package, and their ``--help`` must not pay for the runner, which imports every stage.
"""

import importlib

_HOMES = {"DaskExecutor": "executors", "LocalExecutor": "executors", "StudyOptions": "runner",
          "StudyResult": "runner", "run_study": "runner", "Grid": "spec", "Sample": "spec",
          "StudySpec": "spec", "parse_study_file": "spec"}

__all__ = sorted(_HOMES)


def __getattr__(name):
    if name not in _HOMES:
        raise AttributeError(f"module 'mrcal.studies' has no attribute {name!r}")
    return getattr(importlib.import_module(f"mrcal.studies.{_HOMES[name]}"), name)


def __dir__():
    return sorted({*globals(), *__all__})
