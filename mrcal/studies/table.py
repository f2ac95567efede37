"""The study table: one row per point (study.csv, study.json), read from the point folders.

Columns: ``point``, the varied keys as written in the study file (with their units), then per
run-up case role (``low``, ``high``, ``controlled``, ``time_table``: the cases are named by role,
so the same column holds the high current's case at every point) the peak orbit radius and its
speed, the peak force transmitted at each support; the critical speeds, the law's X1 and X2, the
paper's findings flags, the wall time, status and error. Values in SI, units in the names.
"""

import math

import numpy as np

from mrcal.io.output import read_csv, read_json, write_csv, write_json
from mrcal.report import findings
from mrcal.scenario import ROLES

SUPPORTS = ("B1", "B2")
CASE_COLUMNS = ("peak_amplitude_m", "peak_amplitude_speed_rad_per_s",
                *(f"peak_force_{b}_N" for b in SUPPORTS))
CRITICAL = tuple(f"{kind}_critical_{i}_rad_per_s" for kind in ("forward", "backward")
                 for i in (1, 2))
FINDINGS = tuple(findings.FINDINGS)  # the columns holds.<key>: holds, fails or marginal
TIMING_COLUMNS = ("wall_time_s",)  # differ between runs of the same study


def support_peaks(columns):
    """Largest magnitude of the force transmitted at each support, N: ``{"B1": F, "B2": F}``."""
    return {b: float(np.max(np.hypot(columns[f"transmitted_force_y_{b}_N"],
                                     columns[f"transmitted_force_z_{b}_N"])))
            for b in SUPPORTS if f"transmitted_force_y_{b}_N" in columns}


def _case_figures(folder, name, case):
    values = {"peak_amplitude_m": case.get("peak_amplitude_m"),
              "peak_amplitude_speed_rad_per_s": case.get("peak_amplitude_speed_rad_per_s")}
    path = folder / "simulate" / f"case_{name}.csv"
    peaks = support_peaks(read_csv(path)) if path.exists() else {}
    values.update({f"peak_force_{b}_N": peaks.get(b) for b in SUPPORTS})
    return values


def _critical(folder):
    speeds = read_json(folder / "campbell" / "critical_speeds.json") or {}
    out = {}
    for kind in ("forward", "backward"):
        found = list(speeds.get(f"{kind}_rad_per_s", []))
        for i in (1, 2):
            out[f"{kind}_critical_{i}_rad_per_s"] = found[i - 1] if len(found) >= i else None
    return out


def point_row(task, folder, status, error, wall_time):
    """The study row of a point: varied values, then what its folder holds (when done)."""
    row = {"point": task.point, **task.values}
    summary = read_json(folder / "simulate" / "summary.json") if folder and status == "done" \
        else None
    for role, case in ((summary or {}).get("cases") or {}).items():
        for column, value in _case_figures(folder, role, case).items():
            row[f"{role}.{column}"] = value
    if summary:
        row.update(_critical(folder))
        row["X1_A_per_T"] = summary["law"]["X1_A_per_T"]
        row["X2_A_per_T_m"] = summary["law"]["X2_A_per_T_m"]
        holds = summary.get("findings_verdicts") or {}
        row.update({f"holds.{k}": holds.get(k) for k in FINDINGS})
    row.update({"wall_time_s": wall_time, "status": status, "error": error or ""})
    return row


def columns_of(rows, keys):
    """The column names of the study table, in a fixed order, for rows that may lack some."""
    present = set().union(*(row.keys() for row in rows)) if rows else set()
    names = ["point", *keys]
    names += [f"{role}.{c}" for role in ROLES for c in CASE_COLUMNS if f"{role}.{c}" in present]
    names += [c for c in CRITICAL if c in present]
    names += [c for c in ("X1_A_per_T", "X2_A_per_T_m") if c in present]
    names += [f"holds.{k}" for k in FINDINGS if f"holds.{k}" in present]
    return names + ["wall_time_s", "status", "error"]


def _cell(value):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.12g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_cell(v) for v in value) + "]"
    return " ".join(str(value).split())  # one line per row


def write_table(out, rows, keys, info):
    """Write study.csv (one row per point, in point order) and study.json (``info`` and rows)."""
    rows = sorted(rows, key=lambda r: r["point"])
    names = columns_of(rows, keys)
    write_csv(out / "study.csv", {n: np.array([_cell(r.get(n)) for r in rows], dtype=object)
                                  for n in names})
    write_json(out / "study.json", {**info, "columns": names, "points": rows})


def primary_role(rows):
    """The case role the figures show: controlled when the study has it, else the first."""
    for role in ("controlled", "high", "low", "time_table"):
        if any(f"{role}.peak_amplitude_m" in r for r in rows):
            return role
    return None


def peak_force(row, role):
    """The larger of the peak transmitted forces at B1 and B2 of ``role`` in ``row``, N."""
    values = [row.get(f"{role}.peak_force_{b}_N") for b in SUPPORTS]
    values = [v for v in values if v is not None]
    return max(values) if values else None
