"""``mrcal simulate``: run-ups of the rigid rotor on its two MR dampers (paper section 5).

:func:`simulate` computes and writes nothing. :meth:`RunUps.save` writes one CSV per case
(``case_<name>.csv``, SI columns), ``summary.json`` (peak amplitude and its speed, peak
transmitted force, critical speeds, the paper's findings (mrcal.report.findings.FINDINGS) with their
numbers, margins and verdicts) and figures like the paper's figures 11,
13-18 plus an overlay of the cases. If the film closes or the solver stalls or fails,
:func:`simulate` raises :class:`RunStopped`, whose ``partial`` holds the cases so far (the
stopped one up to its last sample); saving it writes them, and the command exits 1. The cases
are integrated at the same time in forked processes (:func:`_integrate_concurrently`).
"""

from __future__ import annotations

import dataclasses
import logging
import multiprocessing
import os
import threading
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dynamics.errors import FilmContactError
from dynamics.film.law import InductionLaw
from dynamics.rotor.integrate import IntegrationFailure
from dynamics.rotor.stick import integration
from dynamics.rotor.runup import RunUp
from dynamics.rotor import response
from mrcal.calibration.record import load_law
from mrcal.config.schema.dynamics import QUICK_TIME_SCALE, build_scenario
from mrcal.config.schema.magnetics import asks_for_nonlinear_magnetics
from mrcal.errors import ConfigError
from mrcal.io.output import save_figure, write_csv, write_json
from mrcal.io import interrupts, progress
from mrcal.io.progress import bar
from mrcal.io.folder import result_folder
from mrcal.io.notebook import Displayed, inline
from mrcal.io.provenance import write_run_info
from mrcal.scenario import PAPER_ROLES
from mrcal.report import findings
from mrcal.stages import COMMANDS
from mrcal.stages.coil_drive import (coil_response, drive_summary, peaks_side_by_side,
                                     switch_delays)

if TYPE_CHECKING:  # names of the annotations only (matplotlib loads on first figure)
    from matplotlib.figure import Figure

log = logging.getLogger("mrcal")

HELP = COMMANDS["simulate"].help

CHUNKS = 40  # progress-bar steps per case


@dataclasses.dataclass(frozen=True)
class SimulateOptions:
    """Options of a set of run-ups that are not part of the study.

    Parameters
    ----------
    quick : bool
        The whole speed profile 4 times faster (ramp and hold times scaled by 0.25).
    """

    quick: bool = False


@dataclasses.dataclass(frozen=True, repr=False)
class RunUpCase(Displayed):
    """One run-up: its output columns (SI, units in the names) and its summary.

    Attributes
    ----------
    name : str
        The case's role: "low", "high", "controlled" or "time_table".
    label : str
        The case as a reader sees it ("1 A", "2 A", "controlled", "time table").
    columns : dict of ndarray
        Output columns of :func:`dynamics.rotor.integrate.outputs`, shape (samples,) each.
    summary : dict
        Peak amplitude (m) and its speed (rad/s), peak transmitted force (N), solver counts,
        ``complete`` (False for a case stopped before its end time).
    """

    name: str
    columns: dict
    summary: dict
    label: str = ""

    @property
    def time(self) -> np.ndarray:
        """Sample times, s, shape (samples,)."""
        return self.columns["time_s"]

    def column(self, name: str) -> np.ndarray:
        """The output column ``name`` (e.g. ``"journal_y_B2_m"``), SI, shape (samples,)."""
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"{name}: no such column; columns are {', '.join(self.columns)}") \
                from None

    def plot(self) -> Figure:
        """Orbit radius and transmitted force of this case against speed, a Figure."""
        from mrcal.report.runup_figures import figure_overlay
        return inline(figure_overlay({self.label or self.name: self.columns},
                                     {"forward_rad_per_s": [], "backward_rad_per_s": []}))

    def _headline(self):
        return f"{self.label or self.name!r}, " + _peaks(self.summary)

    def _summary_rows(self):
        return _peak_rows(self.label or self.name, self.summary)


@dataclasses.dataclass(frozen=True, repr=False)
class RunUps(Displayed, Mapping):
    """The run-ups of a study, by case role, with the summary of all of them.

    ``runs["low"]`` is a :class:`RunUpCase`; ``runs.summary`` is the content of summary.json
    (with the resolved scenario under ``"scenario"``); ``runs.scenario`` is the
    :class:`~mrcal.scenario.Scenario` they ran.
    """

    study: object
    scenario: object
    cases: dict
    summary: dict
    coil: dict = dataclasses.field(default_factory=dict)  # case -> coil columns ('rl' only)

    def __getitem__(self, name: str) -> RunUpCase:
        try:
            return self.cases[name]
        except KeyError:
            raise KeyError(f"{name!r}: no such case; the cases are named by role: "
                           f"{', '.join(self.cases) or 'none'}") from None

    def __iter__(self):
        return iter(self.cases)

    def __len__(self):
        return len(self.cases)

    @property
    def columns(self) -> dict[str, dict[str, np.ndarray]]:
        """``{case role: output columns}``."""
        return {name: case.columns for name, case in self.cases.items()}

    def figures(self) -> dict[str, Figure]:
        """``{file name: Figure}``: the paper's figures 10 (the rotor), 11, 13-18 and the
        overlay."""
        from mrcal.report.runup_figures import runup_figures
        return {**runup_figures(self.columns, self.summary["critical_speeds"],
                                self.scenario.labels),
                "fig10_rotor.png": self.rotor_figure()}

    def rotor_figure(self) -> Figure:
        """The rotor on its supports and dampers, to scale (paper fig. 10), a Figure."""
        from mrcal.stages.campbell import rotor_figure
        return rotor_figure(self.scenario)

    def plot_overlay(self) -> Figure:
        """Orbit radius and transmitted force of every case against speed, as a Figure."""
        from mrcal.report.runup_figures import by_label, figure_overlay
        return inline(figure_overlay(by_label(self.columns, self.scenario.labels),
                                     self.summary["critical_speeds"]))

    def plot(self) -> Figure:
        """Orbit radius and transmitted force of every case against speed, a Figure (same as
        :meth:`plot_overlay`)."""
        return self.plot_overlay()

    def _headline(self):
        return "; ".join(f"{case.label or name}: {_peaks(case.summary)}"
                         for name, case in self.items())

    def _summary_rows(self):
        return [row for name, case in self.items()
                for row in _peak_rows(case.label or name, case.summary)]

    def save(self, folder: str | os.PathLike, argv: Sequence[str] = ("simulate",)) -> None:
        """Write every file of ``mrcal simulate`` into ``folder`` (made if missing)."""
        outputs_section = self.study.si("outputs")
        complete = all(case.summary.get("complete") for case in self.values())
        with result_folder(folder) as folder:
            write_run_info(folder, self.study, argv)
            for name, case in self.cases.items():
                if case.columns:
                    write_csv(folder / f"case_{name}.csv", case.columns)
            for name, columns in self.coil.items():
                write_csv(folder / f"coil_{name}.csv", columns)
            write_json(folder / "summary.json", self.summary)
            if outputs_section["figures"] and self.cases and complete:
                figures = self.figures()
                if self.coil:
                    from mrcal.report.coil_figures import figure_coil
                    figures["coil_current.png"] = figure_coil(self.coil)
                for name, fig in figures.items():
                    save_figure(fig, folder / name, dpi=int(outputs_section["dpi"]))


def _peaks(summary):
    if "peak_amplitude_m" not in summary:
        return "no samples"
    return (f"peak orbit {summary['peak_amplitude_m'] * 1e6:.1f} µm at "
            f"{summary['peak_amplitude_speed_rad_per_s']:.1f} rad/s, peak force "
            f"{summary['peak_transmitted_force_N']:.1f} N")


def _peak_rows(name, summary):
    return [(f"{name}: peak orbit radius", summary.get("peak_amplitude_m", float("nan")) * 1e6,
             "µm"),
            (f"{name}: at speed", summary.get("peak_amplitude_speed_rad_per_s"), "rad/s"),
            (f"{name}: peak transmitted force", summary.get("peak_transmitted_force_N"), "N")]


class RunStopped(RuntimeError):
    """A case stopped before its end time (film contact, a stalled or failed solver): a failed
    computation, not a bad input. ``partial`` is the :class:`RunUps` reached so far, ``case``
    the name of the case that stopped."""

    def __init__(self, message, partial, case):
        super().__init__(message)
        self.partial = partial
        self.case = case


# --------------------------------------------------------------------------- running


def critical_speeds(scenario):
    """Forward/backward critical speeds on the cage springs and with locked dampers, rad/s."""
    from dynamics.rotor.campbell import campbell, locked_campbell

    free = campbell(scenario.rotor, scenario.campbell_speeds)
    locked = locked_campbell(scenario.rotor, scenario.bearing_stiffness)
    return {"forward_rad_per_s": list(free.forward_critical),
            "backward_rad_per_s": list(free.backward_critical),
            "locked_forward_rad_per_s": list(locked.forward_critical),
            "locked_backward_rad_per_s": list(locked.backward_critical)}


def run_case(scenario, system, name):
    """Integrate one case under a progress bar of simulated seconds, with the speed reached;
    returns its :class:`RunUpResult`. The integration is the one the films need
    (:func:`dynamics.rotor.stick.integration`: stick-slip for the Bingham film)."""
    run = integration(system, scenario.settings, scenario.end_time)
    stops = np.linspace(0.0, scenario.end_time, CHUNKS + 1)[1:]
    shown = bar(scenario.end_time, desc=f"simulate {name}", unit="s simulated")
    try:
        reached = 0.0
        for stop in stops:
            run.advance_to(stop)
            shown.update(stop - reached)
            shown.set_postfix_str(f"{float(scenario.speed.omega_at(stop)):.0f} rad/s")
            reached = stop
    finally:
        shown.close()
    return run.result()


def case_summary(columns, result):
    """Peak numbers and solver statistics of one case."""
    return {**response.peak(columns), "complete": result.complete,
            "simulated_time_s": float(result.time[-1]), "wall_time_s": result.wall_time,
            "rhs_evaluations": result.n_rhs, "jacobian_evaluations": result.n_jac,
            "steps": result.n_steps}


def resolve_scenario(study, law=None, options=SimulateOptions()):
    """The resolved :class:`~mrcal.scenario.Scenario` that :func:`simulate` would run: the
    rotor, the damper with its laws, the profiles, the cases by role and the derived facts
    (``.speed_range``, ``.can_stick``, ``.summary()``); computes nothing.

    Parameters
    ----------
    study : mrcal.config.Study
    law : dynamics.InductionLaw, optional
        B(h, I); default the [damper] X1, X2 of the study.
    options : SimulateOptions
    """
    return build_scenario(study, law, options.quick)


def simulate(study, law=None, options=SimulateOptions()):
    """Run the run-up cases of ``study``; writes no file.

    Parameters
    ----------
    study : mrcal.config.Study
    law : dynamics.InductionLaw, optional
        The induction law B(h, I), e.g. ``mrcal.calibrate(study).law``; default: the [damper]
        X1, X2 of the study.
    options : SimulateOptions

    Returns
    -------
    RunUps
        ``runs["low"].time``, ``runs["low"].column("journal_y_B2_m")``, ``runs.summary``.

    Raises
    ------
    RunStopped
        When a case stops early; its ``partial`` holds what was reached.
    """
    return run_scenario(build_scenario(study, law, options.quick), study)


def run_scenario(scenario, study):
    """Run the current cases of a resolved :class:`~mrcal.scenario.Scenario`.

    ``study`` is kept for the files only (the saved configuration, the outputs section): the
    run reads nothing of it.
    """
    generic = scenario.damper.generic_path
    if generic:
        log.info("the film force takes the generic (Python) path, about 20 times slower: %s",
                 generic)
    summary = {"quick": scenario.time_scale != 1.0, "law": scenario.law.summary(),
               "damper_model": scenario.damper.model, "scenario": scenario.summary(),
               "critical_speeds": critical_speeds(scenario), "cases": {}}
    cases, coil = {}, {}
    started = time.perf_counter()
    currents = {role: case.profile if scenario.drive is None
                else coil_response(scenario, case.profile)
                for role, case in scenario.cases.items()}
    outcomes = _integrate_concurrently(study, scenario, currents)
    for role, current in currents.items():
        cases[role] = _run(study, scenario, summary, cases, role, current, outcomes.get(role))
        summary["cases"][role] = cases[role].summary
        if scenario.drive is not None:
            coil[role] = current.columns(cases[role].time)
    if scenario.drive is not None:
        summary["coil"] = _coil_summary(study, scenario, summary, cases, coil)
    summary["wall_time_s"] = time.perf_counter() - started
    summary.update(_findings(scenario, cases, summary["critical_speeds"]))
    return RunUps(study, scenario, cases, summary, coil)


def _run(study, scenario, summary, cases, name, current, outcome=None):
    """The :class:`RunUpCase` of one case driven by ``current`` (raises RunStopped), from its
    ``outcome`` (:func:`_integrated`) when it was integrated already."""
    outcome = outcome or _integrated(study, scenario, name, current)
    if outcome[0] == "stopped":
        raise _stopped(study, scenario, summary, cases, name, _system(scenario, current),
                       *outcome[1:])
    return outcome[1]


def _system(scenario, current):
    """The run-up of the scenario's rotor on its two dampers, driven by ``current``."""
    return RunUp(scenario.rotor, (scenario.damper, scenario.damper), scenario.speed, current,
                 scenario.min_film)


def _integrated(study, scenario, name, current):
    """One case integrated and its outputs computed: ("done", RunUpCase), or ("stopped",
    message, partial RunUpResult) when it stopped early (plain values, which a pool worker
    returns whole)."""
    system = _system(scenario, current)
    log.info("case %s: integrating %.3g s of run-up", name, scenario.end_time)
    try:
        result = run_case(scenario, system, name)
    except (FilmContactError, IntegrationFailure) as error:
        return "stopped", _explained(study, scenario, error), error.partial
    columns = result.outputs(system)
    label = scenario.labels.get(name, name)
    case = RunUpCase(name, columns, case_summary(columns, result), label)
    _log_case(case, result.wall_time)
    return "done", case


_JOBS = {}   # the cases of the running pool: forked workers inherit them, nothing is pickled


def _job_in_worker(name):
    return _integrated(*_JOBS[name])


def _worker_start():
    interrupts.in_worker()
    progress.set_enabled(False)      # the workers' bars would overwrite each other


def _load_kernels(scenario, current):
    """Load the compiled kernels of a case (its first step and outputs) in this process
    before it forks: the workers inherit them, where with a cold numba cache each would
    compile its own (20 s of CPU each)."""
    system = _system(scenario, current)
    try:
        run = integration(system, scenario.settings, scenario.end_time)
        run.advance_to(1e-9)              # the first step: right-hand side and Jacobian
        run.result().outputs(system)
    except (FilmContactError, IntegrationFailure):
        pass                              # the case's worker meets it again and reports it


def _integrate_concurrently(study, scenario, currents):
    """``{name: outcome of _integrated}`` of the cases, integrated at the same time in forked
    processes, one per case (at most two per core): each case is one thread of Python with its
    compiled kernel, and they are independent. The cores are shared among them, so the cases
    last about their sum over the cores whatever their lengths (one worker per core would
    leave a core idle while the last case runs). ``{}`` (the caller integrates them in turn)
    with one case or one core, without fork, or in a process that is itself a pool's worker
    (a study's points already fill the cores), or from any thread but the main one."""
    cores = os.cpu_count() or 1
    workers = min(len(currents), 2 * cores)
    # only from the main thread: a thread of an in-process executor (Dask's LocalCluster) may
    # run another simulate at the same time, and a fork of a threaded process is unsafe
    if (cores < 2 or workers < 2 or os.name != "posix"
            or multiprocessing.parent_process() is not None
            or threading.current_thread() is not threading.main_thread()):
        return {}
    _load_kernels(scenario, next(iter(currents.values())))
    _JOBS.clear()
    _JOBS.update({name: (study, scenario, name, current) for name, current in currents.items()})
    try:
        with interrupts.process_pool(workers, multiprocessing.get_context("fork"),
                                     initializer=_worker_start) as pool:
            with interrupts.deferred():
                futures = {name: pool.submit(_job_in_worker, name) for name in currents}
            return {name: future.result() for name, future in futures.items()}
    finally:
        _JOBS.clear()


def _coil_summary(study, scenario, summary, cases, coil):
    """summary.json's "coil": the drive, the controlled case's switch delays and, for the
    paper's three cases, the controlled peaks with the ideal current beside the R-L ones (one
    more run-up; the optimiser's controlled-only runs skip it)."""
    levels = scenario.levels
    out = {"drive": drive_summary(scenario.drive)}
    if "controlled" in coil:
        out["controlled_switch"] = switch_delays(coil["controlled"], levels.low, levels.high)
    if scenario.has_paper_cases:
        ideal = _run(study, scenario, summary, cases, "controlled_ideal",
                     scenario.currents["controlled"])
        out["controlled_peaks"] = peaks_side_by_side(ideal.summary, cases["controlled"].summary)
    return out


def _log_case(case, wall_time):
    s = case.summary
    log.info("%s: peak orbit %.1f µm at %.0f rad/s, peak transmitted force %.1f N (%.1f s)",
             case.label or case.name, s["peak_amplitude_m"] * 1e6,
             s["peak_amplitude_speed_rad_per_s"],
             s["peak_transmitted_force_N"], wall_time)


def _explained(study, scenario, error):
    """The message of a stopped case, naming the integrator key to change if one helps."""
    setting = getattr(error, "setting", None)
    if setting is None:
        return str(error)
    key = study.key("integrator", setting)
    if setting == "max_rhs" and scenario.can_stick:
        return (f'{key}: {error}; set {study.key("damper", "model")} = "bilinear" (the '
                f"regularised film) or raise {key}")
    return f"{key}: {error}"


def _stopped(study, scenario, summary, cases, name, system, message, partial):
    """The :class:`RunStopped` of a case that stopped (``message``, its samples so far in the
    RunUpResult ``partial``): the cases so far, and the stopped one up to its last sample, in
    ``partial``."""
    columns, case = {}, {}
    if partial is not None and partial.time.size:
        columns = partial.outputs(system)
        case = case_summary(columns, partial)
    cases = {**cases, name: RunUpCase(name, columns, {**case, "complete": False,
                                                      "error": message},
                                      scenario.labels.get(name, name))}
    summary = {**summary, "cases": {**summary["cases"], name: cases[name].summary}}
    reached = partial.time[-1] if partial is not None and partial.time.size else 0.0
    return RunStopped(f"case {name}: {message}; the run stopped at t = {reached:.4g} s",
                      RunUps(study, scenario, cases, summary), name)


# the findings of summary.json (findings.FINDINGS): the numbers, the share of each bound left
# and the verdicts (holds, fails, marginal)
FINDING_KEYS = ("findings", "findings_margins", "findings_verdicts")


def _findings(scenario, cases, critical):
    if not scenario.has_paper_cases:
        return {}
    roles = {role: cases[role].columns for role in PAPER_ROLES}
    numbers = findings.finding_numbers(roles, scenario.speed, critical["forward_rad_per_s"],
                               scenario.levels.low)
    rotor = scenario.rotor
    if numbers.get("critical_rad_per_s"):    # what a held rotor transmits there, m e omega_c^2
        numbers["imbalance_force_critical_N"] = (rotor.mass * rotor.eccentricity
                                                 * numbers["critical_rad_per_s"] ** 2)
    verdicts = findings.verdicts(numbers)
    margins = findings.margins(numbers)
    margins.update({k: v for k, v in verdicts.items() if k.endswith("_reason")})  # beside a None
    return {"findings": numbers, "findings_margins": margins, "findings_verdicts": verdicts}


# --------------------------------------------------------------------------- command line


def add_arguments(parser):
    parser.add_argument("--calibration", metavar="FILE", type=Path,
                        help="calibration.json from 'mrcal calibrate': its X1 [A/T] and X2 "
                             "[A/(T m)] replace damper.X1_A_per_T, damper.X2_A_per_T_mm")
    parser.add_argument("--quick", action="store_true",
                        help=f"speed profile {1 / QUICK_TIME_SCALE:g} times faster (ramp "
                             f"and hold times scaled by {QUICK_TIME_SCALE}): a smoke test")


@dataclasses.dataclass(frozen=True)
class SimulateCommand:
    """What ``mrcal simulate`` needs beyond the study: the options and the calibration file."""

    options: SimulateOptions
    calibration: object = None


def options_from(args):
    """The typed options of the parsed command line."""
    return SimulateCommand(SimulateOptions(quick=bool(args.quick)), args.calibration)


def check(study, command):
    """Every input error of ``simulate`` (the calibration file, and the run-up built with its
    law) before anything is written."""
    from mrcal.calibration.record import load_calibration, warn_outside_film_range

    if command.calibration is not None:
        record = load_calibration(command.calibration)
        scenario = build_scenario(study, load_law(command.calibration), command.options.quick)
        warn_outside_film_range(record, scenario.damper.clearance,
                                study.key("damper", "clearance"))
    elif asks_for_nonlinear_magnetics(study):
        raise ConfigError("--calibration: missing; materials.model = nonlinear asks for the "
                          "tabulated law of a nonlinear calibration, and without a file "
                          "simulate would run the linear law of damper.X1, X2: give "
                          "--calibration FILE (from mrcal calibrate), or use mrcal run")


def execute(study, out, command):
    """Run, then save into ``out`` (a stopped run saves what it reached, then re-raises)."""
    law = load_law(command.calibration) if command.calibration is not None else None
    try:
        runs = simulate(study, law, command.options)
    except RunStopped as stopped:
        stopped.partial.save(out)
        path = out / f"case_{stopped.case}.csv"
        if path.exists():
            stopped.args = (f"{stopped}, samples so far written to {path}",)
        raise
    runs.save(out)
    return {"cases": {n: {k: v for k, v in c.summary.items() if k.startswith("peak")}
                      for n, c in runs.items()},
            "critical_speeds": runs.summary["critical_speeds"],
            **{k: runs.summary[k] for k in FINDING_KEYS if k in runs.summary}}
