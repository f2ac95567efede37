"""Figures of fem.formulation = "axisymmetric": B(h) of the planar eccentric, the planar
concentric and the axisymmetric concentric sweeps side by side, with their fitted laws, and the
coil's inductance against the clearance."""

import numpy as np

from mrcal.config.schema.magnetics import sweep_of
from mrcal.report.canvas import subplots

FIGURE_B = "induction_planar_vs_axisymmetric.png"
FIGURE_L = "inductance_vs_clearance.png"
MARKERS = {"planar": "s", "axisymmetric": "^"}


def _mm(value):
    return np.asarray(value) * 1e3


def axisymmetric_figures(calibration):
    """``{file name: Figure}`` of a calibration with its concentric sweeps; {} without them."""
    if not calibration.concentric:
        return {}
    return {FIGURE_B: figure_planar_vs_axisymmetric(calibration),
            FIGURE_L: figure_inductance(calibration.concentric["axisymmetric"])}


def figure_planar_vs_axisymmetric(calibration):
    """Mean film |B| against h at the largest and the smallest swept current: the planar
    eccentric points (the primary law), both concentric sweeps' points and each fitted law."""
    c = calibration
    fig, ax = subplots(figsize=(7.0, 4.6))
    swept = tuple(sweep_of(c.study).currents)
    h_line = np.linspace(c.table["film_thickness_m"].min(), c.table["film_thickness_m"].max(),
                         200)
    for k, current in enumerate(sorted({min(swept), max(swept)})):
        color = f"C{k}"
        rows = np.isclose(c.table["current_A"], current)
        ax.plot(_mm(c.table["film_thickness_m"][rows]), c.table["B_mean_abs_T"][rows], "o",
                ms=3.5, mfc="none", color=color, label=f"planar eccentric, {current:g} A")
        ax.plot(_mm(h_line), c.fit.induction(h_line, current), "-", lw=1, color=color)
        for name, sweep in c.concentric.items():
            rows = np.isclose(sweep.table["current_A"], current)
            ax.plot(_mm(sweep.table["film_thickness_m"][rows]),
                    sweep.table["B_mean_abs_T"][rows], MARKERS[name], ms=4, color=color,
                    label=f"{name} concentric, {current:g} A")
        axi = c.concentric["axisymmetric"].fit
        ax.plot(_mm(h_line), axi.induction(h_line, current), "--", lw=1, color=color)
    planar, axi = c.fit, c.concentric["axisymmetric"].fit
    ax.plot([], [], "k-", lw=1, label=f"planar eccentric fit: X1 = {planar.X1:.4f} A/T, "
            f"X2 = {planar.X2 * 1e-3:.4f} A/(T mm)")
    ax.plot([], [], "k--", lw=1, label=f"axisymmetric concentric fit: X1 = {axi.X1:.4f} A/T, "
            f"X2 = {axi.X2 * 1e-3:.4f} A/(T mm)")
    ax.set_xlabel("film thickness h [mm] (eccentric: c ± e; concentric: the clearance)")
    ax.set_ylabel("mean induction in the film |B| [T]")
    ax.set_title("B(h): planar cut against the annular coils (axisymmetric)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6.5)
    return fig


def figure_inductance(sweep):
    """The coil's apparent and differential inductance of the whole ring against the clearance,
    one line per current (axisymmetric concentric sweep)."""
    ind = sweep.inductance
    fig, ax = subplots(figsize=(6.4, 4.4))
    for j, current in enumerate(ind.current_A):
        ax.plot(_mm(ind.positions_m), ind.apparent_H[:, j], "o-", ms=3, color=f"C{j}",
                label=f"Ψ/I, {current:g} A")
        ax.plot(_mm(ind.positions_m), ind.differential_H[:, j], ":", color=f"C{j}",
                label=f"dΨ/dI, {current:g} A")
    ax.set_xlabel("clearance (concentric film) [mm]")
    ax.set_ylabel(f"inductance of the whole coil [{ind.unit}]")
    ax.set_yscale("log")
    ax.set_title("Coil inductance, axisymmetric FEM")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6.5, ncol=2)
    return fig
