"""``mrcal campbell``: Campbell diagram of the rigid rotor on its cage springs (paper fig. 12).

Writes ``campbell.csv`` (whirl frequencies against speed, forward and backward, on the cage
springs), ``campbell_locked.csv`` (the same with the dampers locked, on the rolling bearings),
``critical_speeds.json``, ``campbell.png`` and ``fig10_rotor.png`` (the rotor drawn to scale).
"""

from __future__ import annotations

import dataclasses
import logging
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dynamics.rotor.campbell import campbell as free_campbell
from dynamics.rotor.campbell import locked_campbell
from mrcal.config.schema.dynamics import resolved_scenario
from mrcal.io.output import save_figure, write_csv, write_json
from mrcal.io.folder import result_folder
from mrcal.io.notebook import Displayed, inline
from mrcal.io.provenance import write_run_info
from mrcal.stages import COMMANDS

if TYPE_CHECKING:  # names of the annotations only (matplotlib loads on first figure)
    from matplotlib.figure import Figure

log = logging.getLogger("mrcal")

HELP = COMMANDS["campbell"].help


LOCKED_MEANS = ("films that do not move: the cage springs carry no dynamic load and the rotor "
                "rests on its rolling bearings (rotor.bearing_stiffness_N_per_m)")


@dataclasses.dataclass(frozen=True, repr=False)
class CampbellResult(Displayed):
    """Campbell diagrams of the rigid rotor on its cage springs and with locked dampers.

    Attributes
    ----------
    study : mrcal.config.Study
    scenario : mrcal.Scenario
        The resolved scenario the diagrams are of (its rotor, speeds and speed range).
    free, locked : dynamics.rotor.campbell.CampbellDiagram
        On the cage springs, and on the rolling bearings only (locked films).
    """

    study: object
    scenario: object
    free: object
    locked: object

    @property
    def speeds(self) -> np.ndarray:
        """Rotor speeds of the diagram, rad/s, shape (n,)."""
        return self.free.speeds

    @property
    def forward(self) -> np.ndarray:
        """Forward whirl frequencies on the cage springs, rad/s, shape (n, branches)."""
        return self.free.forward

    @property
    def backward(self) -> np.ndarray:
        """Backward whirl frequencies on the cage springs, rad/s, shape (n, branches)."""
        return self.free.backward

    @property
    def critical_speeds(self) -> dict[str, list[float]]:
        """``{"forward_rad_per_s": [...], "backward_rad_per_s": [...], "locked_...": [...]}``."""
        return {"forward_rad_per_s": list(self.free.forward_critical),
                "backward_rad_per_s": list(self.free.backward_critical),
                "locked_forward_rad_per_s": list(self.locked.forward_critical),
                "locked_backward_rad_per_s": list(self.locked.backward_critical)}

    def figure(self) -> Figure:
        """The Campbell diagram (paper fig. 12) as a matplotlib Figure."""
        return inline(_figure(self.free, self.scenario.speed_range))

    def plot(self) -> Figure:
        """The Campbell diagram (paper fig. 12), a matplotlib Figure (same as :meth:`figure`)."""
        return self.figure()

    def rotor_figure(self) -> Figure:
        """The rotor on its supports and dampers, to scale (paper fig. 10), a Figure."""
        return rotor_figure(self.scenario)

    def _headline(self):
        return "critical speeds: " + ", ".join(
            f"{key.replace('_rad_per_s', '')} {' '.join(f'{w:.1f}' for w in values)}"
            for key, values in self.critical_speeds.items() if values) + " rad/s"

    def _summary_rows(self):
        return [(key.replace("_rad_per_s", "").replace("_", " ") + " critical speed", w, "rad/s")
                for key, values in self.critical_speeds.items() for w in values]

    def save(self, folder: str | os.PathLike, argv: Sequence[str] = ("campbell",)) -> None:
        """Write campbell.csv, campbell_locked.csv, critical_speeds.json, campbell.png."""
        outputs = self.study.si("outputs")
        with result_folder(folder) as folder:
            write_run_info(folder, self.study, argv)
            write_csv(folder / "campbell.csv", _columns(self.free))
            write_csv(folder / "campbell_locked.csv", _columns(self.locked))
            write_json(folder / "critical_speeds.json", {
                **self.critical_speeds, "locked_means": LOCKED_MEANS,
                "speed_range_rad_per_s": [float(self.speeds[0]), float(self.speeds[-1])]})
            if outputs["figures"]:
                save_figure(self.figure(), folder / "campbell.png", dpi=int(outputs["dpi"]))
                save_figure(self.rotor_figure(), folder / "fig10_rotor.png",
                            dpi=int(outputs["dpi"]))


def rotor_figure(scenario):
    """Paper fig. 10 of ``scenario``: its rotor and damper drawn to scale."""
    from mrcal.report.runup_figures import figure_rotor
    return inline(figure_rotor(scenario.rotor.summary(), scenario.damper.summary()))


def campbell(study):
    """Campbell diagrams of ``study``'s rotor, free and locked; writes no file.

    Returns
    -------
    CampbellResult
        ``.speeds``, ``.forward``, ``.backward`` (rad/s), ``.critical_speeds``; ``.save(folder)``.
    """
    scenario = resolved_scenario(study)
    rotor = scenario.rotor
    return CampbellResult(study, scenario, free_campbell(rotor, scenario.campbell_speeds),
                          locked_campbell(rotor, scenario.bearing_stiffness))


def _columns(diagram):
    columns = {"omega_rad_per_s": diagram.speeds}
    for direction in ("forward", "backward"):
        branches = getattr(diagram, direction)
        for j in range(branches.shape[1]):
            columns[f"{direction}_{j + 1}_rad_per_s"] = branches[:, j]
    return columns


# --------------------------------------------------------------------------- command line


def add_arguments(parser):
    """No options beyond the common ones: speeds come from [speed] campbell_max_speed_rad_per_s."""


def options_from(args):
    """No typed options: the study says everything."""
    return None


def execute(study, out, options=None):
    """Compute, then save into ``out``; returns the critical speeds."""
    result = campbell(study)
    result.save(out)
    critical = result.critical_speeds
    log.info("forward critical speeds %s rad/s, backward %s rad/s",
             ", ".join(f"{w:.1f}" for w in critical["forward_rad_per_s"]) or "none",
             ", ".join(f"{w:.1f}" for w in critical["backward_rad_per_s"]) or "none")
    return critical


def _figure(free, speed_range):
    """Paper fig. 12: whirl frequencies, the 1x line, the critical speeds marked and labelled,
    and a top/right axis in rpm."""
    from mrcal.report.canvas import subplots

    fig, ax = subplots(figsize=(7, 5))
    w = free.speeds
    for j in range(free.forward.shape[1]):
        ax.plot(w, free.forward[:, j], "b-", label="forward whirl" if j == 0 else None)
    for j in range(free.backward.shape[1]):
        ax.plot(w, free.backward[:, j], "r--", label="backward whirl" if j == 0 else None)
    ax.plot(w, w, "k-", lw=0.8, label="synchronous (1x)")
    # forward labels above-left of the 1x line, backward ones below-right: both stay readable
    # when the two critical speeds lie close together
    for values, marker, size, name, offset, align in (
            (free.forward_critical, "bo", 10, "forward", (-14, 16), "right"),
            (free.backward_critical, "rs", 6, "backward", (16, -30), "left")):
        for k, value in enumerate(values):
            ax.plot([value], [value], marker, ms=size, mfc="none", mew=1.6, zorder=5,
                    label=f"{name} critical speed" if k == 0 else None)
            ax.annotate(f"{name}: {value:.1f} rad/s\n({value * 30 / np.pi:.0f} rpm)",
                        (value, value), xytext=offset, textcoords="offset points", ha=align,
                        fontsize=8, color=marker[0], zorder=6,
                        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none",
                              "alpha": 0.85},
                        arrowprops={"arrowstyle": "-", "color": marker[0], "lw": 0.6})
    ax.axvspan(*speed_range, color="0.92", label="run-up range", zorder=0)
    ax.set_xlabel("rotor speed ω [rad/s]")
    ax.set_ylabel("whirl frequency [rad/s]")
    ax.set_title("Campbell diagram (paper fig. 12), rotor on cage springs", fontsize=10)
    ax.set_xlim(0, w[-1])
    ax.set_ylim(0, 1.2 * max(np.nanmax(free.forward[:, 0]), w[-1]))
    to_rpm, from_rpm = (lambda x: np.asarray(x) * 30 / np.pi), (lambda r: np.asarray(r) * np.pi / 30)
    ax.secondary_xaxis("top", functions=(to_rpm, from_rpm)).set_xlabel("rotor speed [rpm]")
    ax.secondary_yaxis("right", functions=(to_rpm, from_rpm)).set_ylabel("whirl frequency "
                                                                         "[rev/min]")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    return fig
