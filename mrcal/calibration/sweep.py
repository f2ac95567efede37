"""The FEM sweep over film thickness: the field of every eccentric position at every current.

Each eccentric position e of the inner assembly gives two films at once, h = c - e on top and
c + e at the bottom (the paper's "(0.25-4.75) mm" case), so positions from 0 to c - h_min cover
the whole range. The sweep asks fem for the field at each current it needs; fem solves once and
scales when every material is linear, and solves each current otherwise. All positions share one
mesh topology (geometry.mesher), so the system pattern and ordering are computed once.
"""

import multiprocessing
import os
import queue
import time
from dataclasses import dataclass, replace

import numpy as np
from threadpoolctl import threadpool_limits

from fem import MagnetostaticProblem, TangentFactors
from fem.linear_solver import factorized_solve
from geometry import GeometryError
from geometry.errors import mm
from geometry.regions import BUILT_IN, FILM_NAME, film_thickness
from mrcal.calibration.inductance import position_inductance
from mrcal.io import interrupts
from mrcal.io.progress import bar, progress

REFERENCE_CURRENT = 1.0  # A; the one solve that linear materials scale to every current


@dataclass(frozen=True)
class FilmSweep:
    """Film thicknesses and currents of the calibration sweep (SI units).

    Parameters
    ----------
    film_min, film_max : float
        Thinnest and thickest film, m.
    positions : int
        Number of eccentric positions from concentric to the extreme one (>= 2).
    currents : tuple of float
        Coil currents, A.
    clearance : float
        Nominal film c, m.
    max_current : float
        Largest admissible coil current, A.
    low_currents : tuple of float
        Extra currents, A, solved as well (saturating materials: they locate the low-field
        range where the paper's law holds, and give the tabulated law its knee).
    """

    film_min: float
    film_max: float
    positions: int
    currents: tuple
    clearance: float
    max_current: float
    low_currents: tuple = ()

    def __post_init__(self):
        c = self.clearance
        if not 0.0 < self.film_min < c:
            raise GeometryError("film_min", f"{mm(self.film_min)} must lie between 0 and the "
                                f"clearance {mm(c)}")
        if not c < self.film_max < 2 * c:
            raise GeometryError("film_max", f"{mm(self.film_max)} must lie between the "
                                f"clearance {mm(c)} and 2c (the other film would close)")
        if not (isinstance(self.positions, int) and self.positions >= 2):
            raise GeometryError("positions", f"must be an integer >= 2, got {self.positions!r}")
        currents = np.asarray(self.currents, dtype=float)
        if currents.size == 0 or np.any(currents <= 0) or np.any(currents > self.max_current):
            raise GeometryError("currents", f"each current must lie in (0, {self.max_current:g}] "
                                f"A, got {list(self.currents)}")
        low = np.asarray(self.low_currents, dtype=float)
        if np.any(low <= 0) or np.any(low > self.max_current):
            raise GeometryError("low_currents", f"each current must lie in (0, "
                                f"{self.max_current:g}] A, got {list(self.low_currents)}")

    @property
    def solved_currents(self):
        """Every current solved, A, increasing: the currents and the low currents."""
        return tuple(sorted({float(i) for i in (*self.currents, *self.low_currents)}))

    def eccentricities(self):
        """Eccentric positions e, m, from 0 to the one reaching the farther end of the range."""
        e_max = max(self.clearance - self.film_min, self.film_max - self.clearance)
        return np.linspace(0.0, e_max, self.positions)

    def in_range(self, h):
        """True for film thicknesses (m) inside [film_min, film_max] (round-off tolerant)."""
        tol = 1e-9 * self.clearance
        return (h >= self.film_min - tol) & (h <= self.film_max + tol)


@dataclass
class PositionResult:
    """Fields of one eccentric position and its timings (s).

    ``fields`` maps each current (A) to its fem.FieldSolution; ``field(current)`` also solves a
    current that was not swept (e.g. a figure's). ``problem`` (the fem.MagnetostaticProblem) is
    None after a parallel sweep; ``source`` (materials, density_per_ampere, solver, formulation)
    rebuilds it.
    ``linear_per_ampere`` (saturating materials) is the film means per ampere, T/A, with every
    material at its initial permeability (see linear_reference). ``inductance`` is the coil's
    fem.CoilInductance at each solved current (mrcal.calibration.inductance).
    ``eccentricity`` is the sweep's parameter of the position, m (the clearance in a
    concentric sweep over it, mrcal.calibration.axisymmetric).
    """

    eccentricity: float
    mesh: object
    problem: object
    fields: dict
    film_means: dict
    time_mesh_s: float
    time_solve_s: float
    time_post_s: float
    source: tuple = ()
    linear_per_ampere: dict = None
    inductance: object = None

    def field(self, current):
        """The fem.FieldSolution at ``current`` (A)."""
        current = float(current)
        if current not in self.fields:
            if self.problem is None:
                materials, density, solver, formulation = self.source
                self.problem = MagnetostaticProblem(self.mesh, materials, density, formulation,
                                                    solver=solver)
            nearest = min(self.fields, key=lambda i: abs(i - current), default=None)
            starts = {current: self.fields[nearest]} if nearest is not None else None
            self.fields.update(self.problem.solve_currents([current], REFERENCE_CURRENT, starts))
        return self.fields[current]

    def means(self, current):
        """Film means at ``current`` (A): tag -> (mean |B|, mean outward normal B), T."""
        current = float(current)
        if current not in self.film_means:
            self.film_means[current] = self.field(current).film_means()
        return self.film_means[current]


def newton_starts(previous, eccentricity):
    """Starting fields at ``eccentricity`` (m) from the last one or two positions solved.

    All positions share one topology, so their dof vectors are comparable: A is extrapolated
    linearly in e from the last two (one Newton step fewer than starting from the last one).
    """
    if not previous:
        return None
    last = previous[-1]
    if len(previous) < 2:
        return last.fields
    before = previous[-2]
    w = (eccentricity - last.eccentricity) / (last.eccentricity - before.eccentricity)
    return {i: replace(f, a=f.a + w * (f.a - before.fields[i].a))
            for i, f in last.fields.items() if i in before.fields}


def solve_position(section, materials, spacing, eccentricity, currents, solver=factorized_solve,
                   previous=(), tangents=None):
    """Mesh and solve one eccentricity (m) at each current (A).

    ``section`` is a geometry.DamperSection or a geometry.drawing.Drawing: anything with
    ``mesh_at(eccentricity, spacing)``, ``density_per_ampere`` and ``shares_topology``.
    ``solver`` is a factory of fem.linear_solver (the benchmark swaps in scipy's spsolve).
    ``previous`` (PositionResults of the same section, nearest last) lend their system pattern
    and ordering (same topology) and, for saturating materials, Newton's starting points;
    ``tangents`` (fem.TangentFactors) their Newton factorisations as preconditioners.
    The section's ``formulation`` (default fem.Planar) and ``position_name`` (default
    "eccentricity") are used when it has them.
    """
    t0 = time.perf_counter()
    mesh = section.mesh_at(eccentricity, spacing)
    density = section.density_per_ampere
    formulation = getattr(section, "formulation", None)
    t1 = time.perf_counter()
    previous = previous if section.shares_topology else ()
    problem = MagnetostaticProblem(
        mesh, materials, density, formulation, solver=solver,
        system=previous[-1].problem.system if previous else None,
        position=f"{getattr(section, 'position_name', 'eccentricity')} {mm(eccentricity)}",
        tangents=tangents)
    fields = problem.solve_currents(currents, REFERENCE_CURRENT,
                                    starts=newton_starts(previous, eccentricity))
    t2 = time.perf_counter()
    means = {current: field.film_means() for current, field in fields.items()}
    linear = None if materials.is_linear else linear_film_means(
        mesh, materials, density, solver, problem.system, formulation)
    inductance = position_inductance(problem, fields)
    t3 = time.perf_counter()
    return PositionResult(eccentricity, mesh, problem, fields, means, t1 - t0, t2 - t1, t3 - t2,
                          (materials, density, solver, formulation), linear, inductance)


def linear_film_means(mesh, materials, density_per_ampere, solver=factorized_solve, system=None,
                      formulation=None):
    """``{film tag: mean |B| / I (T/A)}`` on ``mesh`` with every material at its initial
    permeability (``materials.linearised()``), from one linear solve at 1 A; ``system`` (of the
    same topology) lends its pattern and ordering."""
    problem = MagnetostaticProblem(mesh, materials.linearised(), density_per_ampere,
                                   formulation, solver=solver, system=system)
    field = problem.solve(REFERENCE_CURRENT)
    return {tag: b / REFERENCE_CURRENT for tag, (b, _) in field.film_means().items()}


def solve_chain(section, materials, spacing, eccentricities, currents, solver=factorized_solve,
                progress_desc=None, max_cg=10, on_position=None):
    """Solve consecutive positions, each reusing and warm-started from the ones before it (its
    pattern, ordering, Newton's starting points and the factorisations of its tangents, see
    fem.TangentFactors for ``max_cg``); ``on_position()`` is called after each."""
    results, tangents = [], TangentFactors(max_cg)
    steps = eccentricities if progress_desc is None else progress(
        eccentricities, total=len(eccentricities), desc=progress_desc)
    # one BLAS thread: SuperLU's supernodes are too small to gain from more, and the spare
    # threads spin against the other sweep process (2.3x the wall time of the nonlinear
    # calibrate on a loaded 2-core machine, benchmarks/bench_fem.py)
    with threadpool_limits(limits=1, user_api="blas"):
        for e in steps:
            results.append(solve_position(section, materials, spacing, e, currents, solver,
                                          results[-2:], tangents))
            if on_position is not None:
                on_position()
    tangents.clear()
    return results


_solved = None  # in a sweep's worker process: the queue that counts its solved positions


def _count_in(counter):
    """A sweep worker's start: Ctrl-C left to the parent, solved positions counted on its queue."""
    global _solved
    interrupts.in_worker()
    _solved = counter


def _chain_in_worker(args):
    """solve_chain in a worker process, each solved position counted on the parent's queue;
    the problems (large arrays) stay behind."""
    on_position = None if _solved is None else (lambda: _solved.put(1))
    return [replace(r, problem=None) for r in solve_chain(*args, on_position=on_position)]


def _collect(futures, solved, positions):
    """The chains' results, in order, with a bar that moves at every position solved."""
    shown = bar(positions, desc="FEM sweep", unit="positions", number_format="d")
    count = 0
    try:
        while count < positions:
            try:
                solved.get(timeout=0.2)
            except queue.Empty:
                if all(f.done() for f in futures):
                    break                   # a chain failed: its error is raised below
                continue
            count += 1
            shown.update(1)
    finally:
        shown.close()
    return [result for future in futures for result in future.result()]


def default_workers(materials):
    """Processes for a sweep: one for linear materials (one 0.2 s solve per position), two for
    saturating ones (a few Newton steps per current), if the machine has two cores."""
    return 1 if materials.is_linear else min(2, os.cpu_count() or 1)


def balanced_chains(eccentricities, workers):
    """Split the positions into ``workers`` contiguous chains of about equal cost.

    A position costs more the more eccentric it is, as more of the steel saturates: on the
    default sweep the 5 most eccentric positions took 1.4 times the Newton time of the 5 others
    (27.8 s against 19.7 s, serial), so each position is weighted 1 + e / e_max.
    """
    e = np.asarray(eccentricities, dtype=float)
    weight = 1.0 + e / e.max() if e.size and e.max() > 0 else np.ones(e.size)
    share = np.concatenate(([0.0], np.cumsum(weight) / weight.sum()))  # before each cut
    cuts = [int(np.argmin(np.abs(share - k / workers))) for k in range(1, workers)]
    return np.split(e, sorted(set(cuts)))


def run_sweep(section, materials, spacing, sweep, solver=factorized_solve, workers=None,
              max_cg=10):
    """Solve every eccentric position of ``sweep``; returns a list of PositionResult.

    ``workers`` > 1 splits the positions into that many contiguous chains solved in parallel
    processes (each chain's first position starts Newton from A = 0); default
    default_workers(materials). The results do not depend on it beyond Newton's tolerance.
    ``max_cg`` is the conjugate-gradient budget of a Newton step with a kept factorisation
    (fem.TangentFactors; 0: every step factorises, the benchmark's baseline).
    """
    eccentricities = sweep.eccentricities()
    workers = default_workers(materials) if workers is None else int(workers)
    if workers <= 1:
        return solve_chain(section, materials, spacing, eccentricities, sweep.solved_currents,
                           solver, "FEM sweep", max_cg)
    chains = [c for c in balanced_chains(eccentricities, workers) if c.size]
    context = multiprocessing.get_context("fork" if os.name == "posix" else "spawn")
    solved = context.Queue()
    # Ctrl-C stops the workers (they ignore it themselves: _count_in calls in_worker)
    with interrupts.process_pool(len(chains), context, initializer=_count_in,
                                 initargs=(solved,)) as pool:
        with interrupts.deferred():
            futures = [pool.submit(_chain_in_worker, (section, materials, spacing, chain,
                                                      sweep.solved_currents, solver, None,
                                                      max_cg))
                       for chain in chains]
        return _collect(futures, solved, len(eccentricities))


def induction_table(results, sweep, reference=None):
    """One row per film and current, as CSV columns with units.

    Mean |B| and the mean outward normal component over each whole film region, from the field
    at that current, and the largest |B| in the steel and in the fluid of that field.
    ``reference`` (from linear_reference) adds ``B_linear_reference_T``: the same film's mean
    |B| with every material at its initial permeability, scaled to the current.
    """
    rows = []
    for k, result in enumerate(results):
        currents = sweep.solved_currents
        peaks = peak_inductions(result, currents)
        regions = result.mesh.regions
        for tag, normal in regions.films().items():
            h = film_thickness(sweep.clearance, normal, result.eccentricity)
            if not sweep.in_range(h):
                continue
            for current in currents:
                b_abs, b_normal = result.means(current)[tag]
                row = (h, current, b_abs, b_normal, result.eccentricity, film_label(regions, tag),
                       peaks[current]["steel"], peaks[current]["mr_fluid"])
                if reference is not None:
                    row += (current * reference[k][tag],)
                rows.append(row)
    names = ("film_thickness_m", "current_A", "B_mean_abs_T", "B_mean_normal_T",
             "eccentricity_m", "film", "B_peak_steel_T", "B_peak_mr_fluid_T")
    if reference is not None:
        names += ("B_linear_reference_T",)
    return {name: np.array([row[k] for row in rows]) for k, name in enumerate(names)}


def film_label(regions, tag):
    """The "film" column: top / bottom for the built-in section, else the group's name (by
    equality: a table that came back from a sweep process is a copy)."""
    return FILM_NAME[tag] if regions == BUILT_IN else regions[tag].name


def peak_inductions(result, currents):
    """``{current: {material: largest |B| (T)}}`` of a position; linear fields scale exactly
    with the current, so one field serves them all (0.5 s less on the default sweep)."""
    materials = result.source[0] if result.source else None
    if materials is not None and materials.is_linear:
        first = result.field(currents[0]).peak_by_material()
        return {i: {k: v * i / currents[0] for k, v in first.items()} for i in currents}
    return {current: result.field(current).peak_by_material() for current in currents}


def linear_reference(results, materials, solver=factorized_solve):
    """Mean |B| per ampere of each film with every material at its initial permeability.

    One linear solve at 1 A per solved position, on the same mesh (``materials.linearised()``:
    the linear calibration that a saturating one must equal at low current); a sweep of
    saturating materials has solved it already beside each position (``linear_per_ampere``).
    Returns a list, one ``{film tag: mean |B| / I (T/A)}`` per position of ``results``.
    """
    means = []
    for result in results:
        if result.linear_per_ampere is None:
            result.linear_per_ampere = linear_film_means(result.mesh, materials,
                                                         result.source[1], solver,
                                                         formulation=result.source[3])
        means.append(result.linear_per_ampere)
    return means
