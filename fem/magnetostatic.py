"""Magnetostatics of one geometry at one current: -div(nu grad A) = J, A = 0 on the far boundary.

P2 Lagrange elements on scikit-fem (docs/theory.md §1, §1.5): the mesh, basis and named regions
of fem.mesh, the weak forms of a formulation object (fem.formulation.Planar; fem.forms) with the
reluctivity evaluated at the quadrature points from each region's material object
(fem.materials) and passed to the forms as fields, and the interior system of fem.system.
``MagnetostaticProblem`` solves at any current and returns a ``FieldSolution`` of plain arrays;
scikit-fem objects stay inside this package. When every material is linear, ``solve_currents``
solves once and scales (exact); otherwise each current is solved by Newton's method
(fem.newton).

Where the set-up time goes (fresh mesh of 800k unknowns, one linear matrix and load, CPU time
of a repeated pass on the 2-core machine loaded by other work, benchmarks/peers_ngsolve.py
--stages; about 1.25 s in all, against 0.95 s for NGSolve's whole assembly of the same system):
the first COO -> CSC summation 0.39 s (fem.system: scipy's counting sort, its sort of each
column, the Dirichlet row dropped), ``BilinearForm.elemental`` 0.3 s on two threads (0.175 s of
it the arithmetic of the 36 entries, fem.forms; the rest scikit-fem's COO rows, columns and data
copies and the first call's default fields x and h), scikit-fem's facets and ``Dofs`` 0.26 s
(its ``np.unique(axis=1)``; a kept system lends its ``Dofs`` to later meshes of the topology,
which then build no facets), the ``Basis`` 0.15 s (its einsums, with the inverse Jacobian kept,
fem.mesh, and the one layout copy), the nested-dissection ordering and the system 0.11 s, the
load, regions and reluctivity the rest. Page faults of fresh memory added another 0.7-1.0 s of
kernel time to every repetition until fem.memory kept freed memory for reuse.
"""

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
from skfem import DiscreteField

from fem.formulation import Planar
from fem.induction import element_mean_induction, film_means, peak_induction
from fem.linear_solver import factorized_solve
from fem.materials import (current_density, energy_density, material_groups, region_materials,
                           reluctivity)
from fem.memory import keep_freed_memory
from fem.mesh import (FAR, basis_of, far_facets, interpolate, named, p2_basis, p2_dof_count,
                      p2_dofs, p2_numbering, restricted, topology)
from fem.newton import NewtonSettings, solve_nonlinear
from fem.system import InteriorSystem
from geometry.regions import BUILT_IN, RegionTable

p2_space = p2_dofs  # the name fem.export knows
__all__ = ["FieldSolution", "MagnetostaticProblem", "p2_basis", "p2_dof_count", "p2_space",
           "scaled_field", "solve_section"]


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
        Dof numbering, far boundary and summation pattern of another mesh of the same topology
        (a sweep), reused when it fits.
    signs : mapping of int to float, optional
        Current direction per coil tag; default the coils of the mesh's region table.
    newton : fem.newton.NewtonSettings, optional
        Stopping rule of Newton's method (saturating materials only).
    position : str, optional
        Where this geometry sits in a sweep (e.g. "eccentricity 2.25 mm"), for error messages.
    tangents : fem.newton.TangentFactors, optional
        Factorisations kept across the Newton steps of this and neighbouring problems of the
        same system (a sweep); default: every Newton step factorises its tangent.

    Attributes
    ----------
    basis : skfem.CellBasis
        The P2 basis (fem.mesh): regions are the subdomains of ``basis.mesh`` by name.
    unit_density : ndarray, shape (n_elements,)
        Coil current density per ampere of coil current, 1/m^2 (sign N / S in a coil).
    coils : tuple of int
        The coil tags.
    """

    def __init__(self, tagged_mesh, materials, density_per_ampere, formulation=None,
                 solver=factorized_solve, system=None, signs=None, newton=None, position=None,
                 tangents=None):
        keep_freed_memory()  # the assembly's large temporaries reuse mapped pages (fem.memory)
        self.tangents = tangents
        self.formulation = formulation or Planar()
        self.newton = newton or NewtonSettings()
        self.position = position
        self.basis, self.system = self._discretise(tagged_mesh, system)
        self.tags = tagged_mesh.tags
        self.regions = tagged_mesh.regions
        self.materials = material_groups(
            self.tags, region_materials(materials, self.regions.materials()))
        self.is_linear = all(m.is_linear for m, _ in self.materials)
        self.solver = solver
        self.measure = self.formulation.measure(self.basis)
        signs = self.regions.coil_signs() if signs is None else signs
        turns = {t: r.turns for t, r in self.regions.regions.items()
                 if r.is_coil and r.turns is not None}
        self.unit_density = current_density(self.tags, density_per_ampere, 1.0, signs, turns,
                                            self.basis.dx.sum(axis=1))
        self.coils = tuple(signs)
        self._unit_load = self.formulation.source.assemble(
            self.basis, j=self.at_points(self.unit_density))
        self._linear_stiffness = None
        if self.is_linear:
            self._linear_stiffness = self.element_matrices(self.formulation.stiffness,
                                                           self.basis, nu=self.reluctivity()[0])
        self._tangent_parts = None

    def _discretise(self, tagged_mesh, system):
        """The basis of the mesh and its interior system (``system``'s when it fits: then its
        dof numbering and far facets serve, and no facet of this mesh is built)."""
        kind, order = self.formulation.name, self.formulation.quadrature_order
        mesh = topology(tagged_mesh)
        if system is not None and system.formulation == kind and system.fits(mesh.t):
            return basis_of(named(mesh, tagged_mesh, system.far), system.dofs, order), system
        dofs = p2_numbering(mesh)
        basis = basis_of(named(mesh, tagged_mesh, far_facets(mesh, tagged_mesh.far_boundary)),
                         dofs, order)
        dirichlet = basis.get_dofs(FAR).flatten()
        axis = self.formulation.axis_facets(mesh)
        if axis is not None:
            dirichlet = np.union1d(dirichlet, basis.get_dofs(axis).flatten())
        return basis, InteriorSystem(basis, dirichlet, kind)

    @property
    def n_dofs(self):
        return self.basis.N

    @cached_property
    def points(self):
        """Quadrature points, m, shape (2, n_elements, n_points)."""
        return np.asarray(self.basis.global_coordinates())

    def at_points(self, per_element):
        """A P0 field (n_elements,) at the quadrature points, shape (n_elements, n_points),
        stored element-fastest as the basis (fem.mesh.element_fastest): a broadcast view would
        leave scikit-fem's sums over the points on the slow layout."""
        per_element = np.asarray(per_element)
        return np.asfortranarray(np.broadcast_to(per_element[:, None],
                                                 (per_element.size, self.basis.dx.shape[1])))

    def reluctivity(self, b2=None):
        """nu (m/H) and d nu / d(|B|^2) (m/(H T^2)) at the quadrature points at |B|^2 ``b2``
        (T^2, default 0)."""
        return reluctivity(self.materials, np.zeros_like(self.basis.dx) if b2 is None else b2)

    @staticmethod
    def element_matrices(form, basis, **fields):
        """Element matrices of a BilinearForm on ``basis``, shape (n_local, n_local, n_elements),
        entry [j, i, e] row i and column j of element e (scikit-fem's COO data)."""
        data = form.elemental(basis, **fields).data
        n = basis.Nbfun
        return data.reshape(n, n, -1)

    def load(self, current):
        """Load vector int J v at ``current`` (A), A."""
        return self._unit_load * current

    def tangent_matrices(self, nu, dnu, a):
        """Element matrices of Newton's tangent (the formulation's tangent form) at the
        reluctivity ``nu``, its derivative ``dnu`` and the potential ``a`` (DiscreteField) at
        the quadrature points.

        Only the saturating elements' matrices change from one Newton step to the next; the
        linear ones' (air, aluminium, copper: half the elements) are kept from the first call,
        and the saturating ones are assembled on a basis restricted to them.
        """
        if self._tangent_parts is None:
            saturating = np.sort(np.concatenate(
                [cells for material, cells in self.materials if not material.is_linear]))
            kept = self.element_matrices(self.formulation.stiffness, self.basis, nu=nu)
            self._tangent_parts = (saturating, restricted(self.basis, saturating), kept)
        saturating, basis, kept = self._tangent_parts
        local = DiscreteField(np.asarray(a)[saturating], a.grad[:, saturating])
        fields = self.formulation.tangent_fields(nu[saturating], dnu[saturating], local,
                                                 self.points[:, saturating])
        fields = {k: np.asfortranarray(v) for k, v in fields.items()}  # the basis' layout
        entries = kept.copy()
        entries[:, :, saturating] = self.element_matrices(self.formulation.tangent, basis,
                                                          **fields)
        return entries

    def tangent_matrix(self, field):
        """Interior matrix of Newton's tangent at ``field`` (the stiffness when linear), 1/H:
        the derivative of the interior residual with respect to A."""
        if self.is_linear:
            return self.system.matrix(self._linear_stiffness)
        a = interpolate(self.basis, field.a)
        nu, dnu = self.reluctivity(self.formulation.b_squared(a, self.points))
        return self.system.matrix(self.tangent_matrices(nu, dnu, a))

    def energy(self, field):
        """Magnetic energy of ``field``: int W(|B|^2), J/m (planar) or J (axisymmetric)."""
        a = interpolate(self.basis, field.a)
        w = energy_density(self.materials, self.formulation.b_squared(a, self.points))
        return float(self.formulation.energy.assemble(self.basis, energy=w))

    def field(self, a, current, iterations=0, residuals=()):
        """FieldSolution of the potential ``a`` (Wb/m) at ``current`` (A)."""
        bx, by = self.formulation.flux_density(interpolate(self.basis, a), self.points)
        return FieldSolution(float(current), a, a[:self.basis.mesh.nvertices], bx, by,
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
