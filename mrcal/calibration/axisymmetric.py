"""The axisymmetric concentric sweep over the clearance: a second way to B(h) (theory §14).

An eccentric film is not axisymmetric, so the eccentric sweep stays planar. The concentric
damper is: its upper half (y = r >= 0) is the (z, r) drawing of fem.Axisymmetric, whose coils
are the real annular ones. Meshing that half at each clearance h (the inner assembly fixed, the
film, the outer ring, coils and casings moved out with h) and fitting B = I / (X1 + X2 h) to
its film means gives X1, X2 of the ring geometry, beside the planar eccentric ones. The sweep
machinery is the planar one (mrcal.calibration.sweep): the half section is a geometry with
``mesh_at(clearance, spacing)``, a ``formulation`` and ``position_name = "clearance"``.
"""

from dataclasses import dataclass, field, replace

import numpy as np

from fem import Axisymmetric
from geometry.mesher import mesh_rectangles
from geometry.regions import BUILT_IN, FILM_NAME, RegionTable


def upper_half(rects):
    """The rectangles at y >= 0, a rectangle crossing the axis (the shaft) cut at y = 0."""
    return [replace(r, y0=max(r.y0, 0.0)) for r in rects if r.y1 > 0.0]


def present_regions(tags):
    """The built-in table restricted to ``tags`` (the bottom film and coils are absent)."""
    return RegionTable({int(t): BUILT_IN[int(t)] for t in np.unique(tags)})


@dataclass(frozen=True)
class ConcentricHalf:
    """The built-in concentric section's upper half, meshed at any clearance, axisymmetric.

    Parameters
    ----------
    section : geometry.DamperSection
        The nominal section: its clearance fixes the cell counts (so every clearance gives one
        topology), its eccentricity is ignored (0).
    """

    section: object
    formulation: object = field(default_factory=Axisymmetric)
    shares_topology = True
    position_name = "clearance"

    @property
    def density_per_ampere(self):
        """Coil current density at 1 A, A/m^2."""
        return self.section.current_density_per_ampere

    def at(self, clearance):
        """The concentric section of clearance ``clearance`` (m)."""
        return replace(self.section, eccentricity=0.0, clearance=clearance)

    def mesh_at(self, clearance, spacing):
        """The TaggedMesh of the upper half at ``clearance`` (m), its table of present tags.

        The far box and the graded air around the damper are the nominal section's (the air
        margin shrinks by the change of clearance, at most 2.25 mm of the default 60 mm), so the cell counts and
        the topology are the same at every clearance.
        """
        nominal = self.at(self.section.clearance)
        x0, x1, _, y1 = nominal.box
        half_x = nominal.inner_ring_length / 2
        films = [r.y0 for r in upper_half(nominal.rectangles()) if r.tag in FILM_NAME]
        mesh = mesh_rectangles(upper_half(nominal.rectangles()),
                               upper_half(self.at(clearance).rectangles()), (x0, x1, 0.0, y1),
                               spacing, ((-half_x, half_x), (0.0, nominal.housing_radius)), films)
        return replace(mesh, regions=present_regions(mesh.tags))


def concentric_table(results, reference=None):
    """One row per clearance and current: the film's mean |B| (T), as CSV columns with units.

    ``reference`` (mrcal.calibration.sweep.linear_reference) adds ``B_linear_reference_T``.
    """
    rows = []
    for k, result in enumerate(results):
        for tag in result.mesh.regions.films():
            for current in sorted(result.fields):
                b_abs, b_normal = result.means(current)[tag]
                row = (result.eccentricity, current, b_abs, b_normal, FILM_NAME[tag])
                if reference is not None:
                    row += (current * reference[k][tag],)
                rows.append(row)
    names = ("film_thickness_m", "current_A", "B_mean_abs_T", "B_mean_normal_T", "film")
    if reference is not None:
        names += ("B_linear_reference_T",)
    return {name: np.array([row[k] for row in rows]) for k, name in enumerate(names)}


@dataclass(frozen=True)
class Formulated:
    """A user's drawing as the sweep's geometry, solved with ``formulation`` (fem.Axisymmetric:
    the drawing is then read as (z, r), and must lie at y >= 0, see
    mrcal.config.schema.magnetics.check_axisymmetric_meshes)."""

    drawing: object
    formulation: object

    @property
    def shares_topology(self):
        return self.drawing.shares_topology

    @property
    def density_per_ampere(self):
        return self.drawing.density_per_ampere

    def mesh_at(self, eccentricity, spacing):
        return self.drawing.mesh_at(eccentricity, spacing)


def concentric_clearances(sweep, clearance):
    """The clearances (m) of the concentric sweep: ``sweep.positions`` from film_min to
    film_max, and the nominal ``clearance`` (the summary's coil inductance is read there)."""
    return np.union1d(np.linspace(sweep.film_min, sweep.film_max, sweep.positions), [clearance])


@dataclass(frozen=True)
class ConcentricSweep:
    """A concentric sweep over the clearance with one formulation: its table, fits and coil.

    Attributes
    ----------
    formulation : str
    clearances : ndarray, shape (n,)
        m.
    table : dict of ndarray
        concentric_table's columns.
    fits : dict
        ``{"linear": LawFit, "nonlinear": LawFit}`` (the stage's fits_of).
    inductance : mrcal.calibration.inductance.SweepInductance
        Per clearance (rows) and current.
    """

    formulation: str
    clearances: np.ndarray
    table: dict
    fits: dict
    inductance: object

    @classmethod
    def solve(cls, section, formulation, materials, spacing, sweep, fits_of):
        """Sweep ``section``'s upper half over the clearance with ``formulation`` (fem.Planar or
        fem.Axisymmetric) at the sweep's currents; ``fits_of(table, materials)`` fits it."""
        from mrcal.calibration.inductance import SweepInductance
        from mrcal.calibration.sweep import linear_reference, solve_chain

        h = concentric_clearances(sweep, section.clearance)
        results = solve_chain(ConcentricHalf(section, formulation), materials, spacing, h,
                              sweep.solved_currents, progress_desc=f"{formulation.name} "
                              "concentric sweep")
        reference = None if materials.is_linear else linear_reference(results, materials)
        table = concentric_table(results, reference)
        fits, _ = fits_of(table, materials)
        return cls(formulation.name, h, table, fits,
                   SweepInductance.of(results, "clearance_m"))

    @property
    def fit(self):
        """The primary (nonlinear least-squares) fit."""
        return self.fits["nonlinear"]

    def law_record(self):
        """X1 (A/T), X2 (A/(T m)) and R^2 of the primary fit."""
        return {"X1_A_per_T": self.fit.X1, "X2_A_per_T_m": self.fit.X2, "R2": self.fit.r2}


def difference(sweep, other, clearance, current=1.0):
    """How ``sweep``'s law differs from ``other`` ({X1_A_per_T, X2_A_per_T_m}): the relative
    differences of X1, X2 and of B at the nominal ``clearance`` (m) and ``current`` (A)."""
    x1, x2 = sweep.fit.X1, sweep.fit.X2
    o1, o2 = other["X1_A_per_T"], other["X2_A_per_T_m"]
    b, b_other = current / (x1 + x2 * clearance), current / (o1 + o2 * clearance)
    return {"X1_relative": x1 / o1 - 1.0, "X2_relative": x2 / o2 - 1.0,
            "B_relative_at_clearance": b / b_other - 1.0, "clearance_m": clearance,
            "current_A": current}


def concentric_columns(concentric):
    """Both concentric tables in one, with a ``formulation`` column (induction_concentric.csv)."""
    sweeps = list(concentric.values())
    names = [n for n in sweeps[0].table if all(n in s.table for s in sweeps)]
    columns = {"formulation": np.concatenate(
        [np.full(s.table["current_A"].size, s.formulation) for s in sweeps])}
    columns.update({n: np.concatenate([s.table[n] for s in sweeps]) for n in names})
    return columns
