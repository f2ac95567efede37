"""``mrcal calibrate``: FEM sweep of the film thickness, B(h) table, fit of X1, X2, figures.

:func:`calibrate` computes and writes nothing; :meth:`Calibration.save` writes into a folder:
induction.csv, calibration.json (read by dynamics and ``mrcal simulate``; its ``inductance`` block
is the coil's Psi(I) and inductances), fit_residuals.csv, inductance.csv,
fig8_induction_vs_film.png, fig9_fit.png, flux_concentric_1A.png, flux_eccentric_2A.png,
flux_film_zoom_2A.png, field_concentric_1A.vtu, field_eccentric_2A.vtu, config.toml and
version.json; with ``materials.model = "nonlinear"`` also saturation_map_2A.png and
induction_vs_current.png, and calibration.json gains the linear range, the tabulated law, the
initial permeabilities and the Newton iterations (mrcal.calibration.nonlinear).
"""

from __future__ import annotations

import dataclasses
import logging
import os
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dynamics import InductionLaw
from fem import Axisymmetric, Planar
from mrcal.calibration import nonlinear
from mrcal.calibration.axisymmetric import (ConcentricSweep, Formulated, concentric_columns,
                                            difference)
from mrcal.calibration.fit import PAPER_X1, PAPER_X2, X2_READING, fit_table
from mrcal.calibration.inductance import CoilFlux, SweepInductance, carrying_coil_flux
from mrcal.calibration.sweep import induction_table, linear_reference, run_sweep
from geometry.drawing import Drawing
from mrcal.config.schema.drawing import check_sweepable
from mrcal.config.schema.magnetics import (geometry_of, is_axisymmetric, material_choices_of,
                                           materials_of, spacing_of, sweep_of, winding_of)
from mrcal.io.output import save_figure, write_csv, write_json
from mrcal.io.folder import record_written, result_folder
from mrcal.io.notebook import Displayed, inline
from mrcal.io.provenance import write_run_info
from mrcal.stages import COMMANDS

if TYPE_CHECKING:  # names of the annotations only (matplotlib loads on first figure)
    from matplotlib.figure import Figure
    from mrcal.calibration.fit import LawFit as Fit

log = logging.getLogger("mrcal")

HELP = COMMANDS["calibrate"].help

SECTIONS = ("geometry", "drawing", "materials", "mesh", "sweep", "fem")
AVERAGING = ("mean over each whole film region: its full thickness and the whole damper length "
             "(the paper averages the slight variations along the length)")


@dataclasses.dataclass(frozen=True)
class CalibrateOptions:
    """Options of a calibration that are not part of the study.

    Parameters
    ----------
    quick : bool
        Coarse mesh (``mesh.quick_resolution``) and ``sweep.quick_positions`` positions.
    """

    quick: bool = False


@dataclasses.dataclass(frozen=True, repr=False)
class Calibration(Displayed):
    """A finished calibration: the B(h, I) table, both fits and the solved positions.

    Attributes
    ----------
    study : mrcal.config.Study
        The study it was computed from.
    table : dict of ndarray
        One row per film and current: ``film_thickness_m``, ``current_A``, ``B_mean_abs_T``,
        ``B_mean_normal_T``, ``eccentricity_m``, ``film``, ``B_peak_steel_T``,
        ``B_peak_mr_fluid_T``; saturating materials add ``B_linear_reference_T``.
    fits : dict
        ``{"linear": LawFit, "nonlinear": LawFit}``; the nonlinear fit of B is the primary one.
    positions : list
        The solved eccentric positions (mrcal.calibration.sweep.PositionResult), concentric first.
    section : geometry.DamperSection or geometry.drawing.Drawing
        The concentric cross-section, or the user's drawing.
    options : CalibrateOptions
    time_s : float
        Wall time of the computation, s.
    materials : fem.Materials
        The materials solved (``materials.is_linear`` for the paper's model).
    tabulated : dynamics.TabulatedLaw or None
        Saturating materials only: B(h, I) over the whole sweep.
    linear_range : dict or None
        Saturating materials only: the rows within 2 % of the linear reference
        (mrcal.calibration.nonlinear.linear_range); the paper-form fits use those rows.
    concentric : dict or None
        ``fem.formulation = "axisymmetric"`` with the built-in section only: ``{"planar": ...,
        "axisymmetric": ...}`` mrcal.calibration.axisymmetric.ConcentricSweep over the
        clearance, beside the planar eccentric fit (the primary one, unchanged).
    """

    study: object
    table: dict
    fits: dict
    positions: list
    section: object
    options: CalibrateOptions
    time_s: float
    materials: object = None
    tabulated: object = None
    linear_range: dict = None
    concentric: dict = None

    @property
    def is_linear(self) -> bool:
        """True for the paper's linear materials (B proportional to I by construction)."""
        return self.tabulated is None

    @property
    def fit(self) -> Fit:
        """The primary fit (nonlinear least squares of B)."""
        return self.fits["nonlinear"]

    @property
    def X1(self) -> float:
        """Fitted X1 of B = I / (X1 + X2 h), A/T."""
        return self.fit.X1

    @property
    def X2(self) -> float:
        """Fitted X2 of B = I / (X1 + X2 h), A/(T m)."""
        return self.fit.X2

    @property
    def law(self) -> InductionLaw:
        """The law the run-up uses: the fitted paper form (linear materials) or, with
        saturating ones, the tabulated law of the whole sweep (a dynamics.InductionLaw)."""
        law = InductionLaw(X1=self.X1, X2=self.X2) if self.is_linear else self.tabulated
        flux = self.coil_flux
        return carrying_coil_flux(law, flux.record(self.section.clearance) if flux else None)

    @property
    def inductance(self) -> SweepInductance:
        """The coil's flux linkage, apparent and differential inductance at every position and
        current (mrcal.calibration.inductance.SweepInductance; per metre of depth when planar,
        of the whole ring when the sweep is axisymmetric)."""
        return SweepInductance.of(self.positions)

    @property
    def coil_flux(self) -> CoilFlux | None:
        """Psi(I) of the whole coil for the R-L drive (mrcal.calibration.inductance.CoilFlux):
        the axisymmetric concentric sweep's when there is one, else the planar estimate; None
        for a planar drawing (no turn length is known)."""
        turns, turn_length = winding_of(self.study)
        if self.concentric:
            return CoilFlux.axisymmetric(self.concentric["axisymmetric"].inductance, turns)
        if isinstance(self.section, Drawing):
            return None if self.inductance.per_unit_length else CoilFlux.first_position(
                self.inductance, self.section.clearance, turns)
        return CoilFlux.planar(self.inductance, turn_length, self.section.clearance, turns)

    @property
    def record(self) -> dict:
        """The content of calibration.json (X1 in A/T, X2 in A/(T m))."""
        return calibration_record(self)

    def residuals(self) -> dict:
        """Per-point residuals of both fits, CSV columns with units."""
        return residual_table(self.table, self.fits)

    def figures(self) -> dict[str, Figure]:
        """``{file name: matplotlib Figure}``: the paper's figures 5-9 (and, with
        fem.formulation = "axisymmetric", the planar and axisymmetric B(h) side by side)."""
        from mrcal.report.axisymmetric_figures import axisymmetric_figures
        from mrcal.report.calibration_figures import calibration_figures
        return {**calibration_figures(self), **axisymmetric_figures(self)}

    def plot(self) -> Figure:
        """The mean film induction against film thickness with the fit (paper fig. 9), a
        matplotlib Figure; with saturating materials both fits and the linear range."""
        from mrcal.report.calibration_figures import figure_fit, figure_fit_both
        return inline(figure_fit(self.table, self.fit) if self.is_linear
                      else figure_fit_both(self))

    def _headline(self):
        model = "linear" if self.is_linear else "saturating"
        return (f"X1={self.X1:.4g} A/T, X2={self.X2:.4g} A/(T m), {model} materials, "
                f"{len(set(self.table['film_thickness_m']))} films x "
                f"{len(set(self.table['current_A']))} currents, {self.time_s:.1f} s")

    def _summary_rows(self):
        rows = [("X1 (fit)", self.X1, "A/T"), ("X2 (fit)", self.X2, "A/(T m)"),
                ("X1 (paper)", PAPER_X1, "A/T"), ("X2 (paper)", PAPER_X2, "A/(T m)"),
                ("film thicknesses", len(set(self.table["film_thickness_m"])), ""),
                ("currents", len(set(self.table["current_A"])), ""),
                ("wall time", self.time_s, "s")]
        if not self.is_linear:
            rows.append(("largest |B| in the steel", float(max(self.table["B_peak_steel_T"])),
                         "T"))
        return rows

    def write_field(self, path: str | os.PathLike, position: int, current: float) -> None:
        """Write the field of ``position`` (a solved PositionResult) at ``current`` (A) as a
        VTU for ParaView (fem.export.write_field_vtu: A, B nodal and per cell, J, the material
        and nu, the region and material names)."""
        from fem.export import write_field_vtu
        path = write_field_vtu(path, position.mesh, position.field(current), self.materials,
                               self.section.current_density_per_ampere)
        record_written(path)
        return path

    def write_all_fields(self, folder: str | os.PathLike) -> None:
        """Every solved position at every current of the table, in ``folder/fields/``, and
        their ParaView collection ``fields/sweep.pvd`` (``outputs.fields = "all"``)."""
        from fem.export import write_pvd

        (folder / "fields").mkdir(exist_ok=True)
        entries = []
        for k, position in enumerate(self.positions):
            for current in np.unique(self.table["current_A"]):
                name = f"field_e{k:02d}_{current:g}A.vtu"
                self.write_field(folder / "fields" / name, position, current)
                entries.append((name, f"eccentricity {position.eccentricity * 1e3:.4g} mm, "
                                      f"{current:g} A"))
        path = write_pvd(folder / "fields" / "sweep.pvd", entries)
        record_written(path)
        return path

    def save(self, folder: str | os.PathLike, argv: Sequence[str] = ("calibrate",)) -> None:
        """Write every file of ``mrcal calibrate`` into ``folder`` (made if missing)."""
        from mrcal.report.calibration_figures import CONCENTRIC_CURRENT, ECCENTRIC_CURRENT

        first, last = self.positions[0], self.positions[-1]
        outputs = self.study.si("outputs")
        with result_folder(folder) as folder:
            write_run_info(folder, self.study, argv)
            write_csv(folder / "induction.csv", self.table)
            write_csv(folder / "fit_residuals.csv", self.residuals())
            write_csv(folder / "inductance.csv", self.inductance.columns())
            if self.concentric:
                write_csv(folder / "induction_concentric.csv", concentric_columns(self.concentric))
            for name, position, current in (("field_concentric_1A.vtu", first, CONCENTRIC_CURRENT),
                                            ("field_eccentric_2A.vtu", last, ECCENTRIC_CURRENT)):
                self.write_field(folder / name, position, current)
            if outputs["fields"] == "all":
                self.write_all_fields(folder)
            if outputs["figures"]:
                for name, fig in self.figures().items():
                    save_figure(fig, folder / name, dpi=outputs["dpi"])
            write_json(folder / "calibration.json", self.record)
        return folder / "calibration.json"


def residual_table(table, fits):
    """Per-point residuals of both fits (data minus law, every row), CSV columns with units."""
    h, i, b = table["film_thickness_m"], table["current_A"], table["B_mean_abs_T"]
    linear, primary = fits["linear"], fits["nonlinear"]
    columns = {"film_thickness_m": h, "current_A": i, "film": table["film"], "B_fem_T": b,
               "B_fit_nonlinear_T": primary.induction(h, i),
               "residual_nonlinear_T": b - primary.induction(h, i),
               "I_over_B_fem_A_per_T": i / b,
               "residual_linear_A_per_T": i / b - (linear.X1 + linear.X2 * h)}
    if "B_linear_reference_T" in table:
        columns["deviation_from_linear"] = nonlinear.linear_deviation(table)
    return columns


def _fit_rows(table):
    """The rows the paper-form fit uses, and the linear-range record (saturating materials).

    With saturating materials the fit uses the rows within 2 % of the linear reference; when
    fewer than three are, the linear reference itself (the I -> 0 limit) is fitted instead.
    """
    rows, record = nonlinear.linear_range(table)
    if rows.sum() >= nonlinear.MIN_FIT_POINTS and np.unique(table["film_thickness_m"][rows]).size > 1:
        record["fit_points"] = "rows within the tolerance"
        return rows, record
    record["fit_points"] = "too few rows within the tolerance: the linear reference (I -> 0)"
    return None, record


def _mesh_record(calibration):
    first = calibration.positions[0]
    return {"elements": first.mesh.n_elements, "nodes": first.mesh.n_nodes,
            "dofs": next(iter(first.fields.values())).n_dofs, "element": "P2 triangle",
            "quick": calibration.options.quick}


def _materials_record(calibration):
    """Materials, peak |B| (both models) and, with saturating materials, the linear range,
    the linear reference fit, the Newton iterations and the tabulated law."""
    c, values = calibration, material_choices_of(calibration.study)
    linearised = c.materials.linearised()
    record = {
        "materials": {"model": values["model"],
                      "steel_curve": None if c.is_linear else values["steel_curve"],
                      "mr_fluid_curve": None if c.is_linear else values["fluid_curve"],
                      "mu_r_initial": {name: linearised.relative_permeability(name)
                                       for name in ("steel", "mr_fluid", "aluminium", "copper")}},
        "peak_B_T": nonlinear.peak_record(c.table)}
    if c.is_linear:
        return record
    reference = dict(c.table, B_mean_abs_T=c.table["B_linear_reference_T"])
    record.update({
        "linear_range": c.linear_range,
        "linear_reference_fit": {k: v.as_dict() for k, v in fit_table(reference).items()},
        "newton_iterations": nonlinear.newton_record(c.positions),
        "knee_B_T": {name: c.materials.material(name).knee for name in ("steel", "mr_fluid")},
        "knee_definition": "lowest B where the secant mu_r = B / (mu0 H) is half the initial",
        "tabulated_law": c.tabulated.table()})
    return record


def calibration_record(calibration):
    """The content of calibration.json (X1 in A/T, X2 in A/(T m))."""
    c, table, primary = calibration, calibration.table, calibration.fit
    return {
        "X1": primary.X1, "X2": primary.X2, "X2_per_mm": primary.X2 * 1e-3,
        "units": {"X1": "A/T", "X2": "A/(T m)", "X2_per_mm": "A/(T mm)",
                  "law": "B [T] = I [A] / (X1 + X2 h [m])"},
        "fit": {"primary": primary.method, "quantity": "B_mean_abs_T",
                "linear": c.fits["linear"].as_dict(), "nonlinear": primary.as_dict()},
        "paper": {"X1_A_per_T": PAPER_X1, "X2_A_per_T_m": PAPER_X2, "X2_reading": X2_READING},
        "mesh": _mesh_record(c),
        "sweep": {"eccentricities_m": [r.eccentricity for r in c.positions],
                  "currents_A": list(np.unique(table["current_A"])),
                  "clearance_m": c.section.clearance,
                  "film_thickness_range_m": [float(table["film_thickness_m"].min()),
                                             float(table["film_thickness_m"].max())],
                  "points": int(table["current_A"].size)},
        "averaging": AVERAGING,
        **({"drawing": c.section.record()} if isinstance(c.section, Drawing) else {}),
        **_materials_record(c),
        "inductance": c.inductance.record(),
        **_coil_flux_record(c),
        **({"axisymmetric": concentric_record(c)} if c.concentric else {}),
        "config_hash": c.study.hash(*SECTIONS),
        "timings_s": {"mesh": sum(r.time_mesh_s for r in c.positions),
                      "assemble_and_solve": sum(r.time_solve_s for r in c.positions),
                      "post_process": sum(r.time_post_s for r in c.positions),
                      "total": c.time_s},
    }


def calibrate(study, options=CalibrateOptions()):
    """Compute the magnetic calibration of ``study``; writes no file.

    Parameters
    ----------
    study : mrcal.config.Study
    options : CalibrateOptions

    Returns
    -------
    Calibration
        ``.X1`` (A/T), ``.X2`` (A/(T m)), ``.law``, ``.table``, ``.fit``; ``.save(folder)``.

    Examples
    --------
    >>> cal = calibrate(Study.default(), CalibrateOptions(quick=True))  # doctest: +SKIP
    >>> cal.law.induction(2.5e-3, 1.0)                                   # doctest: +SKIP
    """
    start = time.perf_counter()
    section, sweep, materials = geometry_of(study), sweep_of(study, options.quick), \
        materials_of(study)
    spacing = spacing_of(study, options.quick)
    if isinstance(section, Drawing):
        check_sweepable(study, section)
    axisymmetric = is_axisymmetric(study)
    solved = Formulated(section, Axisymmetric()) if axisymmetric and isinstance(
        section, Drawing) else section
    positions = run_sweep(solved, materials, spacing, sweep)
    concentric = None
    if axisymmetric and not isinstance(section, Drawing):
        concentric = {f.name: ConcentricSweep.solve(section, f, materials, spacing, sweep,
                                                    fits_of)
                      for f in (Planar(), Axisymmetric())}
    reference = None if materials.is_linear else linear_reference(positions, materials)
    table = induction_table(positions, sweep, reference)
    fits, record = fits_of(table, materials)
    tabulated = None if materials.is_linear else nonlinear.tabulated_law(table)
    return Calibration(study, table, fits, positions, section, options,
                       time.perf_counter() - start, materials, tabulated, record, concentric)


def fits_of(table, materials):
    """Both fits of a B(h, I) table and, with saturating materials, the linear-range record
    (the rows within 2 % of the linear reference, else the reference itself, _fit_rows)."""
    if materials.is_linear:
        return fit_table(table), None
    rows, record = _fit_rows(table)
    return fit_table(table if rows is not None else
                     dict(table, B_mean_abs_T=table["B_linear_reference_T"]), rows), record


def _coil_flux_record(calibration):
    """calibration.json's ``coil_flux`` (none for a planar drawing) and, when the axisymmetric
    Psi(I) is the source, the planar estimate beside it; inductances at the section's
    clearance."""
    c = calibration
    flux = c.coil_flux
    if flux is None:
        return {}
    clearance = c.section.clearance
    record = flux.record(clearance)
    if c.concentric:
        planar = CoilFlux.planar(c.inductance, winding_of(c.study)[1], clearance,
                                 flux.turns).record(clearance)
        record["planar_estimate"] = {k: planar[k] for k in ("source", "apparent_H")}
    return {"coil_flux": record}


def concentric_record(calibration):
    """calibration.json's ``axisymmetric`` block: the concentric fits beside the primary one."""
    c = calibration
    planar, axisymmetric = c.concentric["planar"], c.concentric["axisymmetric"]
    primary = {"X1_A_per_T": c.X1, "X2_A_per_T_m": c.X2}
    return {
        "sweep": "concentric, over the clearance, on the upper half (y = r >= 0) of the "
                 "built-in section; the eccentric sweep (the primary fit) stays planar",
        "clearances_m": axisymmetric.clearances.tolist(),
        "planar_eccentric": primary,
        "planar_concentric": planar.law_record(),
        "axisymmetric_concentric": axisymmetric.law_record(),
        "axisymmetric_vs_planar_concentric": difference(axisymmetric, planar.law_record(),
                                                        c.section.clearance),
        "axisymmetric_vs_planar_eccentric": difference(axisymmetric, primary,
                                                       c.section.clearance),
        "inductance": axisymmetric.inductance.record(),
        "table": "induction_concentric.csv"}


# --------------------------------------------------------------------------- command line


def add_arguments(parser):
    parser.add_argument("--quick", action="store_true",
                        help="coarse mesh (mesh.quick_resolution) and sweep.quick_positions "
                             "positions: a smoke test in a few seconds")


def options_from(args):
    """The typed options of the parsed command line."""
    return CalibrateOptions(quick=bool(args.quick))


def execute(study, out, options):
    """Compute, then save into ``out``; returns the summary the command line reports."""
    calibration = calibrate(study, options)
    calibration.save(out)
    log.info("X1 = %.4f A/T, X2 = %.4f A/(T mm) (paper %.4f, %.4f); %d elements; %.1f s",
             calibration.X1, calibration.X2 * 1e-3, PAPER_X1, PAPER_X2 * 1e-3,
             calibration.positions[0].mesh.n_elements, calibration.time_s)
    return {"X1_A_per_T": calibration.X1, "X2_A_per_T_m": calibration.X2,
            "X2_A_per_T_mm": calibration.X2 * 1e-3, "R2": calibration.fit.r2,
            "elements": calibration.positions[0].mesh.n_elements,
            "calibration": str(out / "calibration.json")}
