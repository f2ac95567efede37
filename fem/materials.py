"""Magnetic materials of the damper: linear, isotropic (saturation and hysteresis neglected)."""

from dataclasses import dataclass

import numpy as np

from geometry.errors import GeometryError
from geometry.regions import COIL_CURRENT_SIGN, MATERIAL

MU0 = 4e-7 * np.pi
"""Vacuum permeability, H/m (the classical value; the 2019 SI differs by 1e-10 relative)."""


@dataclass(frozen=True)
class Materials:
    """Relative permeabilities (dimensionless). Air is 1 by definition.

    Parameters
    ----------
    mu_r_steel : float
        Rings, casings, cage spring, bearing and shaft.
    mu_r_mr_fluid : float
        The magnetorheological film.
    mu_r_aluminium : float
        The bearing sleeve.
    mu_r_copper : float
        The coils.
    """

    mu_r_steel: float = 2000.0
    mu_r_mr_fluid: float = 5.0
    mu_r_aluminium: float = 1.0
    mu_r_copper: float = 1.0

    def __post_init__(self):
        for name in ("mu_r_steel", "mu_r_mr_fluid", "mu_r_aluminium", "mu_r_copper"):
            if not getattr(self, name) > 0:
                raise GeometryError(name, f"must be positive, got {getattr(self, name)!r}")

    def relative_permeability(self, material):
        """mu_r of a material name of geometry.regions.MATERIAL."""
        return 1.0 if material == "air" else getattr(self, "mu_r_" + material)


def reluctivity(tags, materials):
    """Reluctivity nu = 1 / (mu0 mu_r) per element, m/H; a P0 field.

    Parameters
    ----------
    tags : ndarray of int, shape (n_elements,)
        Region tags.
    materials : Materials

    Returns
    -------
    ndarray, shape (n_elements,)
    """
    table = {tag: 1.0 / (MU0 * materials.relative_permeability(m)) for tag, m in MATERIAL.items()}
    return np.vectorize(table.__getitem__, otypes=[float])(tags)


def current_density(tags, density_per_ampere, current=1.0, signs=None):
    """Axial current density J_z per element, A/m^2; a P0 field.

    Parameters
    ----------
    tags : ndarray of int, shape (n_elements,)
    density_per_ampere : float
        Coil current density at 1 A, A/m^2.
    current : float
        Coil current, A.
    signs : mapping of int to float, optional
        Current direction per coil tag; default geometry.regions.COIL_CURRENT_SIGN.
    """
    signs = COIL_CURRENT_SIGN if signs is None else signs
    j = np.zeros(len(tags))
    for tag, sign in signs.items():
        j[tags == tag] = sign * density_per_ampere * current
    return j
