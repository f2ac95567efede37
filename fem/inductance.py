"""The coil's flux linkage and inductance from the field (docs/theory.md §11.3).

A coil of N turns in series on one current I fills its regions (cross-section S, the current
sign of each region) with the current density J = I J1, J1 = sign N / S. The flux linkage is
the mean over the winding of the flux through each turn,

    Psi(I) = int A J1 dS            (planar: per unit depth, Wb/m; every region of the cut),
    Psi(I) = int A J1 2 pi r dS     (axisymmetric: the whole coil, Wb),

integrated on the bases restricted to the coil regions (fem.mesh.restricted) with the
formulation's ``linkage`` functional. The apparent inductance is Psi / I; the differential one
dPsi/dI is exact for the discrete field: dA/dI solves K_t dA/dI = f1 with Newton's tangent K_t
at the field and the load f1 of J1, so dPsi/dI = f1 . K_t^-1 f1 (one more solve with the
tangent). With linear materials both equal 2 W / I^2, W the stored energy (a check, tested).
"""

from dataclasses import dataclass

import numpy as np

from fem.mesh import interpolate, restricted


@dataclass(frozen=True)
class CoilInductance:
    """The coil's flux linkage and inductances at each current, as plain arrays.

    Attributes
    ----------
    current_A : ndarray, shape (n,)
    flux_linkage_Wb : ndarray, shape (n,)
        Psi (Wb per metre of depth when ``per_unit_length``).
    apparent_H : ndarray, shape (n,)
        Psi / I (H per metre of depth when ``per_unit_length``).
    differential_H : ndarray, shape (n,)
        dPsi / dI (H per metre of depth when ``per_unit_length``).
    per_unit_length : bool
        True for a planar model (per metre of the cut's depth), False for an axisymmetric one.
    """

    current_A: np.ndarray
    flux_linkage_Wb: np.ndarray
    apparent_H: np.ndarray
    differential_H: np.ndarray
    per_unit_length: bool


def flux_linkage(problem, field):
    """Psi of the coil in ``field`` (a FieldSolution of ``problem``), Wb/m or Wb.

    The sum over the coil regions of the formulation's linkage functional on each region's
    restricted basis (the region's subdomain on the scikit-fem mesh).
    """
    total = 0.0
    for tag in problem.coils:
        cells = np.flatnonzero(problem.tags == tag)
        if cells.size == 0:
            continue
        basis = restricted(problem.basis, cells)
        density = problem.at_points(problem.unit_density[cells])  # element-fastest
        total += float(problem.formulation.linkage.assemble(
            basis, a=interpolate(basis, field.a), j=density))
    return total


# relative tolerance of the tangent solve behind dPsi/dI: f1 . x is stationary in the energy
# norm, so its error is about the square of the solve's, far below the 1e-9 checks of the tests
DIFFERENTIAL_RTOL = 1e-8


def differential_inductance(problem, field):
    """dPsi/dI at ``field``: f1 . K_t^-1 f1 with Newton's tangent there, H/m or H.

    With kept tangent factorisations (``problem.tangents``, a sweep), the last Newton step's
    factorisation at this current preconditions conjugate gradients on the exact tangent: a
    few iterations instead of one more factorisation per current.
    """
    system = problem.system
    f1 = system.restrict(problem.load(1.0))
    tangent = problem.tangent_matrix(field)
    if problem.tangents is None:
        return float(f1 @ problem.solver(tangent, system.ordered)(f1))
    x = problem.tangents.solve((system, float(field.current)), tangent, f1, DIFFERENTIAL_RTOL,
                               problem.solver, system.ordered)
    return float(f1 @ x)


def coil_inductance(problem, currents, fields=None):
    """Flux linkage, apparent and differential inductance of the coil at each current (A).

    ``fields`` (current -> FieldSolution, e.g. from ``problem.solve_currents``) are solved
    when not given. Linear materials: one tangent serves every current (dPsi/dI = Psi/I).
    """
    currents = np.array(sorted(float(i) for i in currents))
    fields = fields or problem.solve_currents(currents)
    psi = np.array([flux_linkage(problem, fields[i]) for i in currents])
    if problem.is_linear:
        differential = np.full(currents.size,
                               differential_inductance(problem, fields[currents[0]]))
    else:
        differential = np.array([differential_inductance(problem, fields[i]) for i in currents])
    return CoilInductance(currents, psi, psi / currents, differential,
                          problem.formulation.per_unit_length)
