"""``mrcal bearing``: the MR damper as a linear bearing (docs/theory.md §12).

:func:`bearing_coefficients` maps the film's equivalent coefficients K_eq, C_eq of circular
centred orbits over (speed = whirl frequency, orbit radius, current), and the small-perturbation
coefficients about static eccentricities where they exist (the bilinear film below p_ambient);
:meth:`BearingMap.save` writes ``bearing.csv``, ``perturbation.csv`` (when they exist),
``bearing.json`` and ``bearing.png``. :func:`ross_bearing` returns a ROSS ``BearingElement`` of
one support: its cage spring and the film in parallel, the film's coefficients at the given
orbit at each speed (the optional ``ross`` extra).
"""

from __future__ import annotations

import dataclasses
import logging
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dynamics.errors import DynamicsError
from dynamics.film.coefficients import orbit_coefficients, perturbation_coefficients
from mrcal.calibration.record import load_law
from mrcal.config.schema.bearing import bearing_grid_of
from mrcal.config.schema.dynamics import resolved_scenario
from mrcal.io.folder import result_folder
from mrcal.io.output import save_figure, write_csv, write_json
from mrcal.io.provenance import write_run_info
from mrcal.ross_export import bearing_element
from mrcal.stages import COMMANDS

if TYPE_CHECKING:  # names of the annotations only (matplotlib loads on first figure)
    from matplotlib.figure import Figure

log = logging.getLogger("mrcal")

HELP = COMMANDS["bearing"].help

MEANING = {
    "orbit": "circular centred orbit of radius r at whirl frequency w = rotor speed: "
             "K_eq = -F_r / r, C_eq = -F_t / (r w) from the first harmonic of the film force "
             "(radial F_r, tangential F_t); the film alone, the cage spring is in parallel",
    "perturbation": "small perturbation about a static eccentricity e along +y at rest: "
                    "K = -dF/dx, C = -dF/dv by central differences; only the bilinear film "
                    "below p_ambient has them (the Bingham film at rest is a rigid plug)",
}


@dataclasses.dataclass(frozen=True)
class BearingMap:
    """Equivalent coefficients of a study's MR film over (speed, orbit radius, current).

    Attributes
    ----------
    study : mrcal.config.Study
    speeds : ndarray, shape (n,)
        Rotor speeds = whirl frequencies, rad/s.
    orbits : ndarray, shape (m,)
        Orbit radii, m (also the static eccentricities of ``perturbation``).
    currents : ndarray, shape (k,)
        Coil currents, A.
    stiffness, damping : ndarray, shape (n, m, k)
        Film K_eq (N/m) and C_eq (N s/m).
    spread : ndarray, shape (n, m, k)
        Relative spread of the rotating-frame force over the orbit's phases (quadrature).
    perturbation : dict
        ``{"stiffness": (m, k, 2, 2) N/m, "damping": (m, k, 2, 2) N s/m}``, or
        ``{"reason": str}`` when the film has none.
    """

    study: object
    scenario: object
    speeds: np.ndarray
    orbits: np.ndarray
    currents: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    spread: np.ndarray
    perturbation: dict

    def columns(self) -> dict[str, np.ndarray]:
        """bearing.csv: one row per (speed, orbit, current), SI units in the names."""
        w, r, i = np.meshgrid(self.speeds, self.orbits, self.currents, indexing="ij")
        clearance = self.scenario.damper.clearance
        return {"speed_rad_per_s": w.ravel(), "orbit_radius_m": r.ravel(),
                "orbit_to_clearance": r.ravel() / clearance, "current_A": i.ravel(),
                "film_stiffness_N_per_m": self.stiffness.ravel(),
                "film_damping_N_s_per_m": self.damping.ravel()}

    def perturbation_columns(self) -> dict[str, np.ndarray] | None:
        """perturbation.csv: one row per (static eccentricity, current), or None."""
        if "reason" in self.perturbation:
            return None
        e, i = np.meshgrid(self.orbits, self.currents, indexing="ij")
        columns = {"eccentricity_y_m": e.ravel(),
                   "eccentricity_to_clearance": e.ravel() / self.scenario.damper.clearance,
                   "current_A": i.ravel()}
        for kind, unit in (("stiffness", "N_per_m"), ("damping", "N_s_per_m")):
            values = self.perturbation[kind]
            for a, row in enumerate("yz"):
                for b, col in enumerate("yz"):
                    columns[f"{kind}_{row}{col}_{unit}"] = values[..., a, b].ravel()
        return columns

    def summary(self) -> dict:
        """bearing.json: the film, the cage springs, the grid and what the numbers mean."""
        return {"damper_model": self.scenario.damper.model,
                "cage_stiffness_N_per_m": list(self.scenario.rotor.cage_stiffness),
                "speeds_rad_per_s": self.speeds, "orbit_radii_m": self.orbits,
                "currents_A": self.currents,
                "largest_phase_spread": float(self.spread.max()),
                "perturbation_available": "reason" not in self.perturbation,
                **({"perturbation_reason": self.perturbation["reason"]}
                   if "reason" in self.perturbation else {}),
                "meaning": MEANING}

    def figure(self) -> Figure:
        """K_eq and C_eq against speed: a colour per current, a line style per orbit."""
        from mrcal.report.canvas import subplots

        fig, (top, bottom) = subplots(2, 1, figsize=(7, 7), sharex=True)
        styles = ("-", "--", "-.", ":")
        clearance = self.scenario.damper.clearance
        for k, current in enumerate(self.currents):
            colour = f"C{k % 10}"
            for j, radius in enumerate(self.orbits):
                label = f"{current:g} A, r = {radius / clearance:.2f} c"
                style = styles[j % len(styles)]
                top.plot(self.speeds, self.stiffness[:, j, k], style, color=colour, label=label)
                bottom.plot(self.speeds, self.damping[:, j, k], style, color=colour)
        top.set_ylabel("film stiffness K_eq [N/m]")
        bottom.set_ylabel("film damping C_eq [N s/m]")
        bottom.set_yscale("log")
        bottom.set_xlabel("speed = whirl frequency ω [rad/s]")
        top.set_title("MR film on circular centred orbits: equivalent coefficients", fontsize=10)
        top.legend(fontsize=7, ncol=2)
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
        return fig

    def save(self, folder: str | os.PathLike, argv: Sequence[str] = ("bearing",)) -> None:
        """Write bearing.csv, perturbation.csv (if any), bearing.json, bearing.png."""
        outputs = self.study.si("outputs")
        with result_folder(folder) as folder:
            write_run_info(folder, self.study, argv)
            write_csv(folder / "bearing.csv", self.columns())
            perturbation = self.perturbation_columns()
            if perturbation is not None:
                write_csv(folder / "perturbation.csv", perturbation)
            write_json(folder / "bearing.json", self.summary())
            if outputs["figures"]:
                save_figure(self.figure(), folder / "bearing.png", dpi=int(outputs["dpi"]))


def bearing_coefficients(study, law=None, speeds=None, orbits=None, currents=None):
    """The coefficient map of ``study``'s film; writes no file.

    Parameters
    ----------
    study : mrcal.config.Study
    law : dynamics.InductionLaw, optional
        B(h, I), e.g. ``mrcal.calibrate(study).law``; default the [damper] X1, X2.
    speeds : array_like, optional
        Speeds = whirl frequencies, rad/s; default [bearing] speeds.
    orbits : array_like, optional
        Orbit radii, m; default [bearing] orbit_ratios times the clearance.
    currents : array_like, optional
        Currents, A; default [bearing] currents.

    Returns
    -------
    BearingMap
    """
    grid, scenario = bearing_grid_of(study), resolved_scenario(study, law)
    damper = scenario.damper
    speeds = np.atleast_1d(np.asarray(grid.speeds if speeds is None else speeds, dtype=float))
    orbits = np.atleast_1d(np.asarray(np.asarray(grid.orbit_ratios) * damper.clearance
                                      if orbits is None else orbits, dtype=float))
    currents = np.atleast_1d(np.asarray(grid.currents if currents is None else currents,
                                        dtype=float))
    oc = orbit_coefficients(damper, orbits[None, :, None], speeds[:, None, None],
                            currents[None, None, :])
    return BearingMap(study, scenario, speeds, orbits, currents, oc.stiffness, oc.damping, oc.spread,
                      _perturbation(damper, orbits, currents))


def _perturbation(damper, eccentricities, currents):
    """The small-perturbation coefficients on the grid, or the reason there are none."""
    try:
        pairs = [[perturbation_coefficients(damper, e, 0.0, i) for i in currents]
                 for e in eccentricities]
    except DynamicsError as error:
        return {"reason": str(error)}
    return {"stiffness": np.array([[k for k, _ in row] for row in pairs]),
            "damping": np.array([[c for _, c in row] for row in pairs])}


def ross_bearing(study, orbit, current, speeds, node=0, support=0, law=None, tag=None):
    """One support of ``study``'s rotor as a ROSS ``BearingElement`` (needs the ``ross`` extra).

    The cage spring and the MR film in parallel, as ROSS expects of one element on one node:
    k = k_cage + K_eq(w, r), c = C_eq(w, r), isotropic, at each speed w (synchronous whirl).

    Parameters
    ----------
    study : mrcal.config.Study
    orbit : float or array_like, shape (n,)
        Orbit radius of the journal, m: one for all speeds, or one per speed (e.g. the steady
        orbit at each speed).
    current : float
        Coil current, A.
    speeds : array_like, shape (n,)
        Rotor speeds, rad/s (ROSS interpolates the coefficients between them).
    node : int
        ROSS node of the element.
    support : int
        Which support's cage spring (0 = B1, 1 = B2).
    law : dynamics.InductionLaw, optional
    tag : str, optional

    Returns
    -------
    ross.BearingElement

    Raises
    ------
    ImportError
        ROSS is not installed (the message names the extra).
    """
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    scenario = resolved_scenario(study, law)
    oc = orbit_coefficients(scenario.damper, np.broadcast_to(orbit, speeds.shape), speeds,
                            current)
    cage = scenario.rotor.cage_stiffness[support]
    return bearing_element(node, cage + oc.stiffness, oc.damping, speeds, tag)


# --------------------------------------------------------------------------- command line


def add_arguments(parser):
    parser.add_argument("--calibration", metavar="FILE", type=Path,
                        help="calibration.json from 'mrcal calibrate': its X1, X2 replace "
                             "damper.X1_A_per_T, damper.X2_A_per_T_mm")


def options_from(args):
    """The calibration file, if any (the grid is the study's [bearing] section)."""
    return args.calibration


def check(study, calibration):
    """The calibration file loads (everything else was validated with the study)."""
    if calibration is not None:
        load_law(calibration)


def execute(study, out, calibration=None):
    """Compute the map, then save it into ``out``."""
    law = load_law(calibration) if calibration is not None else None
    result = bearing_coefficients(study, law)
    result.save(out)
    log.info("bearing: %d points, K_eq %.3g ... %.3g N/m, C_eq %.3g ... %.3g N s/m",
             result.stiffness.size, result.stiffness.min(), result.stiffness.max(),
             result.damping.min(), result.damping.max())
    return {"points": int(result.stiffness.size)}
