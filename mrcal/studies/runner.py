"""Running a study: shared calibrations first, then every point, each on the executor.

Each distinct calibration input (the calibrate stage hash of ``mrcal run``) is computed once and
its law shared by its points, so a rotor-only study runs the FEM once. Points run as they are
submitted; the parent rewrites study.csv and study.json after every finished point, so an
interrupted study loses nothing that finished, and ``resume`` skips every point whose folder
verifies with unchanged inputs.
"""

from __future__ import annotations

import dataclasses
import hashlib
import logging
import os
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from mrcal.io import progress
from mrcal.io.notebook import Displayed, inline
from mrcal.io.folder import MANIFEST, clear_folder, record_written, result_folder, verify
from mrcal.io.output import save_figure
from mrcal.io.provenance import write_run_info
from mrcal.stages.run import finished_stage
from mrcal.studies.figures import figure_pareto, study_figures
from mrcal.studies.page import write_page
from mrcal.studies.spec import CalibrationFile, ConfiguredLaw
from mrcal.studies.table import primary_role, write_table
from mrcal.studies.work import (PointTask, UpstreamTask, finished_point, run_point,
                                run_upstream, upstream_hash)

if TYPE_CHECKING:  # names of the annotations only (matplotlib loads on first figure)
    from matplotlib.figure import Figure

log = logging.getLogger("mrcal")


@dataclasses.dataclass(frozen=True)
class StudyOptions:
    """Options of a study run that are not part of the study file.

    Parameters
    ----------
    resume : bool
        Skip points whose folder verifies and whose inputs are unchanged.
    figure_keys : tuple of str, optional
        The two varied keys of the maps; default the first two varied keys.
    argv : tuple of str
        The command line, recorded in each version.json.
    """

    resume: bool = False
    figure_keys: tuple | None = None
    argv: tuple = ("study",)


@dataclasses.dataclass(frozen=True, repr=False)
class StudyResult(Displayed):
    """What a study wrote: its rows (one per point), shared calibrations and the page."""

    folder: Path
    rows: list
    upstream: dict
    page: Path

    @property
    def failed(self) -> list[dict]:
        """The rows of the points that failed."""
        return [r for r in self.rows if r["status"] != "done"]

    def plot(self) -> Figure:
        """Peak orbit against peak transmitted force of the page's case, one dot per finished
        point, the Pareto front marked: a matplotlib Figure."""
        return inline(figure_pareto(self.rows, primary_role(self.rows)))

    def _headline(self):
        return (f"{len(self.rows)} points, {len(self.failed)} failed, case "
                f"{primary_role(self.rows)}, page {self.page}")

    def _summary_rows(self):
        return [("points", len(self.rows), ""), ("failed", len(self.failed), ""),
                ("case shown", primary_role(self.rows), ""), ("folder", str(self.folder), "")]


def _file_hash(path):
    return "file-" + hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def _upstream_of(spec, resolved, out, resume, argv):
    """``{point: upstream key}`` and the distinct :class:`UpstreamTask` to compute."""
    source = spec.calibration
    if isinstance(source, ConfiguredLaw):
        return {p: "config" for p, _, _ in resolved}, {}
    if isinstance(source, CalibrationFile):
        key = _file_hash(source.path)
        return {p: key for p, _, _ in resolved}, {}
    keys, tasks = {}, {}
    for point, _, study in resolved:
        key = keys[point] = upstream_hash(study, spec.quick)
        if key not in tasks:
            tasks[key] = UpstreamTask(key, study, out / "upstream" / key, spec.quick, resume,
                                      argv)
    return keys, tasks


def _compute_upstream(executor, tasks, spec):
    if not tasks:
        source = spec.calibration
        label = str(source.path) if isinstance(source, CalibrationFile) else "config"
        return {"config" if label == "config" else _file_hash(source.path):
                {"status": "done", "calibration_file": None if label == "config" else label}}
    records, todo = {}, []
    for key, task in tasks.items():
        reused = finished_stage(task.folder / "calibrate", key) if task.resume else None
        if reused is not None and verify(task.folder):
            result = reused.get("result") or {}
            records[key] = {"key": key, "status": "done", "folder": str(task.folder),
                            "calibration_file": str(task.folder / "calibrate" /
                                                    "calibration.json"), "reused": True,
                            **{k: result[k] for k in ("X1_A_per_T", "X2_A_per_T_m")
                               if k in result}}
        else:
            todo.append(task)
    log.info("%d distinct calibration(s), %d to compute", len(tasks), len(todo))
    for i, record in executor.completed(run_upstream, todo):
        records[record["key"]] = record
        log.info("calibration %s: %s%s", record["key"], record["status"],
                 f" ({record['error']})" if record.get("error") else "")
    return records


class _Bar:
    """A progress bar over points: done, failed, remaining (mrcal.io.progress decides where)."""

    def __init__(self, total, reused):
        self.total, self.done, self.failed = total, reused, 0
        self._bar = None
        if progress.enabled():
            self._bar = progress.tqdm_class()(total=total, initial=reused, desc="study", unit="point",
                             dynamic_ncols=True)
            self._show()

    def _show(self):
        if self._bar is not None:
            self._bar.set_postfix(done=self.done, failed=self.failed,
                                  remaining=self.total - self.done - self.failed)

    def update(self, row):
        if row["status"] == "done":
            self.done += 1
        else:
            self.failed += 1
        if self._bar is not None:
            self._bar.update(1)
            self._show()

    def close(self):
        if self._bar is not None:
            self._bar.close()


def _remove_stale_points(out, ids):
    """Point folders of an earlier study that this one does not have."""
    for folder in sorted((out / "points").glob("*")):
        if folder.is_dir() and folder.name not in ids and (folder / MANIFEST).exists():
            clear_folder(folder)


def run_study(spec, out, executor, options=StudyOptions()):
    """Run the study ``spec`` into the folder ``out`` on ``executor``.

    Parameters
    ----------
    spec : mrcal.studies.StudySpec
    out : path-like
        Output folder: ``points/<id>/``, ``upstream/<hash>/``, study.csv, study.json, figures,
        study.html.
    executor : LocalExecutor or DaskExecutor
        Not yet entered: this function enters and leaves it.
    options : StudyOptions

    Returns
    -------
    StudyResult
    """
    resolved = spec.studies()  # every point validated before anything is written
    out = Path(out).absolute()  # the workers' working folder is not the caller's
    started = time.perf_counter()
    with executor:  # connected (and the folder checked) before the first file
        out.mkdir(parents=True, exist_ok=True)
        check_folder = getattr(executor, "check_folder", None)  # optional for a user's executor
        if check_folder is not None:
            check_folder(out)
        with result_folder(out, nested=False) as out:
            write_run_info(out, spec.base, options.argv)
            _remove_stale_points(out, {p for p, _, _ in resolved})
            keys, upstream_tasks = _upstream_of(spec, resolved, out, options.resume, options.argv)
            info = {"study_file": spec.source, "keys": list(spec.keys), "quick": spec.quick,
                    "calibration": spec.calibration.label, "executor": repr(executor),
                    "design": type(spec.design).__name__, "points_total": len(resolved)}
            upstream = _compute_upstream(executor, upstream_tasks, spec)
            info["upstream"] = upstream
            tasks = [_point_task(spec, out, point, values, study, upstream[keys[point]],
                                 keys[point], options) for point, values, study in resolved]
            rows = _run_points(executor, tasks, spec, out, info, options)
            info["wall_time_s"] = time.perf_counter() - started
            page = _finish(out, rows, spec, info, options)
            for point, _, _ in resolved:  # the outer manifest covers each point's manifest
                if (out / "points" / point / MANIFEST).exists():
                    record_written(out / "points" / point / MANIFEST)
            for key in upstream_tasks:
                if (out / "upstream" / key / MANIFEST).exists():
                    record_written(out / "upstream" / key / MANIFEST)
    return StudyResult(out, sorted(rows, key=lambda r: r["point"]), upstream, page)


def _point_task(spec, out, point, values, study, upstream, key, options):
    error = upstream.get("error", "failed") if upstream.get("status") != "done" else None
    calibration = upstream.get("calibration_file")
    return PointTask(point, values, study, out / "points" / point, spec.quick, options.resume,
                     key, None if calibration is None else Path(calibration), error,
                     options.argv)


def _run_points(executor, tasks, spec, out, info, options):
    rows, todo = {}, []
    for task in tasks:
        row = finished_point(task) if options.resume else None
        if row is not None:
            rows[task.point] = row
        else:
            todo.append(task)
    if rows:
        log.info("resume: %d of %d points done and verified, %d to run", len(rows),
                 len(tasks), len(todo))
    bar = _Bar(len(tasks), len(rows))
    try:
        for i, row in executor.completed(run_point, todo):
            rows[row["point"]] = row
            bar.update(row)
            if row["status"] != "done":
                log.warning("point %s failed: %s", row["point"], row["error"])
            write_table(out, list(rows.values()), spec.keys, info)  # nothing finished is lost
    finally:
        bar.close()
    write_table(out, list(rows.values()), spec.keys, info)
    return list(rows.values())


def _finish(out, rows, spec, info, options):
    keys = options.figure_keys or spec.keys
    role = primary_role(rows)
    dpi = int(spec.base.si("outputs")["dpi"])
    figures = study_figures(rows, tuple(keys), role)
    for name, figure in figures.items():
        save_figure(figure, out / name, dpi=dpi)
    write_table(out, rows, spec.keys, {**info, "figure_case": role, "figure_keys": list(keys)})
    done = sum(r["status"] == "done" for r in rows)
    log.info("study: %d points, %d done, %d failed, %.1f s", len(rows), done, len(rows) - done,
             info["wall_time_s"])
    return write_page(out, info, rows, list(spec.keys), role, list(figures))
