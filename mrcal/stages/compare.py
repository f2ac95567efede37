"""``mrcal compare``: the fitted X1, X2 against the paper's, with relative differences.

Reads a calibration.json (--calibration FILE); without one it first runs the calibration with
the same study into OUT/calibrate, so the comparison always matches the configuration given.
Writes compare.md and compare.json and prints the table.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from mrcal.errors import ConfigError
from mrcal.calibration.fit import PAPER_TARGET as TARGET, PAPER_X1, PAPER_X2, X2_READING
from mrcal.calibration.record import load_calibration
from mrcal.io.output import write_json, write_text
from mrcal.io.folder import result_folder
from mrcal.io.notebook import Displayed, inline
from mrcal.io.provenance import write_run_info
from mrcal.stages import COMMANDS

if TYPE_CHECKING:  # names of the annotations only (matplotlib loads on first figure)
    from matplotlib.figure import Figure
    from mrcal.config.study import Study

log = logging.getLogger("mrcal")

HELP = COMMANDS["compare"].help


def add_arguments(parser):
    parser.add_argument("--calibration", type=Path, metavar="FILE", default=None,
                        help="calibration.json of a previous `mrcal calibrate` (X1 in A/T, X2 in "
                             "A/(T m)); default: run the calibration now into OUT/calibrate")
    parser.add_argument("--quick", action="store_true",
                        help="when no --calibration is given, calibrate on the coarse mesh")


def relative(value, reference):
    """(value - reference) / reference."""
    return (value - reference) / reference


def comparison_rows(record):
    """Rows (quantity, unit, value, paper, relative difference) of both fits and the primary."""
    rows = []
    fits = record.get("fit", {})
    for key, label in (("nonlinear", "nonlinear fit of B"), ("linear", "linear fit of I/B")):
        fit = fits.get(key)
        if fit:
            rows.append((f"X1 ({label})", "A/T", fit["X1_A_per_T"], PAPER_X1))
            rows.append((f"X2 ({label})", "A/(T mm)", fit["X2_A_per_T_m"] * 1e-3, PAPER_X2 * 1e-3))
    if not rows:
        rows = [("X1", "A/T", record["X1"], PAPER_X1),
                ("X2", "A/(T mm)", record["X2"] * 1e-3, PAPER_X2 * 1e-3)]
    # the nominal film is the calibrated clearance (older records without it: the paper's 2.5 mm)
    h_nominal = record.get("sweep", {}).get("clearance_m", 2.5e-3)
    rows.append((f"B at 1 A, h = {h_nominal * 1e3:g} mm (each law)", "T",
                 1.0 / (record["X1"] + record["X2"] * h_nominal),
                 1.0 / (PAPER_X1 + PAPER_X2 * h_nominal)))
    return [(q, u, v, p, relative(v, p)) for q, u, v, p in rows + nonlinear_rows(record)]


def nonlinear_rows(record):
    """A saturating calibration holds both models: the linear one (each material at its
    initial mu_r, fitted over the whole sweep) and the tabulated law; rows of both."""
    reference = record.get("linear_reference_fit", {}).get("nonlinear")
    if not reference:
        return []
    h = record.get("sweep", {}).get("clearance_m", 2.5e-3)
    paper_b = 1.0 / (PAPER_X1 + PAPER_X2 * h)
    rows = [("X1 (linear model, initial mu_r)", "A/T", reference["X1_A_per_T"], PAPER_X1),
            ("X2 (linear model, initial mu_r)", "A/(T mm)", reference["X2_A_per_T_m"] * 1e-3,
             PAPER_X2 * 1e-3),
            (f"B at 1 A, h = {h * 1e3:g} mm (linear model)", "T",
             1.0 / (reference["X1_A_per_T"] + reference["X2_A_per_T_m"] * h), paper_b)]
    if "tabulated_law" in record:
        from dynamics import TabulatedLaw
        law = TabulatedLaw.from_table(record["tabulated_law"])
        rows += [(f"B at {i:g} A, h = {h * 1e3:g} mm (nonlinear, tabulated law)", "T",
                  float(law.B(h, i)), i * paper_b) for i in (1.0, 2.0)]
    return rows


def markdown(rows, record, source):
    """The comparison as a Markdown document."""
    lines = ["# Fitted induction law against the paper", "",
             f"Calibration: `{source}` (mesh {record.get('mesh', {}).get('elements', '?')} "
             f"elements, config hash {record.get('config_hash', '?')}).", "",
             "| quantity | unit | fitted | paper | relative difference | within 20 % |",
             "|---|---|---|---|---|---|"]
    for q, u, v, p, rel in rows:
        lines.append(f"| {q} | {u} | {v:.4f} | {p:.4f} | {100 * rel:+.1f} % | "
                     f"{'yes' if abs(rel) <= TARGET else 'no'} |")
    if "linear_range" in record:
        lines += ["", nonlinear_note(record)]
    lines += ["", f"Unit reading of X2: {X2_READING}.", "",
              f"Primary fit (top-level X1, X2 of calibration.json): "
              f"{record.get('fit', {}).get('primary', 'n/a')}.", ""]
    return "\n".join(lines)


def nonlinear_note(record):
    """One paragraph on the two models of a saturating calibration."""
    materials = record.get("materials", {})
    return (f"Materials model: {materials.get('model', '?')} (steel "
            f"{materials.get('steel_curve')}, MR fluid {materials.get('mr_fluid_curve')}). The "
            "top-level X1, X2 are the paper's form fitted where B is within "
            f"{100 * record['linear_range']['tolerance']:g} % of the linear model "
            f"({record['linear_range']['points']} of {record['linear_range']['points_total']} "
            "points; " + record["linear_range"].get("fit_points", "") + "); the run-up uses the "
            "tabulated law over the whole sweep.")


@dataclasses.dataclass(frozen=True)
class CompareOptions:
    """Options of ``mrcal compare``.

    Parameters
    ----------
    calibration : pathlib.Path or None
        A calibration.json to compare; None calibrates the study first.
    quick : bool
        With no ``calibration``: calibrate on the coarse mesh.
    echo : bool
        Print the table on stdout once it is saved.
    """

    calibration: object = None
    quick: bool = False
    echo: bool = True


@dataclasses.dataclass(frozen=True, repr=False)
class Comparison(Displayed):
    """The fitted law against the paper's constants.

    Attributes
    ----------
    record : dict
        The calibration.json content compared.
    source : str
        Where the calibration came from (a path, or "computed").
    rows : list of tuple
        (quantity, unit, fitted, paper, relative difference).
    """

    record: dict
    source: str
    rows: list

    @property
    def markdown(self) -> str:
        """The comparison as a Markdown document."""
        return markdown(self.rows, self.record, self.source)

    @property
    def within_target(self) -> bool:
        """True when every row lies within :data:`TARGET` of the paper."""
        return all(abs(row[-1]) <= TARGET for row in self.rows)

    def summary(self) -> dict:
        """Relative differences of X1, X2 and the verdict, JSON-ready."""
        return {"X1_relative_difference": relative(self.record["X1"], PAPER_X1),
                "X2_relative_difference": relative(self.record["X2"], PAPER_X2),
                "within_target": self.within_target}

    def plot(self) -> Figure:
        """The fitted and the paper's law B = I / (X1 + X2 h) at 1 A over the calibrated films,
        a matplotlib Figure."""
        return inline(figure_laws(self.record))

    def _headline(self):
        s = self.summary()
        return (f"X1 {s['X1_relative_difference']:+.1%}, X2 {s['X2_relative_difference']:+.1%} "
                f"from the paper, within target: {s['within_target']}")

    def _summary_rows(self):
        return [(f"{q} fitted / paper ({r:+.2%})", f"{v:.4g} / {p:.4g}", u)
                for q, u, v, p, r in self.rows]

    def save(self, folder: str | os.PathLike, study: Study | None = None,
                 argv: Sequence[str] = ("compare",)) -> None:
        """Write compare.md and compare.json (and, given ``study``, its provenance)."""
        with result_folder(folder) as folder:
            if study is not None:
                write_run_info(folder, study, argv)
            write_text(folder / "compare.md", self.markdown)
            write_json(folder / "compare.json", {
                "calibration": self.source, "x2_reading": X2_READING, "target_relative": TARGET,
                "rows": [{"quantity": q, "unit": u, "fitted": v, "paper": p,
                          "relative_difference": r} for q, u, v, p, r in self.rows]})


def figure_laws(record, current=1.0):
    """B(h) of the fitted law of ``record`` and of the paper's at ``current`` (A)."""
    from matplotlib.figure import Figure

    h = np.linspace(*record["sweep"]["film_thickness_range_m"], 100)
    fig = Figure(figsize=(6.4, 4.0))
    ax = fig.subplots()
    for label, x1, x2, style in (("fitted", record["X1"], record["X2"], "-"),
                                 ("paper", PAPER_X1, PAPER_X2, "--")):
        ax.plot(h * 1e3, current / (x1 + x2 * h), style,
                label=f"{label}: X1 = {x1:.4g} A/T, X2 = {x2:.4g} A/(T m)")
    ax.set_xlabel("film thickness h [mm]")
    ax.set_ylabel(f"B at {current:g} A [T]")
    ax.set_title("B = I / (X1 + X2 h): fitted against the paper")
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


def compare(calibration):
    """Compare a calibration with the paper's X1, X2; writes no file.

    Parameters
    ----------
    calibration : Calibration, dict or path-like
        A result of :func:`mrcal.calibrate`, a calibration.json record, or the path of one.

    Returns
    -------
    Comparison
    """
    if hasattr(calibration, "record"):
        record, source = calibration.record, "computed"
    elif isinstance(calibration, dict):
        record, source = calibration, "given record"
    else:
        record, source = load_calibration(calibration), str(calibration)
    return Comparison(record, source, comparison_rows(record))


# --------------------------------------------------------------------------- command line


def check(study, options):
    """Every input error of ``compare`` (the calibration file) before anything is written."""
    if options.calibration is not None:
        load_calibration(options.calibration)


def options_from(args):
    """The typed options of the parsed command line."""
    return CompareOptions(calibration=args.calibration, quick=bool(args.quick),
                          echo=not args.quiet)


def execute(study, out, options):
    """Compare (calibrating into OUT/calibrate first without --calibration), save, print."""
    from mrcal.stages.calibrate import CalibrateOptions, calibrate

    if options.calibration is not None:
        comparison = compare(options.calibration)
    else:
        calibration = calibrate(study, CalibrateOptions(quick=options.quick))
        calibration.save(out / "calibrate")
        comparison = compare(calibration)
    comparison.save(out, study)
    if options.echo:
        print(comparison.markdown)
    return comparison.summary()
