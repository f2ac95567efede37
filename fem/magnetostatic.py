"""Magnetostatics of one geometry at one current: -div(nu grad A) = J, A = 0 on the far boundary.

P2 Lagrange elements (docs/theory.md §1). The reluctivity is evaluated at the quadrature points
from each region's material object (fem.materials) and the weak forms come from a formulation
object (fem.formulation.Planar). ``MagnetostaticProblem`` solves at any current and returns a
``FieldSolution`` of plain arrays; scikit-fem objects stay inside this package. When every
material is linear, ``solve_currents`` solves once and scales (exact); otherwise each current is
solved by Newton's method (fem.newton).
"""

from dataclasses import dataclass, replace

import numpy as np
from skfem import Basis, ElementTriP2, MeshTri

from fem.formulation import Planar, Quadrature
from fem.induction import element_mean_induction, film_means, peak_induction
from fem.linear_solver import factorized_solve
from fem.materials import current_density, material_groups, region_materials, reluctivity
from fem.newton import NewtonSettings, solve_nonlinear
from fem.p2_space import P2Space
from fem.system import InteriorSystem
from geometry.regions import BUILT_IN, RegionTable


def p2_basis(tagged_mesh):
    """Quadratic Lagrange basis on a geometry.TaggedMesh (3-point rule, exact for P0 data)."""
    mesh = MeshTri(np.ascontiguousarray(tagged_mesh.points),
                   np.ascontiguousarray(tagged_mesh.triangles))
    return Basis(mesh, ElementTriP2(), intorder=2)


def p2_space(tagged_mesh):
    """The P2 dof numbering of a geometry.TaggedMesh (scikit-fem's, built without a basis)."""
    return P2Space.of(tagged_mesh.points, tagged_mesh.triangles)


def p2_dof_count(tagged_mesh):
    """Number of P2 degrees of freedom of a mesh (vertices plus edges)."""
    return p2_space(tagged_mesh).n_dofs


@dataclass(frozen=True)
class FieldSolution:
    """The field of one geometry at one current, as plain arrays.

    Attributes
    ----------
    current : float
        Coil current, A.
    a : ndarray, shape (n_dofs,)
        A_z at the P2 dofs, Wb/m.
    a_vertices : ndarray, shape (n_nodes,)
        A_z at the mesh vertices, Wb/m (flux lines).
    bx, by : ndarray, shape (n_elements, n_quadrature_points)
        Flux density at the quadrature points, T.
    measure : ndarray, shape (n_elements, n_quadrature_points)
        Quadrature weights times the Jacobian, m^2.
    tags : ndarray of int, shape (n_elements,)
        Region tags.
    iterations : int
        Newton iterations (0 for a direct linear solve or a scaled one).
    residuals : tuple of float
        Relative residual before each Newton step and after the last one (empty when linear).
    regions : geometry.regions.RegionTable
        What each tag is (the mesh's table).
    """

    current: float
    a: np.ndarray
    a_vertices: np.ndarray
    bx: np.ndarray
    by: np.ndarray
    measure: np.ndarray
    tags: np.ndarray
    iterations: int = 0
    residuals: tuple = ()
    regions: RegionTable = BUILT_IN

    @property
    def n_dofs(self):
        """Number of P2 degrees of freedom."""
        return self.a.size

    @property
    def b_abs(self):
        """|B| at the quadrature points, T, shape (n_elements, n_quadrature_points)."""
        return np.hypot(self.bx, self.by)

    def element_mean_induction(self):
        """Mean |B| per element, T, shape (n_elements,)."""
        return element_mean_induction(self.bx, self.by, self.measure)

    def film_means(self, films=None):
        """tag -> (mean |B|, mean outward normal B) over each film, T; see fem.induction.

        ``films`` (tag -> outward normal) defaults to the films of the mesh's region table.
        """
        films = self.regions.films() if films is None else films
        return film_means(self.bx, self.by, self.measure, self.tags, films)

    def peak_induction(self):
        """Largest |B| at the quadrature points per region tag, T."""
        return peak_induction(self.bx, self.by, self.tags)

    def peak_by_material(self, regions=None):
        """Largest |B| per material name of ``regions`` (tag -> name; default the mesh's), T."""
        regions = self.regions.materials() if regions is None else regions
        peaks = {}
        for tag, b in self.peak_induction().items():
            name = regions.get(tag, "air")
            peaks[name] = max(peaks.get(name, 0.0), b)
        return peaks


def scaled_field(field, current):
    """The field of linear materials at another current: every quantity scales with it."""
    s = current / field.current
    return replace(field, current=float(current), a=field.a * s, a_vertices=field.a_vertices * s,
                   bx=field.bx * s, by=field.by * s)


class MagnetostaticProblem:
    """One geometry with its materials and coils, ready to be solved at any current.

    Parameters
    ----------
    tagged_mesh : geometry.TaggedMesh
    materials : fem.materials.Materials
        Or any object with ``material(name)`` and ``is_linear``.
    density_per_ampere : float
        Coil current density at 1 A, A/m^2.
    formulation : object, optional
        Weak forms and B = curl A; default fem.formulation.Planar().
    solver : callable, optional
        Factory (matrix, ordered) -> solve function, see fem.linear_solver.
    system : fem.system.InteriorSystem, optional
        Pattern and ordering of another mesh of the same topology, reused when it fits.
    signs : mapping of int to float, optional
        Current direction per coil tag; default the coils of the mesh's region table.
    newton : fem.newton.NewtonSettings, optional
        Stopping rule of Newton's method (saturating materials only).
    position : str, optional
        Where this geometry sits in a sweep (e.g. "eccentricity 2.25 mm"), for error messages.
    tangents : fem.newton.TangentFactors, optional
        Factorisations kept across the Newton steps of this and neighbouring problems of the
        same system (a sweep); default: every Newton step factorises its tangent.
    """

    def __init__(self, tagged_mesh, materials, density_per_ampere, formulation=None,
                 solver=factorized_solve, system=None, signs=None, newton=None, position=None,
                 tangents=None):
        self.tangents = tangents
        self.formulation = formulation or Planar()
        self.newton = newton or NewtonSettings()
        self.position = position
        space = p2_space(tagged_mesh)
        self.quadrature = Quadrature.of_space(tagged_mesh.points, space)
        self._vertex_dofs = np.arange(space.n_vertices)
        self.tags = tagged_mesh.tags
        self.regions = tagged_mesh.regions
        self.materials = material_groups(
            self.tags, region_materials(materials, self.regions.materials()))
        self.is_linear = all(m.is_linear for m, _ in self.materials)
        self.solver = solver
        self.measure = self.formulation.measure(self.quadrature)
        signs = self.regions.coil_signs() if signs is None else signs
        turns = {t: r.turns for t, r in self.regions.regions.items()
                 if r.is_coil and r.turns is not None}
        self._unit_load = self.formulation.load(self.quadrature, current_density(
            self.tags, density_per_ampere, 1.0, signs, turns, self.measure.sum(axis=1)))
        self._linear_stiffness = None
        if self.is_linear:
            nu, _ = reluctivity(self.materials, np.zeros_like(self.measure))
            self._linear_stiffness = self.formulation.element_matrices(self.quadrature, nu)
        self._tangent_parts = None
        fits = system is not None and system.fits(self.quadrature)
        self.system = system if fits else InteriorSystem(
            self.quadrature, space.boundary_dofs, space.doflocs)

    @property
    def n_dofs(self):
        return self.quadrature.n_dofs

    def load(self, current):
        """Load vector int J v at ``current`` (A), A."""
        return self._unit_load * current

    def tangent_entries(self, nu, dnu, grad_a):
        """Element entries of Newton's tangent (see Planar.element_matrices) at the reluctivity
        ``nu``, its derivative ``dnu`` and grad A at the quadrature points.

        Only the saturating elements' entries change from one Newton step to the next; the
        linear ones' (air, aluminium, copper: half the elements) are kept from the first call.
        """
        if self._tangent_parts is None:
            saturating = np.sort(np.concatenate(
                [cells for material, cells in self.materials if not material.is_linear]))
            kept = self.formulation.element_matrices(self.quadrature, nu)
            self._tangent_parts = (saturating, self.quadrature.restricted(saturating),
                                   kept.reshape(self.tags.size, -1))
        saturating, quadrature, kept = self._tangent_parts
        entries = kept.copy()
        entries[saturating] = self.formulation.element_matrices(
            quadrature, nu[saturating], dnu[saturating], grad_a[:, saturating]
        ).reshape(saturating.size, -1)
        return entries.ravel()

    def field(self, a, current, iterations=0, residuals=()):
        """FieldSolution of the potential ``a`` (Wb/m) at ``current`` (A)."""
        bx, by = self.formulation.flux_density(self.quadrature, a)
        return FieldSolution(float(current), a, a[self._vertex_dofs], bx, by,
                             self.measure, self.tags, iterations, tuple(residuals), self.regions)

    def solve_linear(self, current):
        """Direct solve with the linear materials' stiffness."""
        system = self.system
        matrix = system.matrix(self._linear_stiffness)
        x = self.solver(matrix, system.ordered)(system.restrict(self.load(current)))
        return self.field(system.expand(x), current)

    def solve(self, current, start=None):
        """The field at ``current`` (A); ``start`` (a FieldSolution) starts Newton's method."""
        if self.is_linear:
            return self.solve_linear(current)
        return solve_nonlinear(self, current, start)

    def solve_currents(self, currents, reference=1.0, starts=None):
        """Fields at each current (A), as a dict current -> FieldSolution.

        Linear materials: one solve at ``reference`` (A), scaled exactly to each current.
        Otherwise every current is solved by Newton's method, in increasing order. Each starts
        from ``starts[current]`` when given (the field of a neighbouring geometry of the same
        topology, e.g. the previous eccentricity of a sweep), else from the previous current's
        field (continuation in the current), else from A = 0.
        """
        if self.is_linear:
            base = self.solve_linear(reference)
            return {float(i): scaled_field(base, i) for i in currents}
        starts = starts or {}
        fields, previous = {}, None
        for current in sorted(float(i) for i in currents):
            start = starts.get(current, previous)
            previous = fields[current] = self.solve(current, start)
        return fields


def solve_section(tagged_mesh, materials, density_per_ampere, current=1.0,
                  solver=factorized_solve):
    """Solve the damper section at one current (A); returns a FieldSolution.

    See MagnetostaticProblem for the parameters.
    """
    return MagnetostaticProblem(tagged_mesh, materials, density_per_ampere,
                                solver=solver).solve(current)
