"""Newton's method for saturating materials: -div(nu(|curl A|^2) grad A) = J (docs/theory.md §1).

The solution minimises the magnetic energy functional
    Pi(A) = int W(|B|^2) dx - int J A dx,   W(b2) = 1/2 int_0^b2 nu(s) ds,
which is convex when every B-H curve rises. Its gradient is the residual
R(A) v = int nu grad A . grad v - J v, and its Hessian the tangent
K_t(A) u v = int nu grad u . grad v + 2 dnu/d(B^2) (B . curl u)(B . curl v), both assembled at
the quadrature points (a P0 reluctivity would smear the saturated corners) as the scikit-fem
forms of fem.forms with nu and d nu / d(B^2) as fields. Each step solves K_t dA = -R with the
kept pattern and ordering (fem.system) and is damped by a backtracking
(Armijo) line search on Pi, so Newton converges from A = 0 even when the first, unsaturated
step overshoots into deep saturation. Near the solution the full step is taken and the residual
falls quadratically.

A sweep solves many nearby problems: the same current at the next eccentricity, on the same
pattern and ordering. Its tangents differ little, so :class:`TangentFactors` keeps the last
factorisation per current and solves each later step by conjugate gradients
(``scipy.sparse.linalg.cg``) preconditioned with it (a ``LinearOperator``): a few pairs of
triangular solves instead of a factorisation, which is 70 % of a Newton step.
The step is solved to the forcing tolerance min(0.01, relative residual), which keeps Newton's
convergence quadratic (an inexact Newton method, docs/theory.md §9.2).
"""

from dataclasses import dataclass

import numpy as np

from scipy.sparse.linalg import LinearOperator, cg

from fem.materials import energy_density
from fem.mesh import interpolate

FORCING_MAX = 1e-2  # largest relative tolerance of an inexact (CG) Newton step


@dataclass(frozen=True)
class NewtonSettings:
    """Stopping rule and damping of Newton's method.

    Parameters
    ----------
    residual_tol : float
        Converged when ||R|| <= residual_tol ||J load|| (both over the unknowns) ...
    update_tol : float
        ... and the last step ||dA|| <= update_tol ||A||. On the damper the film induction's
        error is about 1e-3 times the relative residual (measured against a solve to the
        round-off floor, ~1e-11), so the defaults converge it far below 1e-8
        (tests/test_fem_nonlinear.py checks it); the update bound guards against a small
        residual reached with large steps.
    max_iterations : int
        Newton steps before giving up.
    max_halvings : int
        Line-search halvings of one step before giving up.
    armijo : float
        Sufficient-decrease constant of the line search.
    """

    residual_tol: float = 1e-7
    update_tol: float = 1e-4
    max_iterations: int = 60
    max_halvings: int = 40
    armijo: float = 1e-4


class NewtonConvergenceError(RuntimeError):
    """Newton's method did not converge; names the current, the position and the last residual.

    Attributes
    ----------
    current : float
        Coil current, A.
    position : str or None
        Where (e.g. the eccentricity), as given to the problem.
    residual : float
        Last relative residual.
    iterations : int
    residuals : tuple of float
        Relative residual history.
    """

    def __init__(self, current, position, residuals, reason):
        self._args = (current, position, tuple(residuals), reason)
        self.current, self.position = current, position
        self.residuals, self.residual, self.iterations = tuple(residuals), residuals[-1], \
            len(residuals) - 1
        where = f" at {position}" if position else ""
        super().__init__(f"Newton's method did not converge at {current:g} A{where}: {reason}; "
                         f"last relative residual {self.residual:.3e} after {self.iterations} "
                         "iterations")

    def __reduce__(self):  # crosses process boundaries (the parallel sweep) intact
        return type(self), self._args


class TangentFactors:
    """Factorisations of earlier Newton tangents, kept to precondition later ones.

    Parameters
    ----------
    max_cg : int
        Conjugate-gradient iterations tried with a kept factorisation before the tangent is
        factorised afresh (one iteration costs about a tenth of a factorisation on the default
        mesh, benchmarks/bench_fem.py); 0 factorises every tangent (exact Newton steps).

    Attributes
    ----------
    factorisations, cg_iterations : int
        Counts so far.
    """

    def __init__(self, max_cg=10):
        self.max_cg = max_cg
        self._solves = {}
        self.factorisations = 0
        self.cg_iterations = 0

    def solve(self, key, tangent, rhs, rtol, factory, ordered):
        """Solve tangent x = rhs to ``rtol`` with the factorisation kept under ``key`` (the
        system and the current), or exactly with a fresh one, which is then kept."""
        kept = self._solves.get(key)
        if kept is not None and self.max_cg > 0:
            iterations = [0]

            def count(_):
                iterations[0] += 1

            # scipy's cg tests the residual before each iteration, so max_cg + 1 lets the
            # max_cg-th update be tested (the budget is max_cg updates)
            x, info = cg(tangent, rhs, rtol=rtol, atol=0.0, maxiter=self.max_cg + 1,
                         M=LinearOperator(tangent.shape, matvec=kept, dtype=float),
                         callback=count)
            self.cg_iterations += iterations[0]
            if info == 0:
                return x
        self._solves[key] = solve = factory(tangent, ordered)
        self.factorisations += 1
        return solve(rhs)

    def clear(self):
        """Drop the kept factorisations (tens of MB each on the default mesh)."""
        self._solves.clear()


class _State:
    """Potential on the unknowns with its field (a DiscreteField) at the quadrature points."""

    def __init__(self, problem, x, load):
        self.x = x
        self.a = problem.system.expand(x)
        self.field = interpolate(problem.basis, self.a)
        self.b2 = problem.formulation.b_squared(self.field, problem.points)
        w = energy_density(problem.materials, self.b2)
        self.energy = float(problem.formulation.energy.assemble(problem.basis, energy=w)
                            - load @ x)


def _residual(problem, state, load):
    nu, dnu = problem.reluctivity(state.b2)
    internal = problem.formulation.internal.assemble(problem.basis, nu=nu, a=state.field)
    return problem.system.restrict(internal) - load, nu, dnu


def _line_search(problem, state, step, residual, load, settings):
    """Largest t = 2^-k with sufficient decrease of the energy; None if none is found."""
    slope = float(residual @ step)  # dPi/dt at t = 0 (< 0 for a descent direction)
    if slope >= 0:
        return None
    roundoff = 1e-13 * max(abs(state.energy), 1e-300)
    t = 1.0
    for _ in range(settings.max_halvings + 1):
        trial = _State(problem, state.x + t * step, load)
        if -t * slope <= roundoff or (trial.energy <= state.energy
                                      + settings.armijo * t * slope):
            return trial
        t *= 0.5
    return None


def solve_nonlinear(problem, current, start=None, settings=None, tangents=None):
    """Newton's method on the energy functional at ``current`` (A).

    Parameters
    ----------
    problem : fem.magnetostatic.MagnetostaticProblem
    current : float
        Coil current, A.
    start : fem.FieldSolution, optional
        First iterate: a solution at a lower current (continuation; taken as it is, since in
        saturation A grows more slowly than the current, which makes scaling it overshoot) or
        of a neighbouring geometry of the same topology; default A = 0.
    settings : NewtonSettings, optional
        Default problem.newton.
    tangents : TangentFactors, optional
        Kept factorisations to precondition the steps (default ``problem.tangents``); None
        factorises every tangent (exact Newton steps).

    Returns
    -------
    fem.FieldSolution
        With ``iterations`` and the relative residual history ``residuals``.

    Raises
    ------
    NewtonConvergenceError
    """
    settings = settings or problem.newton
    tangents = tangents or getattr(problem, "tangents", None)
    system = problem.system
    load = system.restrict(problem.load(current))
    scale = np.linalg.norm(load)
    if scale == 0.0:  # no current: A = 0 solves it exactly
        return problem.field(np.zeros(problem.n_dofs), current)
    x0 = system.restrict(start.a) if start is not None else np.zeros(system.size)
    state = _State(problem, x0, load)
    history, update = [], np.inf
    for _ in range(settings.max_iterations + 1):
        residual, nu, dnu = _residual(problem, state, load)
        history.append(float(np.linalg.norm(residual) / scale))
        if history[-1] <= settings.residual_tol and update <= settings.update_tol:
            return problem.field(state.a, current, len(history) - 1, history)
        if len(history) > settings.max_iterations:
            break
        tangent = system.matrix(problem.tangent_matrices(nu, dnu, state.field))
        if tangents is None:
            step = problem.solver(tangent, system.ordered)(-residual)
        else:
            step = tangents.solve((system, current), tangent, -residual,
                                  min(FORCING_MAX, history[-1]), problem.solver, system.ordered)
        trial = _line_search(problem, state, step, residual, load, settings)
        if trial is None:
            raise NewtonConvergenceError(current, problem.position, history,
                                         "the line search found no decrease of the energy")
        update = np.linalg.norm(trial.x - state.x) / max(np.linalg.norm(trial.x), 1e-300)
        state = trial
    raise NewtonConvergenceError(current, problem.position, history,
                                 f"no convergence in {settings.max_iterations} iterations")
