"""The public library API: the same chain as the command line, for scripts and notebooks.

Each function computes and returns a result object; nothing is written until that object's
``save(folder)``, which writes exactly the files of the matching subcommand::

    import mrcal
    study = mrcal.Study.default().with_values({"rotor.mass_kg": 25})
    cal = mrcal.calibrate(study)               # Calibration: .X1, .X2 (SI), .law, .table, .fit
    camp = mrcal.campbell(study)               # CampbellResult: .speeds, .critical_speeds, ...
    runs = mrcal.simulate(study, law=cal.law)  # RunUps: runs["1A"].column("journal_y_B2_m")
    cal.save("out/cal"); runs.save("out/sim")
    fig = runs.plot_overlay()                  # a matplotlib Figure; pyplot is never touched

Every result has ``.plot()`` (a matplotlib Figure that shows itself inline in a notebook), a
one-line ``repr`` and a notebook display (summary table and figure): mrcal.io.notebook.

``mrcal.run(study, out)`` is the whole chain with its report and resume; it writes as it goes.
Parameter studies and the optimised schedule run on an executor (a process pool or Dask)::

    spec = mrcal.parse_study_file("study.toml")
    result = mrcal.run_study(spec, "out/study", mrcal.LocalExecutor(4))  # .rows, .page
"""

from mrcal.config import Study
from mrcal.errors import ConfigError
from mrcal.stages.bearing import BearingMap, bearing_coefficients, ross_bearing
from mrcal.stages.calibrate import CalibrateOptions, Calibration, calibrate
from mrcal.stages.campbell import CampbellResult, campbell
from mrcal.stages.compare import Comparison, compare
from mrcal.stages.mesh import MeshOptions, MeshResult, mesh
from mrcal.stages.run import RunOptions, run
from mrcal.stages.simulate import RunStopped, RunUpCase, RunUps, SimulateOptions, simulate
from mrcal.studies import (DaskExecutor, LocalExecutor, StudyOptions, StudyResult, StudySpec,
                           parse_study_file, run_study)
from mrcal.studies.optimize import (ControlWindow, OptimizationResult, OptimizeOptions,
                                    ScheduleObjective, default_space, optimize)

__all__ = ["CalibrateOptions", "Calibration", "CampbellResult", "Comparison", "ConfigError",
           "ControlWindow", "DaskExecutor", "LocalExecutor", "MeshOptions", "MeshResult",
           "OptimizationResult", "OptimizeOptions", "RunOptions", "RunStopped", "RunUpCase",
           "RunUps", "ScheduleObjective", "SimulateOptions", "Study", "StudyOptions",
           "StudyResult", "StudySpec", "calibrate", "campbell", "compare", "default_space",
           "mesh", "optimize", "parse_study_file", "run", "run_study", "simulate",
           "BearingMap", "bearing_coefficients", "ross_bearing"]
