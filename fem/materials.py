"""Magnetic materials: objects giving the reluctivity nu(|B|^2) at the quadrature points.

A material is any object with

* ``nu(b2)``: reluctivity nu = H / B, m/H, at squared induction b2 = |B|^2 (T^2);
* ``dnu_db2(b2)``: its derivative d nu / d(|B|^2), m/(H T^2), for Newton's tangent;
* ``energy(b2)``: the magnetic energy density 1/2 int_0^b2 nu(s) ds, J/m^3 (line search);
* ``is_linear``: True when nu does not depend on |B| (one solve then serves every current);
* ``mu_r_initial``: the relative permeability at B -> 0.

``LinearMaterial`` is the paper's model (docs/theory.md §1); fem.bh_curves.BHCurve is the
saturating one. ``Materials`` maps the regions' material names (geometry.regions.MATERIAL) to
material objects.
"""

from dataclasses import dataclass

import numpy as np

from geometry.errors import GeometryError
from geometry.regions import COIL_CURRENT_SIGN, MATERIAL

MU0 = 4e-7 * np.pi
"""Vacuum permeability, H/m (the classical value; the 2019 SI differs by 1e-10 relative)."""


@dataclass(frozen=True)
class LinearMaterial:
    """A linear isotropic material, B = mu0 mu_r H.

    Parameters
    ----------
    mu_r : float
        Relative permeability (dimensionless, > 0).
    """

    mu_r: float

    is_linear = True

    def __post_init__(self):
        if not self.mu_r > 0:
            raise GeometryError("mu_r", f"must be positive, got {self.mu_r!r}")

    @property
    def mu_r_initial(self):
        return self.mu_r

    def nu(self, b2):
        """Reluctivity 1 / (mu0 mu_r), m/H, broadcast to the shape of ``b2`` (T^2)."""
        return np.full(np.shape(b2), 1.0 / (MU0 * self.mu_r))

    def dnu_db2(self, b2):
        """d nu / d(|B|^2) = 0, m/(H T^2)."""
        return np.zeros(np.shape(b2))

    def energy(self, b2):
        """Energy density nu |B|^2 / 2, J/m^3."""
        return 0.5 * np.asarray(b2) / (MU0 * self.mu_r)


AIR = LinearMaterial(1.0)


@dataclass(frozen=True)
class Materials:
    """The material of each kind of region (geometry.regions.MATERIAL names).

    The ``mu_r_*`` fields are the paper's linear model (the configuration's [materials]
    section). ``steel`` and ``mr_fluid`` optionally replace the linear steel and fluid by any
    material object, e.g. a saturating fem.bh_curves.BHCurve; aluminium, copper and air stay
    linear.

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
    steel, mr_fluid : material object, optional
        Replaces ``mu_r_steel`` / ``mu_r_mr_fluid`` (see the module docstring).
    """

    mu_r_steel: float = 2000.0
    mu_r_mr_fluid: float = 5.0
    mu_r_aluminium: float = 1.0
    mu_r_copper: float = 1.0
    steel: object = None
    mr_fluid: object = None

    def __post_init__(self):
        for name in ("mu_r_steel", "mu_r_mr_fluid", "mu_r_aluminium", "mu_r_copper"):
            if not getattr(self, name) > 0:
                raise GeometryError(name, f"must be positive, got {getattr(self, name)!r}")

    def material(self, name):
        """The material object of a material name of geometry.regions.MATERIAL."""
        if name == "air":
            return AIR
        given = getattr(self, name, None) if name in ("steel", "mr_fluid") else None
        return given if given is not None else LinearMaterial(getattr(self, "mu_r_" + name))

    def relative_permeability(self, name):
        """Initial (B -> 0) relative permeability of a material name."""
        return self.material(name).mu_r_initial

    @property
    def is_linear(self):
        """True when every material is linear: the field then scales with the current."""
        return all(self.material(name).is_linear for name in set(MATERIAL.values()))

    def linearised(self):
        """The same regions with each material replaced by its initial permeability."""
        return Materials(*(self.relative_permeability(n)
                           for n in ("steel", "mr_fluid", "aluminium", "copper")))


def region_materials(materials, regions=MATERIAL):
    """Material object of each region tag present in ``regions`` (tag -> material name)."""
    return {tag: materials.material(name) for tag, name in regions.items()}


def material_groups(tags, by_tag):
    """The elements of each distinct material, as a tuple of (material, element indices).

    Regions with equal materials are evaluated together (one call per material); material
    objects are hashable (frozen dataclasses by value, others by identity).
    """
    groups = {}
    for tag, material in by_tag.items():
        cells = np.flatnonzero(tags == tag)
        if cells.size:
            groups.setdefault(material, [material, []])[1].append(cells)
    return tuple((m, np.sort(np.concatenate(c))) for m, c in groups.values())


def reluctivity(groups, b2):
    """Reluctivity nu and d nu / d(|B|^2) at the quadrature points.

    Parameters
    ----------
    groups : tuple of (material, ndarray of int)
        See material_groups.
    b2 : ndarray, shape (n_elements, n_quadrature_points)
        |B|^2, T^2.

    Returns
    -------
    nu : ndarray, shape of b2, m/H
    dnu : ndarray, shape of b2, m/(H T^2)
    """
    nu, dnu = np.empty_like(b2), np.zeros_like(b2)
    for material, cells in groups:
        local = b2[cells]
        nu[cells] = material.nu(local)
        if not material.is_linear:
            dnu[cells] = material.dnu_db2(local)
    return nu, dnu


def energy_density(groups, b2):
    """Magnetic energy density 1/2 int_0^|B|^2 nu ds at the quadrature points, J/m^3."""
    w = np.empty_like(b2)
    for material, cells in groups:
        w[cells] = material.energy(b2[cells])
    return w


def current_density(tags, density_per_ampere, current=1.0, signs=None, turns=None,
                    element_areas=None):
    """Axial current density J_z per element, A/m^2; a P0 field.

    Parameters
    ----------
    tags : ndarray of int, shape (n_elements,)
    density_per_ampere : float
        Coil current density at 1 A, A/m^2 (coils without their own turns).
    current : float
        Coil current, A.
    signs : mapping of int to float, optional
        Current direction per coil tag; default geometry.regions.COIL_CURRENT_SIGN.
    turns : mapping of int to float, optional
        Turns of the coil tags that have their own (a user's drawing): their density is
        turns / area of the region, the current being carried by every turn in series.
    element_areas : ndarray, shape (n_elements,), optional
        Element areas, m^2 (needed with ``turns``).
    """
    signs = COIL_CURRENT_SIGN if signs is None else signs
    turns = turns or {}
    j = np.zeros(len(tags))
    for tag, sign in signs.items():
        cells = tags == tag
        density = (turns[tag] / element_areas[cells].sum() if tag in turns
                   else density_per_ampere)
        j[cells] = sign * density * current
    return j
