"""``mrcal optimize``: the current schedule that minimises the peak orbit of the run-up under a
cap on the peak transmitted force (differential evolution; see :mod:`mrcal.studies.optimize`).

Writes ``best_schedule.toml`` (the [current] fragment: it runs with ``--config``),
``best_config.toml`` (the whole configuration with it), ``history.csv`` (every evaluation),
``history.png``, ``optimize.json`` and ``best/``, the report of the best schedule (``mrcal run``
of best_config.toml, or its run-ups with the same law when the law is not the FEM's).
"""

import dataclasses
import logging
import math
from pathlib import Path

from mrcal.errors import ConfigError
from mrcal.studies.study_command import add_executor_arguments
from mrcal.stages import COMMANDS

log = logging.getLogger("mrcal")

HELP = COMMANDS["optimize"].help
# run-ups an optimisation may cost unless --max-evaluations says more (as a study's max_points:
# --popsize 100000 is refused with its cost estimate instead of running for weeks)
DEFAULT_MAX_EVALUATIONS = 2000


def add_arguments(parser):
    parser.add_argument("--quick", action="store_true",
                        help="run-ups 4 times faster and the quick calibration: a smoke test")
    parser.add_argument("--calibration", metavar="SOURCE", default="fem",
                        help="the induction law: fem (computed once, default), config (the "
                             "[damper] X1, X2) or a calibration.json")
    parser.add_argument("--force-cap-N", metavar="F", type=float,
                        help="cap on the peak transmitted force [N] (default: that of the "
                             "configuration's own controlled schedule)")
    parser.add_argument("--bound", metavar="NAME=LOW:HIGH", action="append", default=[],
                        help="bounds of a variable: start_rad_per_s, end_rad_per_s, high_A, "
                             "low_A (and rise_rad_per_s, fall_rad_per_s with --ramp)")
    parser.add_argument("--ramp", action="store_true",
                        help="optimise the widths of the ramp up and down too")
    parser.add_argument("--popsize", metavar="N", type=int, default=5,
                        help="population per variable (default 5: 20 candidates a generation)")
    parser.add_argument("--maxiter", metavar="N", type=int, default=8,
                        help="most generations after the first (default 8)")
    parser.add_argument("--seed", metavar="N", type=int, default=0, help="optimiser seed")
    parser.add_argument("--max-evaluations", metavar="N", type=int,
                        default=DEFAULT_MAX_EVALUATIONS,
                        help="the most run-ups the optimisation may cost (popsize x variables "
                             f"x (maxiter + 1); default {DEFAULT_MAX_EVALUATIONS})")
    add_executor_arguments(parser)


@dataclasses.dataclass(frozen=True)
class OptimizeCommand:
    quick: bool
    calibration: object
    force_cap_N: float | None
    bounds: dict
    ramp: bool
    options: object
    executor: object
    argv: tuple
    max_evaluations: int = DEFAULT_MAX_EVALUATIONS


def _bounds(texts):
    bounds = {}
    for text in texts:
        name, sep, span = text.partition("=")
        low, colon, high = span.partition(":")
        try:
            bounds[name.strip()] = (float(low), float(high))
        except ValueError:
            raise ConfigError(f"--bound {text}: expected NAME=LOW:HIGH, e.g. "
                              "high_A=1.5:2.0") from None
        if not sep or not colon:
            raise ConfigError(f"--bound {text}: expected NAME=LOW:HIGH")
    return bounds


def options_from(args):
    """The typed options of the parsed command line."""
    from mrcal.studies.executors import executor_from, positive_integer
    from mrcal.studies.optimize import OptimizeOptions
    from mrcal.studies.spec import calibration_source

    if args.force_cap_N is not None and not (math.isfinite(args.force_cap_N)
                                             and args.force_cap_N > 0):
        raise ConfigError(f"--force-cap-N: must be a positive number, got {args.force_cap_N}")
    return OptimizeCommand(
        bool(args.quick), calibration_source(args.calibration, "--calibration"),
        args.force_cap_N, _bounds(args.bound), bool(args.ramp),
        OptimizeOptions(popsize=args.popsize, maxiter=args.maxiter, seed=args.seed),
        executor_from(args.executor, args.workers, args.scheduler), tuple(args.argv),
        positive_integer(args.max_evaluations, "--max-evaluations"))


def check(study, command):
    """The bounds against the configuration, its own schedule within them, and the cost."""
    from mrcal.config.schema.dynamics import resolved_scenario
    from mrcal.studies.optimize import default_space
    from mrcal.studies.spec import WALL_PER_SIMULATED_S, warn_linear_law

    warn_linear_law(study, command.calibration, "--calibration")
    space = default_space(study, command.ramp, command.bounds)
    if command.force_cap_N is None and space.x_of(space.fixed) is None:
        outside = [f"{n} = {getattr(space.fixed, n):g}" for n, (lo, hi) in space.bounds.items()
                   if not lo <= getattr(space.fixed, n) <= hi]
        option = "--bound" if outside and command.bounds else "--force-cap-N"
        raise ConfigError(f"{option}: the configuration's own controlled schedule "
                          + (f"({', '.join(outside)}) lies outside the bounds" if outside else
                             "is not of the window form")
                          + "; give --force-cap-N F, or bounds that include it")
    count = command.options.evaluations(len(space.names))
    if count > command.max_evaluations:
        end_time = resolved_scenario(study, quick=command.quick).end_time
        hours = count * end_time * WALL_PER_SIMULATED_S / 3600
        raise ConfigError(f"--popsize {command.options.popsize} --maxiter "
                          f"{command.options.maxiter}: up to {count} run-ups (about {hours:.3g} "
                          f"core-hours), above the limit --max-evaluations = "
                          f"{command.max_evaluations}; raise it if you mean it")


def _law(study, command):
    from mrcal.calibration.record import load_law
    from mrcal.stages.calibrate import CalibrateOptions, calibrate
    from mrcal.studies.spec import CalibrationFile, FemCalibration

    if isinstance(command.calibration, FemCalibration):
        calibration = calibrate(study, CalibrateOptions(quick=command.quick))
        log.info("calibration: X1 = %.4g A/T, X2 = %.4g A/(T m)", calibration.X1,
                 calibration.X2)
        return calibration.law
    if isinstance(command.calibration, CalibrationFile):
        return load_law(command.calibration.path)
    return None


def execute(study, out, command):
    """Optimise, then write the schedule, its report and the history into ``out``."""
    from mrcal.io.folder import result_folder
    from mrcal.io.output import write_json
    from mrcal.io.provenance import write_run_info
    from mrcal.studies.optimize import ScheduleObjective, default_space, optimize

    space = default_space(study, command.ramp, command.bounds)
    objective = ScheduleObjective(study, space, _law(study, command), command.quick)
    x0 = space.x_of(space.fixed)
    reference = _reference(objective, x0, command)
    objective = dataclasses.replace(
        objective, force_cap_N=command.force_cap_N or reference["peak_force_N"],
        amplitude_scale_m=reference.get("peak_amplitude_m") or objective.amplitude_scale_m)
    log.info("optimising %s within %s; force cap %.1f N", ", ".join(space.names),
             space.bounds, objective.force_cap_N)
    result = optimize(objective, command.executor, command.options, x0=x0)
    window = space.window(result.x)
    best_study = study.with_values(window.values())
    with result_folder(out, nested=False) as out:
        write_run_info(out, study, command.argv)
        _write_outputs(out, study, best_study, window, result, objective)
        report = _best_report(best_study, out / "best", command, objective)
        summary = _summary(result, reference, objective, space, report, command)
        write_json(out / "optimize.json", summary)
    log.info("best: %s -> peak orbit %.1f µm, peak force %.1f N (reference %.1f µm, %.1f N)",
             result.best, result.record.get("peak_amplitude_m", math.nan) * 1e6,
             result.record.get("peak_force_N", math.nan),
             reference.get("peak_amplitude_m", math.nan) * 1e6,
             reference.get("peak_force_N", math.nan))
    return {k: summary[k] for k in ("best", "best_record", "reference")}


def _reference(objective, x0, command):
    """The record of the configuration's own schedule (the hand choice), evaluated once."""
    if x0 is None:
        return {}

    record = dict(objective(x0).record)
    if record.get("status") != "done":
        if command.force_cap_N is None:
            raise ConfigError(f"--force-cap-N: needed; the configuration's own schedule did "
                              f"not run: {record.get('error')}")
        return {}
    return record


def _write_outputs(out, study, best_study, window, result, objective):
    import numpy as np

    from mrcal.io.output import save_figure, write_csv, write_text

    write_text(out / "best_schedule.toml", window.fragment())
    write_text(out / "best_config.toml", best_study.to_toml())
    names = ["evaluation", "generation", *result.names, "objective", "status",
             "peak_amplitude_m", "peak_amplitude_speed_rad_per_s", "peak_force_B1_N",
             "peak_force_B2_N", "peak_force_N", "wall_time_s", "error"]
    write_csv(out / "history.csv", {n: np.array([_cell(h.get(n)) for h in result.history],
                                                dtype=object) for n in names})
    if study.si("outputs")["figures"]:
        save_figure(_history_figure(result, objective), out / "history.png",
                    dpi=int(study.si("outputs")["dpi"]))


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.12g}"
    return " ".join(str(value).split())


def _history_figure(result, objective):
    fig = result.plot()
    fig.axes[0].set_title(f"differential evolution, force cap {objective.force_cap_N:.1f} N")
    return fig


def _best_report(best_study, folder, command, objective):
    """The report of the best schedule: ``mrcal run`` when the law is the FEM's, else its
    run-ups (campbell, simulate, report) with the optimisation's law."""
    from mrcal.stages.run import RunOptions, run
    from mrcal.studies.spec import CalibrationFile, FemCalibration
    from mrcal.studies.work import PointTask, run_point

    if isinstance(command.calibration, FemCalibration):
        summary = run(best_study, folder, RunOptions(quick=command.quick),
                      argv=(*command.argv, "(best schedule)"))
        return {"folder": str(folder), "report": summary.get("report"),
                "error": summary.get("error")}
    file = command.calibration.path if isinstance(command.calibration, CalibrationFile) \
        else None
    row = run_point(PointTask("best", {}, best_study, folder, command.quick, False,
                              "file" if file else "config", file, None, command.argv))
    return {"folder": str(folder), "report": str(folder / "report.html"),
            "error": row.get("error")}


def _summary(result, reference, objective, space, report, command):
    return {"best": result.best, "best_value": result.value, "best_record": result.record,
            "reference": reference, "force_cap_N": objective.force_cap_N,
            "amplitude_scale_m": objective.amplitude_scale_m, "penalty": objective.penalty,
            "bounds": {k: list(v) for k, v in space.bounds.items()},
            "evaluations": len(result.history), "message": result.message,
            "options": dataclasses.asdict(command.options), "quick": command.quick,
            "calibration": command.calibration.label, "executor": repr(command.executor),
            "report": report}
