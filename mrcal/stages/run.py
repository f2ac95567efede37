"""``mrcal run``: the whole chain, geometry to rotor response, with a report.

Each stage writes into its own sub-folder exactly what its own subcommand writes, plus a
``stage.json`` that records its input hash, status and wall time. ``--resume`` reuses a finished
stage whose input hash is unchanged; the hash of a stage covers its configuration sections and the
hashes of the stages it reads from, so a changed key reruns exactly the stages that depend on it.
"""

import dataclasses
import hashlib
import json
import logging
import time
from pathlib import Path

from mrcal.config.schema.drawing import drawing_of
from mrcal.stages import calibrate, campbell, compare, mesh, simulate

from mrcal.io.folder import clear_folder, result_folder, verify
from mrcal.io.output import read_json, write_json
from mrcal.io.provenance import write_run_info
from mrcal.stages import COMMANDS

log = logging.getLogger("mrcal")

HELP = COMMANDS["run"].help


@dataclasses.dataclass(frozen=True)
class RunOptions:
    """Options of the whole chain.

    Parameters
    ----------
    quick : bool
        Coarse mesh, fewer positions and a 4 times faster run-up: a smoke test.
    resume : bool
        Reuse finished stages whose input hash is unchanged.
    """

    quick: bool = False
    resume: bool = False
    argv: tuple = ("run",)


def _calibration_file(out):
    return out / "calibrate" / "calibration.json"


@dataclasses.dataclass(frozen=True)
class Stage:
    """One step of the chain: its module, its inputs, what it reads from, and its options.

    ``options(run_options, out)`` gives the typed options of the stage's ``execute``.
    """

    name: str
    sections: tuple
    needs: tuple = ()
    options: object = None


STAGES = (
    Stage("mesh", ("geometry", "drawing", "materials", "mesh", "outputs"),
          options=lambda run, out: mesh.MeshOptions(quick=run.quick)),
    Stage("calibrate", ("geometry", "drawing", "materials", "mesh", "sweep", "fem", "outputs"),
          ("mesh",),
          options=lambda run, out: calibrate.CalibrateOptions(quick=run.quick)),
    Stage("compare", (), ("calibrate",),
          options=lambda run, out: compare.CompareOptions(
              calibration=_calibration_file(out), echo=False)),
    Stage("campbell", ("rotor", "speed", "outputs"), options=lambda run, out: None),
    Stage("simulate",
          ("damper", "fluid", "rotor", "speed", "current", "integrator", "outputs", "coil",
           "amplifier"),
          ("calibrate", "campbell"),
          options=lambda run, out: simulate.SimulateCommand(
              simulate.SimulateOptions(quick=run.quick), _calibration_file(out))),
)


MODULES = {"mesh": mesh, "calibrate": calibrate, "compare": compare, "campbell": campbell,
           "simulate": simulate}


def add_arguments(parser):
    parser.add_argument("--quick", action="store_true",
                        help="coarse mesh and a short run-up: a smoke test in about 30 s")
    parser.add_argument("--resume", action="store_true",
                        help="reuse finished stages whose inputs (configuration hash) are unchanged")


def options_from(args):
    """The typed options of the parsed command line."""
    return RunOptions(quick=bool(args.quick), resume=bool(args.resume), argv=tuple(args.argv))


def stage_hash(study, stage, hashes, quick):
    """Input hash of ``stage``: its sections, the upstream stage hashes, and the quick flag."""
    parts = {
        "sections": study.hash(*stage.sections) if stage.sections else "",
        "needs": {name: hashes[name] for name in stage.needs},
        "quick": bool(quick),
    }
    drawing = drawing_of(study) if "drawing" in stage.sections else None
    if drawing is not None:
        parts["drawing_sha256"] = drawing.digest()  # an edited drawing reruns the stage
    text = json.dumps(parts, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def finished_stage(folder, key):
    """The stage record in ``folder`` when it finished with input hash ``key`` and every file
    of its manifest is intact (size and SHA-256), else None: a damaged stage reruns."""
    record = read_json(folder / "stage.json") or {}
    if not isinstance(record, dict):
        return None
    if record.get("status") == "done" and record.get("inputs_hash") == key and verify(folder):
        return record
    return None


def run_stage(stage, study, out, options, key):
    folder = out / stage.name
    clear_folder(folder)  # a rerun: no file of an earlier attempt may linger
    folder.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    record = {"stage": stage.name, "inputs_hash": key}
    try:
        module = MODULES[stage.name]
        result = module.execute(study, folder, stage.options(options, out)) or {}
        failed = int(result.get("exit_status", 0)) != 0
        record.update(status="failed" if failed else "done", result=result)
        if failed:
            record["error"] = result.get("error", "the stage reported a non-zero exit status")
    except Exception as error:  # the stage failed: keep what came before, report why
        log.debug("stage %s failed", stage.name, exc_info=True)
        record.update(status="failed", error=f"{type(error).__name__}: {error}")
    record["wall_time_s"] = time.perf_counter() - start
    write_json(folder / "stage.json", record)
    return record


def run_stages(study, out, options):
    """Run (or reuse) every stage in order; stop at the first failure. Returns the records."""
    records, hashes = {}, {}
    for number, stage in enumerate(STAGES, 1):
        key = hashes[stage.name] = stage_hash(study, stage, hashes, options.quick)
        reused = finished_stage(out / stage.name, key) if options.resume else None
        if reused is not None:
            log.info("[%d/%d] %s: unchanged inputs, reused", number, len(STAGES), stage.name)
            records[stage.name] = {**reused, "reused": True}
            continue
        log.info("[%d/%d] %s ...", number, len(STAGES), stage.name)
        record = records[stage.name] = {**run_stage(stage, study, out, options, key),
                                        "reused": False}
        log.info("[%d/%d] %s: %s in %.1f s", number, len(STAGES), stage.name, record["status"],
                 record["wall_time_s"])
        if record["status"] != "done":
            break  # the command line reports the error once
    for stage in STAGES:  # a stage not run this time must not show an earlier run's results
        if stage.name not in records:
            clear_folder(out / stage.name)
    return records


def run(study, out, options=RunOptions(), argv=("run",)):
    """Run (or, with ``options.resume``, reuse) every stage into ``out``, then the report.

    Unlike the other API functions this one writes: each stage saves into ``out/<stage>`` as it
    finishes, so that ``resume`` can reuse it. Returns the content of run.json, with
    ``exit_status`` and ``error`` when a stage failed.
    """
    with result_folder(out, nested=False, folders=[s.name for s in STAGES]) as out:
        write_run_info(out, study, argv)
        records = run_stages(study, out, options)
        report, report_error = run_report(study, out, records, options)
        log.info("report: %s", report)
        summary = {**run_summary(records, report), "report_error": report_error}
        write_json(out / "run.json", summary)
    failed = [name for name, r in records.items() if r["status"] != "done"]
    if failed:
        summary = {**summary, "exit_status": 1,
                   "error": f"stage {failed[0]} failed: {records[failed[0]]['error']}"}
    return summary


def run_report(study, out, records, options):
    """The report; if it cannot be built from the stage files, a short one that says why (the
    report is always written, and run.json with it)."""
    from mrcal.io.output import write_text
    from mrcal.report import write_report

    try:
        return write_report(study, out, records, quick=options.quick), None
    except Exception as error:  # a damaged stage file must not lose the run's record
        log.debug("report failed", exc_info=True)
        text = (f"# mrcal run: report not built\n\nThe report could not be built from the stage "
                f"files: {type(error).__name__}: {error}. Rerun with --resume to recompute the "
                "damaged stages.\n")
        write_text(out / "report.md", text)
        write_text(out / "report.html", "<!DOCTYPE html><meta charset='utf-8'><pre>"
                   + text.replace("&", "&amp;").replace("<", "&lt;") + "</pre>\n")
        return out / "report.html", f"{type(error).__name__}: {error}"


def run_summary(records, report):
    """The content of run.json: each stage's status, what was not run, the report."""
    keys = ("status", "reused", "wall_time_s", "error", "inputs_hash")
    return {"stages": {n: {k: r.get(k) for k in keys} for n, r in records.items()},
            "not_run": [s.name for s in STAGES if s.name not in records],
            "report": str(report)}


def execute(study, out, options):
    """``mrcal run``: the chain with its report."""
    return run(study, out, options, argv=options.argv)
