"""mrcal's magnetostatic FEM side by side with NGSolve on mrcal's own mesh (run by hand).

    python benchmarks/peers_ngsolve.py                       # about 200k and 800k unknowns
    python benchmarks/peers_ngsolve.py --unknowns 2e5        # one size
    python benchmarks/peers_ngsolve.py --hand-path 828e9d4   # and the former hand-written path
    python benchmarks/peers_ngsolve.py --stages              # where mrcal's set-up time goes

``--hand-path REV`` adds a third code in the same run: mrcal's hand-written P2 assembly of
commit REV (before the FEM came back onto scikit-fem, issue 19), taken out of git with
``git archive`` into a temporary folder and driven in a subprocess on the same mesh.

NGSolve is an optional benchmark extra (``pip install mrcal-sfd[bench]``); the package never
imports it. Both codes solve the same discrete problem: the default section at the extreme
eccentricity, mrcal's triangles exported to a netgen mesh (one domain per region of
geometry.regions), P2 Lagrange elements, the reluctivity and the coil current density of each
region (with the sign pattern of geometry.regions.COIL_CURRENT_SIGN), A_z = 0 on the outer
boundary. NGSolve runs on 1 thread (``--ngsolve-threads N`` opens its TaskManager: N threads
without it do nothing) with its sparse Cholesky factorisation; mrcal with its default solver
(fem.linear_solver), its element matrices on fem.forms.ASSEMBLY_THREADS threads, its BLAS on 1.
The hand path runs in a subprocess with its own packages but this file's timing functions.
All three run with glibc keeping freed memory (fem.memory, which mrcal sets when it builds a
problem): NGSolve from its first assembly on, the hand path through glibc's environment
variables.

For each size it prints, measured in one run, like with like:
  * assembly: each code from its raw triangles to the interior matrix and load. mrcal from the
    tagged mesh: the MeshTri and its facets and Dofs, the basis, the sparsity and ordering,
    element matrices, summation, load; NGSolve from the exported netgen mesh (the export is not
    counted, and is redone before each timing so that no topology built by an earlier wrap is
    reused): ``ngsolve.Mesh`` (its edges), the H1 space, BilinearForm / LinearForm assembly. mrcal's
    nested-dissection ordering is inside its assembly (its time is printed), NGSolve's
    minimum-degree ordering inside its factorisation; and the CPU time of the same
    assemblies (all threads), a check of the wall ratio when other work loads the machine;
  * solve: factorisation and solve, each; B at the quadrature points is computed after, untimed,
    for both (mrcal's FieldSolution, NGSolve's film means);
  * assembly + solve, and the ratios mrcal / NGSolve (targets of issue 19: assembly <= 1.5x,
    assembly + solve <= 1.2x, at 200k and 800k unknowns). The targets are read on the wall
    times against NGSolve as it runs by default, sequentially (without a TaskManager it uses
    1 thread whatever SetNumThreads says), on the same 2-core machine as mrcal, whose element
    matrices use both cores; ``--ngsolve-threads 2`` gives NGSolve both cores too;
  * the film means of |B| of both, and their largest relative difference: both integrate with
    the same 3-point rule on the same P2 space, so they differ by round-off of the two solvers
    (at most about 1e-8 expected: the steel/air reluctivity contrast of 2000 conditions both).
"""

import argparse
import contextlib
import json
import os
import pathlib
import resource
import subprocess
import sys
import tarfile
import tempfile
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from bench_fem import best_of  # noqa: E402  -- the one timing helper of the benchmarks
from fem import MagnetostaticProblem, Materials, current_density  # noqa: E402
from fem.magnetostatic import p2_basis  # noqa: E402
from fem.materials import MU0  # noqa: E402
from fem.ordering import nested_dissection  # noqa: E402
from geometry import MeshSpacing, mesh_section, section_example  # noqa: E402
from geometry.regions import FILM_NAME, FILM_OUTWARD, MATERIAL, NAMES  # noqa: E402

EXTREME = 2.25e-3  # m: the (0.25-4.75) mm position
OUTER = "outer"  # netgen name of the far boundary (A_z = 0)

# skfem's 3-point rule on the reference triangle (intorder=2, fem.magnetostatic.p2_basis):
# barycentric points (2/3, 1/6, 1/6) and permutations, weights 1/6 (reference area 1/2).
RULE_POINTS = ((1 / 6, 2 / 3), (1 / 6, 1 / 6), (2 / 3, 1 / 6))
RULE_WEIGHTS = (1 / 6, 1 / 6, 1 / 6)


def region_name(tag):
    """netgen-safe name of a region (geometry.regions.NAMES without spaces or brackets)."""
    return NAMES[tag].replace(" ", "_").replace("(", "").replace(")", "")


def boundary_edges(triangles):
    """Edges of a triangulation that belong to one triangle only, shape (n_edges, 2)."""
    tri = triangles.T
    edges = np.sort(np.vstack((tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]])), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    return unique[count == 1]


def netgen_mesh(tagged_mesh):
    """The same triangles as a netgen mesh (no topology yet), and the mrcal element of each
    netgen element: the counterpart of geometry.TaggedMesh.

    One netgen domain per region tag (named as geometry.regions.NAMES), added tag by tag, so
    netgen element k is mrcal element ``order[k]``; the boundary segments are the domain
    ``OUTER``. ``ngsolve.Mesh`` of it builds the edges (as scikit-fem's MeshTri and Dofs do
    ours), inside the timed assembly.
    """
    import netgen.meshing as nm

    mesh = nm.Mesh(dim=2)
    mesh.AddPoints(np.ascontiguousarray(tagged_mesh.points.T))
    tri = tagged_mesh.triangles.T
    order = []
    for tag in np.unique(tagged_mesh.tags):
        cells = np.flatnonzero(tagged_mesh.tags == tag)
        index = mesh.AddRegion(region_name(tag), dim=2)
        mesh.AddElements(dim=2, index=index, data=np.ascontiguousarray(tri[cells], np.int32),
                         base=0)
        order.append(cells)
    index = mesh.AddRegion(OUTER, dim=1)
    mesh.AddElements(dim=1, index=index,
                     data=np.ascontiguousarray(boundary_edges(tagged_mesh.triangles), np.int32),
                     base=0)
    return mesh, np.concatenate(order)


def region_coefficients(ng_mesh, tagged_mesh, materials, density_per_ampere):
    """Piecewise-constant reluctivity (m/H) and current density at 1 A (A/m^2) per domain."""
    import ngsolve

    by_name = {region_name(t): t for t in np.unique(tagged_mesh.tags)}
    tags = [by_name[name] for name in ng_mesh.GetMaterials()]
    nu = [1.0 / (MU0 * materials.relative_permeability(MATERIAL[t])) for t in tags]
    j = current_density(np.array(tags), density_per_ampere)
    return (ngsolve.CoefficientFunction(nu),
            ngsolve.CoefficientFunction([float(v) for v in j]))


def ngsolve_assembly(netgen, nu, j):
    """NGSolve's mesh topology, P2 space, stiffness and load of a netgen mesh:
    (space, stiffness, load)."""
    import ngsolve
    from ngsolve import dx, grad

    space = ngsolve.H1(ngsolve.Mesh(netgen), order=2, dirichlet=OUTER)
    u, v = space.TnT()
    stiffness = ngsolve.BilinearForm(space, symmetric=True)
    stiffness += nu * grad(u) * grad(v) * dx
    stiffness.Assemble()
    load = ngsolve.LinearForm(space)
    load += j * v * dx
    load.Assemble()
    return space, stiffness, load


def ngsolve_solve(tagged_mesh, nu, j, repeat, cpu=None):
    """NGSolve's assembly (best of ``repeat``, each from a fresh export) and sparse-Cholesky
    solve (its own fill-reducing ordering inside the factorisation); the CPU time of each
    assembly is appended to the list ``cpu`` if given (``with_cpu``).

    Returns (A as a GridFunction, assembly s, factorisation s, solve s).
    """
    import ngsolve

    times = []
    for _ in range(repeat):  # a fresh netgen mesh each time: no topology of an earlier wrap
        space = stiffness = load = None  # the previous repetition freed, as in best_of
        netgen = netgen_mesh(tagged_mesh)[0]
        start = time.perf_counter()
        space, stiffness, load = with_cpu(lambda: ngsolve_assembly(netgen, nu, j), cpu)()
        times.append(time.perf_counter() - start)
    t_assembly = min(times)
    start = time.perf_counter()
    inverse = stiffness.mat.Inverse(space.FreeDofs(), inverse="sparsecholesky")
    factored = time.perf_counter()
    a = ngsolve.GridFunction(space)
    a.vec.data = inverse * load.vec
    solved = time.perf_counter()
    return a, t_assembly, factored - start, solved - factored


def ngsolve_film_means(a, ng_mesh, order, tagged_mesh):
    """Film mean |B| (T) of NGSolve's field with mrcal's 3-point rule, tag -> value."""
    import ngsolve

    rule = ngsolve.IntegrationRule(list(RULE_POINTS), list(RULE_WEIGHTS))
    points = ng_mesh.MapToAllElements(rule, ngsolve.VOL)
    b_abs = np.asarray(ngsolve.Norm(ngsolve.grad(a))(points)).reshape(-1, len(RULE_WEIGHTS))
    p = tagged_mesh.points[:, tagged_mesh.triangles[:, order]]  # (2, 3, n_elements)
    area = 0.5 * np.abs((p[0, 1] - p[0, 0]) * (p[1, 2] - p[1, 0])
                        - (p[0, 2] - p[0, 0]) * (p[1, 1] - p[1, 0]))
    tags = tagged_mesh.tags[order]
    return {tag: float(np.sum(b_abs[tags == tag].mean(axis=1) * area[tags == tag])
                       / np.sum(area[tags == tag])) for tag in FILM_OUTWARD}


def mrcal_assembly(tagged_mesh, materials, density_per_ampere):
    """mrcal's set-up from the tagged mesh: (problem, interior matrix, interior load at 1 A)."""
    problem = MagnetostaticProblem(tagged_mesh, materials, density_per_ampere)
    system = problem.system
    return problem, system.matrix(problem._linear_stiffness), system.restrict(problem.load(1.0))


def mrcal_solve(tagged_mesh, materials, density_per_ampere, repeat, cpu=None):
    """mrcal's assembly (best of ``repeat``) and solve: (field, assembly s, factor s, solve s);
    the CPU time of each assembly is appended to the list ``cpu`` if given.

    As NGSolve's, the solve is the factorisation and the substitutions; B at the quadrature
    points (FieldSolution) is computed after, untimed.
    """
    t_assembly, (problem, matrix, load) = best_of(repeat, with_cpu(lambda: mrcal_assembly(
        tagged_mesh, materials, density_per_ampere), cpu))
    start = time.perf_counter()
    solve = problem.solver(matrix, problem.system.ordered)
    factored = time.perf_counter()
    a = solve(load)
    solved = time.perf_counter()
    return problem.field(problem.system.expand(a), 1.0), t_assembly, factored - start, \
        solved - factored


def assembly_stages(tagged_mesh, materials, density_per_ampere):
    """Wall, CPU and kernel time of each stage of mrcal's set-up from the tagged mesh, s (one
    pass, in order): the pieces MagnetostaticProblem and its InteriorSystem run, then two more
    matrices (the summation map, and a matrix through the kept map). CPU time counts all
    threads; kernel time (``sys``) is mostly page faults of fresh memory (fem.memory)."""
    from fem.formulation import Planar
    from fem.materials import material_groups, region_materials, reluctivity
    from fem.memory import keep_freed_memory
    from fem.mesh import FAR, basis_of, far_facets, named, p2_numbering, topology
    from fem.system import InteriorSystem

    keep_freed_memory()  # as MagnetostaticProblem does
    forms, times, clock = Planar(), {}, [process_clock()]

    def done(stage):
        clock.append(process_clock())
        times[stage] = tuple(b - a for a, b in zip(clock[-2], clock[-1]))

    mesh = topology(tagged_mesh)
    done("MeshTri")
    dofs = p2_numbering(mesh)
    done("facets and Dofs")
    mesh = named(mesh, tagged_mesh, far_facets(mesh, tagged_mesh.far_boundary))
    done("regions, far facets")
    basis = basis_of(mesh, dofs, forms.quadrature_order)
    done("Basis")
    system = InteriorSystem(basis, basis.get_dofs(FAR).flatten())
    done("ordering and system")
    groups = material_groups(tagged_mesh.tags,
                             region_materials(materials, tagged_mesh.regions.materials()))
    nu = reluctivity(groups, np.zeros_like(basis.dx))[0]
    done("reluctivity")
    elemental = forms.stiffness.elemental(basis, nu=nu).data.reshape(6, 6, -1)
    done("BilinearForm.elemental")
    j = current_density(tagged_mesh.tags, density_per_ampere)
    forms.source.assemble(basis, j=np.asfortranarray(np.broadcast_to(j[:, None],
                                                                       basis.dx.shape)))
    done("load")
    system.matrix(elemental)
    done("first matrix (scipy)")
    system.matrix(elemental)
    done("second matrix (+ the map, once)")
    system.matrix(elemental)
    done("later matrix (kept map)")
    return times


def with_cpu(function, cpu):
    """``function`` that appends its CPU time (all threads, s) to the list ``cpu`` at each
    call (``cpu`` None: nothing is recorded)."""
    def timed():
        start = process_clock()[1]
        result = function()
        if cpu is not None:
            cpu.append(process_clock()[1] - start)
        return result
    return timed


def process_clock():
    """(wall, CPU of all threads, kernel) times of this process so far, s."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return (time.perf_counter(), usage.ru_utime + usage.ru_stime, usage.ru_stime)


def print_stages(unknowns, materials, repeat):
    """Best-of-``repeat`` stage times of mrcal's set-up and their shares of one linear matrix
    (wall; CPU and kernel time of the same pass)."""
    section = section_example(EXTREME)
    mesh = mesh_section(section, MeshSpacing(resolution=resolution_for(unknowns, section)))
    runs = [assembly_stages(mesh, materials, section.current_density_per_ampere)
            for _ in range(repeat)]
    best = {stage: min(runs, key=lambda run: run[stage][0])[stage] for stage in runs[0]}
    repeated = {"second matrix (+ the map, once)", "later matrix (kept map)"}
    single = [sum(t[k] for stage, t in best.items() if stage not in repeated) for k in range(3)]
    print(f"mrcal set-up by stage at about {unknowns:.0f} unknowns (best of {repeat}; load "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores): wall, CPU (all threads), "
          f"kernel")
    for stage, (wall, cpu, kernel) in best.items():
        share = "" if stage in repeated else f"{100 * wall / single[0]:4.0f} %"
        print(f"   {stage:34s} {wall:7.3f} s {share:6s} cpu {cpu:6.3f} s  sys {kernel:6.3f} s")
    print(f"   {'one linear matrix and load':34s} {single[0]:7.3f} s        cpu {single[1]:6.3f}"
          f" s  sys {single[2]:6.3f} s")


def ordering_time(tagged_mesh, repeat):
    """Time of mrcal's nested-dissection ordering of the interior dofs alone (best of), s."""
    basis = p2_basis(tagged_mesh)
    interior = np.setdiff1d(np.arange(basis.N), basis.get_dofs().flatten())
    return best_of(repeat, lambda: nested_dissection(basis.doflocs, interior))[0]


def resolution_for(unknowns, section):
    """Mesh resolution whose P2 system has about ``unknowns`` unknowns (meshing is cheap)."""
    resolution = 1.0
    for _ in range(4):
        mesh = mesh_section(section, MeshSpacing(resolution=resolution))
        n = mesh.n_nodes + mesh.n_elements * 3 // 2  # P2 dofs ~ vertices + edges
        resolution *= np.sqrt(unknowns / n)
    return resolution


def compare_at(unknowns, materials, repeat, hand_path=None):
    """Both codes on one mesh of about ``unknowns`` unknowns; prints one block of figures.

    ``hand_path`` (a folder holding an earlier mrcal) adds that code's figures on the same mesh.
    """
    section = section_example(EXTREME)
    resolution = resolution_for(unknowns, section)
    mesh = mesh_section(section, MeshSpacing(resolution=resolution))
    density = section.current_density_per_ampere
    start = time.perf_counter()
    netgen, order = netgen_mesh(mesh)
    t_export = time.perf_counter() - start
    import ngsolve
    ng_mesh = ngsolve.Mesh(netgen)
    ng_cpu, our_cpu = [], []
    a, ng_assembly, ng_factor, ng_solve = ngsolve_solve(mesh, *region_coefficients(
        ng_mesh, mesh, materials, density), repeat, ng_cpu)
    ng_mesh = a.space.mesh
    field, our_assembly, our_factor, our_solve = mrcal_solve(mesh, materials, density, repeat,
                                                             our_cpu)
    t_order = ordering_time(mesh, repeat)
    ours, theirs = field.film_means(), ngsolve_film_means(a, ng_mesh, order, mesh)
    difference = max(abs(ours[t][0] - theirs[t]) / theirs[t] for t in FILM_OUTWARD)
    ng_total, our_total = ng_assembly + ng_factor + ng_solve, our_assembly + our_factor + our_solve
    print(f"{field.n_dofs} P2 dofs, {mesh.n_elements} triangles (export to netgen "
          f"{t_export:.2f} s, not counted)")
    print(f"   assembly (best of {repeat}, from the raw triangles: mesh topology, space, forms, "
          f"matrix and load): mrcal {our_assembly:.3f} s | NGSolve {ng_assembly:.3f} s | ratio "
          f"{our_assembly / ng_assembly:.2f}x (target <= 1.5x); mrcal's includes its "
          f"nested-dissection ordering, {t_order:.3f} s, NGSolve orders in its factorisation")
    print(f"   CPU time of the same assemblies (all threads, least of {repeat}; less sensitive to "
          f"other work on the machine): mrcal {min(our_cpu):.3f} s | NGSolve {min(ng_cpu):.3f} "
          f"s | ratio {min(our_cpu) / min(ng_cpu):.2f}x")
    print(f"   factorisation: mrcal {our_factor:.3f} s | NGSolve {ng_factor:.3f} s; solve: mrcal "
          f"{our_solve * 1e3:.0f} ms | NGSolve {ng_solve * 1e3:.0f} ms")
    print(f"   assembly + solve: mrcal {our_total:.3f} s | NGSolve {ng_total:.3f} s | ratio "
          f"{our_total / ng_total:.2f}x (target <= 1.2x)")
    films = ", ".join(f"{FILM_NAME[t]} {ours[t][0]:.9f} / {theirs[t]:.9f} T" for t in ours)
    print(f"   film mean |B| at 1 A, mrcal / NGSolve: {films}; largest relative difference "
          f"{difference:.1e} (at most about 1e-8 expected)", flush=True)
    row = {"unknowns": field.n_dofs, "ratio_assembly": our_assembly / ng_assembly,
           "ratio_total": our_total / ng_total, "film_difference": difference}
    if hand_path is not None:
        hand = run_hand_path(hand_path, resolution, repeat)
        hand_total = hand["assembly"] + hand["factor"] + hand["solve"]
        hand_films = max(abs(ours[t][0] - hand["films"][str(t)]) / hand["films"][str(t)]
                         for t in FILM_OUTWARD)
        print(f"   the hand-written path ({hand['n_dofs']} dofs): assembly {hand['assembly']:.3f}"
              f" s (ratio to NGSolve {hand['assembly'] / ng_assembly:.2f}x, scikit-fem / hand "
              f"{our_assembly / hand['assembly']:.2f}x); factorisation {hand['factor']:.3f} s; "
              f"solve {hand['solve'] * 1e3:.0f} ms; assembly + solve {hand_total:.3f} s (ratio "
              f"to NGSolve {hand_total / ng_total:.2f}x, scikit-fem / hand "
              f"{our_total / hand_total:.2f}x); film means differ from scikit-fem's by "
              f"{hand_films:.1e}", flush=True)
        row.update(hand_assembly=hand["assembly"], hand_total=hand_total)
    return row


HAND_DRIVER = """
import json, sys
sys.path[:0] = [sys.argv[1]]
import fem, geometry  # the earlier mrcal's packages, imported before this run's are on the path
sys.path.append(sys.argv[4])  # this run's benchmarks: both codes timed by the same functions
from threadpoolctl import threadpool_limits
from fem import Materials
from geometry import MeshSpacing, mesh_section, section_example
from peers_ngsolve import EXTREME, mrcal_solve
section = section_example(EXTREME)
mesh = mesh_section(section, MeshSpacing(resolution=float(sys.argv[2])))
with threadpool_limits(limits=1):
    field, assembly, factor, solve = mrcal_solve(mesh, Materials(),
                                                 section.current_density_per_ampere,
                                                 int(sys.argv[3]))
print(json.dumps({'n_dofs': int(field.n_dofs), 'assembly': assembly, 'factor': factor,
                  'solve': solve,
                  'films': {str(t): m[0] for t, m in field.film_means().items()}}))
"""


@contextlib.contextmanager
def checked_out(revision):
    """A temporary folder holding mrcal's packages at ``revision`` (git archive; no worktree)."""
    root = pathlib.Path(__file__).resolve().parents[1]
    with tempfile.TemporaryDirectory() as folder:
        archive = pathlib.Path(folder) / "hand.tar"
        subprocess.run(["git", "-C", str(root), "archive", "-o", str(archive), revision,
                        "fem", "geometry", "benchmarks"], check=True)
        with tarfile.open(archive) as tar:
            tar.extractall(folder, filter="data")
        yield folder


def run_hand_path(folder, resolution, repeat):
    """The earlier mrcal in ``folder`` on the mesh of ``resolution``: its times and film means."""
    from fem.memory import KEPT_BYTES  # here: the driver imports this file with an older fem

    kept = str(KEPT_BYTES)  # the allocator settings of this process, by glibc's variables
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "PYTHONPATH": folder,
           "MALLOC_MMAP_THRESHOLD_": kept, "MALLOC_TRIM_THRESHOLD_": kept}
    here = str(pathlib.Path(__file__).resolve().parent)
    out = subprocess.run([sys.executable, "-c", HAND_DRIVER, folder, repr(float(resolution)),
                          str(repeat), here], check=True, capture_output=True, text=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_ngsolve_comparison(unknowns=(2e5, 8e5), materials=None, repeat=3, hand_path=None,
                           ngsolve_threads=1):
    """mrcal against NGSolve (1 thread, P2, sparse Cholesky) on mrcal's meshes; prints figures.

    Parameters
    ----------
    unknowns : sequence of float
        Approximate numbers of P2 dofs of the meshes compared.
    materials : fem.Materials, optional
        Linear materials of both solves; default the paper's (fem.Materials()).
    repeat : int
        Each assembly is timed as the best of ``repeat`` (the machines are shared and noisy);
        the factorisations and solves once.
    hand_path : str, optional
        A git revision of mrcal whose FEM is timed too, on the same meshes (see the module
        docstring); e.g. 828e9d4, the last one with the hand-written P2 assembly.
    ngsolve_threads : int
        NGSolve's task threads (mrcal's assembly runs on fem.forms.ASSEMBLY_THREADS).

    Returns
    -------
    list of dict or None
        Per size: dofs, assembly and assembly + solve ratios mrcal / NGSolve, film difference;
        None (with a message) when NGSolve is not installed.
    """
    try:
        import ngsolve
    except ImportError:
        print("NGSolve comparison skipped: ngsolve is not installed "
              "(pip install 'mrcal-sfd[bench]')")
        return None
    from fem.forms import ASSEMBLY_THREADS
    from fem.memory import keep_freed_memory

    ngsolve.SetNumThreads(ngsolve_threads)
    keep_freed_memory()  # NGSolve's assemblies under the allocator settings of mrcal's too
    materials = materials or Materials()
    print(f"mrcal (scikit-fem, assembly on {ASSEMBLY_THREADS} threads) against NGSolve "
          f"{ngsolve.__version__} ({ngsolve_threads} thread(s), P2, sparse Cholesky), default "
          f"section at eccentricity {EXTREME * 1e3:.2f} mm; load average "
          f"{', '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")
    with contextlib.ExitStack() as stack:
        stack.enter_context(one_blas_thread())
        folder = None if hand_path is None else stack.enter_context(checked_out(hand_path))
        if folder is not None:
            print(f"   and mrcal's hand-written FEM of commit {hand_path} (a subprocess)")
        if ngsolve_threads > 1:  # SetNumThreads alone leaves NGSolve sequential
            stack.enter_context(ngsolve.TaskManager())
        return [compare_at(n, materials, repeat, folder) for n in unknowns]


@contextlib.contextmanager
def one_blas_thread():
    """mrcal's BLAS (under SuperLU) on 1 thread too, as NGSolve (threadpoolctl, if present)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        print("   (threadpoolctl absent: mrcal's BLAS keeps its default threads; set "
              "OPENBLAS_NUM_THREADS=1 for a 1-thread comparison)")
        yield
        return
    with threadpool_limits(limits=1):
        yield


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--unknowns", type=float, nargs="+", default=[2e5, 8e5])
    parser.add_argument("--repeat", type=int, default=3, help="assemblies timed (best of)")
    parser.add_argument("--hand-path", metavar="REV", default=None,
                        help="also time the FEM of this git revision (e.g. 828e9d4)")
    parser.add_argument("--ngsolve-threads", type=int, default=1)
    parser.add_argument("--stages", action="store_true",
                        help="only mrcal's set-up time by stage (no NGSolve)")
    args = parser.parse_args()
    if args.stages:
        for n in args.unknowns:
            print_stages(n, Materials(), args.repeat)
        return
    run_ngsolve_comparison(args.unknowns, repeat=args.repeat, hand_path=args.hand_path,
                           ngsolve_threads=args.ngsolve_threads)


if __name__ == "__main__":
    main()
