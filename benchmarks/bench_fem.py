"""Speed of the magnetostatic FEM and of the default `mrcal calibrate` (run by hand).

    /work/venv/bin/python benchmarks/bench_fem.py            # all figures (about 1 minute)
    /work/venv/bin/python benchmarks/bench_fem.py --max-unknowns 3e5   # shorter scaling run

Prints, each with its baseline measured in the same run:
  1. one solve at the default mesh: meshing, set-up (fresh, and with the interior pattern of
     another eccentricity reused), the interior matrix from the kept entry rows and columns, the
     whole assembly (set-up, matrix and load) against skfem's basis + assemble + condense, the
     solve against scipy's default spsolve and against SuperLU's minimum-degree ordering without
     our nested dissection, post-processing (NGSolve side by side: benchmarks/peers_ngsolve.py);
  2. the whole default `mrcal calibrate` (target < 15 s), and its FEM sweep with spsolve;
  3. solve time against the number of unknowns, 1e4 .. 1e6, with the fitted exponent
     (target <= 1.2), and spsolve's up to --max-baseline unknowns;
  4. saturating materials (AISI 1010 steel, LORD MRF-132DG fluid): one Newton solve at the
     default mesh from A = 0 and from the neighbouring eccentricity, its iterations and time per
     iteration, against the linear solve; then the default sweep (10 positions, 19 films x 4
     currents) nonlinear in two processes, every Newton step factorised (the baseline) and with
     the kept factorisations preconditioning CG (fem.TangentFactors), against linear;
  5. the whole default `mrcal calibrate`, linear (target <= 5 s) and nonlinear (19 films x 4
     currents and the 4 low currents; target <= 30 s), with its Newton iterations.
"""

import argparse
import pathlib
import sys
import tempfile
import time

import matplotlib
import numpy as np

matplotlib.use("Agg")
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

from skfem import BilinearForm, LinearForm, condense  # noqa: E402
from skfem.helpers import dot, grad  # noqa: E402

from fem import MagnetostaticProblem, Materials, current_density  # noqa: E402
from fem.linear_solver import default_spsolve, factorized_solve  # noqa: E402
from fem.magnetostatic import p2_basis  # noqa: E402
from fem.materials import material_groups, region_materials, reluctivity  # noqa: E402
from fem.ordering import nested_dissection  # noqa: E402
from geometry import MeshSpacing, mesh_section, section_example  # noqa: E402

EXTREME = 2.25e-3  # m: the (0.25-4.75) mm position


def best_of(repeat, function):
    """Smallest wall time of ``repeat`` calls (s) and the last result.

    Each call starts with the previous call's result freed: every repetition then runs from
    the same memory, rather than the second one holding two results at once."""
    times, result = [], None
    for _ in range(repeat):
        result = None
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def problem_at(resolution, eccentricity=EXTREME, system=None):
    section = section_example(eccentricity)
    mesh = mesh_section(section, MeshSpacing(resolution=resolution))
    return MagnetostaticProblem(mesh, Materials(), section.current_density_per_ampere,
                                system=system)


def interior_matrix(problem):
    """The linear interior matrix (nested-dissection order) and load at 1 A of a problem."""
    system = problem.system
    return (system.matrix(problem._linear_stiffness),
            system.restrict(problem.load(1.0)))


def resolution_for(unknowns):
    """Mesh resolution whose P2 system has about ``unknowns`` unknowns (meshing is cheap)."""
    resolution, section = 1.0, section_example(EXTREME)
    for _ in range(4):
        mesh = mesh_section(section, MeshSpacing(resolution=resolution))
        n = mesh.n_nodes + mesh.n_elements * 3 // 2  # P2 dofs ~ vertices + edges
        resolution *= np.sqrt(unknowns / n)
    return resolution


def ours(matrix, load):
    return factorized_solve(matrix, ordered=True)(load)


@BilinearForm
def reluctivity_laplacian(u, v, w):
    return w["nu"] * dot(grad(u), grad(v))


@LinearForm
def current_source(v, w):
    return w["J"] * v


def skfem_condensed_system(mesh, basis):
    """scikit-fem used plainly: assemble (COO -> CSR), condense, order, permute (the baseline
    of mrcal's kept pattern, fem.system)."""
    groups = material_groups(mesh.tags, region_materials(Materials()))
    nu, _ = reluctivity(groups, np.zeros(basis.dx.shape))
    K = reluctivity_laplacian.assemble(basis, nu=nu)
    j = current_density(mesh.tags, 1.76e6)
    f = current_source.assemble(basis, J=np.repeat(j[:, None], basis.dx.shape[1], axis=1))
    K_ii, f_i, _, interior = condense(K, f, D=basis.get_dofs())
    perm = nested_dissection(basis.doflocs, interior)
    return K_ii[perm][:, perm].tocsc(), f_i[perm]


def one_solve(repeat):
    section = section_example(EXTREME)
    t_mesh, mesh = best_of(repeat, lambda: mesh_section(section))
    t_basis, basis = best_of(repeat, lambda: p2_basis(mesh))
    concentric = problem_at(1.0, 0.0)
    t_fresh, problem = best_of(repeat, lambda: MagnetostaticProblem(mesh, Materials(), 1.76e6))
    t_reuse, _ = best_of(repeat, lambda: MagnetostaticProblem(mesh, Materials(), 1.76e6,
                                                              system=concentric.system))
    t_matrix, (matrix, load) = best_of(repeat, lambda: interior_matrix(problem))
    t_condense, _ = best_of(repeat, lambda: skfem_condensed_system(mesh, basis))
    t_assembly, _ = best_of(repeat, lambda: interior_matrix(
        MagnetostaticProblem(mesh, Materials(), 1.76e6)))
    t_skfem, _ = best_of(repeat, lambda: skfem_condensed_system(mesh, p2_basis(mesh)))
    t_ours, x = best_of(repeat, lambda: ours(matrix, load))
    t_mmd, _ = best_of(repeat, lambda: factorized_solve(matrix)(load))
    t_base, x_base = best_of(repeat, lambda: default_spsolve(matrix)(load))
    t_field, field = best_of(repeat, lambda: problem.field(problem.system.expand(x), 1.0))
    t_post, _ = best_of(repeat, lambda: field.film_means())
    print(f"1. one solve, default mesh: {mesh.n_elements} P2 triangles, {problem.n_dofs} dofs "
          f"({matrix.shape[0]} unknowns), best of {repeat}")
    print(f"   mesh {t_mesh * 1e3:.1f} ms | P2 basis {t_basis * 1e3:.1f} ms | problem set-up "
          f"(basis, load, stiffness, pattern) {t_fresh * 1e3:.1f} ms, with the pattern of the "
          f"concentric mesh reused {t_reuse * 1e3:.1f} ms ({t_fresh / t_reuse:.1f}x)")
    print(f"   interior matrix through the kept summation map {t_matrix * 1e3:.1f} ms; "
          f"baseline skfem assemble + condense + permute {t_condense * 1e3:.1f} ms "
          f"({t_condense / t_matrix:.0f}x)")
    print(f"   whole assembly (set-up, matrix, load) {t_assembly * 1e3:.1f} ms; baseline skfem "
          f"basis + assemble + condense + permute {t_skfem * 1e3:.1f} ms "
          f"({t_skfem / t_assembly:.1f}x)")
    print(f"   solve: nested dissection + SuperLU {t_ours * 1e3:.1f} ms; baseline scipy spsolve "
          f"{t_base * 1e3:.1f} ms (ratio {t_base / t_ours:.1f}x); SuperLU MMD(A^T+A) alone "
          f"{t_mmd * 1e3:.1f} ms ({t_mmd / t_ours:.1f}x); max relative difference "
          f"{np.max(np.abs(x - x_base)) / np.max(np.abs(x_base)):.1e}")
    print(f"   B at the quadrature points {t_field * 1e3:.1f} ms | film means "
          f"{t_post * 1e3:.1f} ms")


def whole_calibrate():
    from mrcal.stages import calibrate
    from mrcal.config.study import Study
    from mrcal.config.schema import magnetics, outputs
    from mrcal.config.schema.magnetics import materials_of, section_of, spacing_of, sweep_of
    from mrcal.calibration.sweep import run_sweep

    study = Study.defaults({**magnetics.SECTIONS, **outputs.SECTIONS})
    magnetics.validate(study)
    with tempfile.TemporaryDirectory() as folder:
        t_cal, result = best_of(1, lambda: calibrate.execute(study, pathlib.Path(folder),
                                                             argparse.Namespace(quick=False)))
    args = (section_of(study), materials_of(study), spacing_of(study), sweep_of(study))
    t_ours, _ = best_of(1, lambda: run_sweep(*args))
    t_base, _ = best_of(1, lambda: run_sweep(*args, solver=default_spsolve))
    print(f"2. whole default `mrcal calibrate` (10 positions, 19 films x 4 currents, figures and "
          f"VTU): {t_cal:.2f} s (target < 15 s); X1 = {result['X1_A_per_T']:.4f} A/T, "
          f"X2 = {result['X2_A_per_T_mm']:.4f} A/(T mm)")
    print(f"   its FEM sweep alone: {t_ours:.2f} s; with scipy spsolve as the solver "
          f"{t_base:.2f} s (ratio {t_base / t_ours:.1f}x)")


def scaling(max_unknowns, max_baseline):
    targets = np.geomspace(1e4, max_unknowns, 9)
    rows = []
    for target in targets:
        K_ii, f_i = interior_matrix(problem_at(resolution_for(target)))
        t_ours, _ = best_of(2 if target < 2e5 else 1, lambda: ours(K_ii, f_i))
        t_base = None
        if K_ii.shape[0] <= max_baseline:
            t_base, _ = best_of(1, lambda: default_spsolve(K_ii)(f_i))
        rows.append((K_ii.shape[0], t_ours, t_base))
        base = f"{t_base:8.3f} s ({t_base / t_ours:5.1f}x)" if t_base else "       (skipped)"
        print(f"   {K_ii.shape[0]:>9d} unknowns: nested dissection {t_ours:8.3f} s | spsolve {base}",
              flush=True)
    n, t = np.array([r[0] for r in rows], float), np.array([r[1] for r in rows])
    slope = np.polyfit(np.log(n), np.log(t), 1)[0]
    upper = np.polyfit(np.log(n[n >= 1e5]), np.log(t[n >= 1e5]), 1)[0] if np.sum(n >= 1e5) > 1 \
        else float("nan")
    based = [(r[0], r[2]) for r in rows if r[2]]
    base_slope = np.polyfit(*np.log(np.array(based)).T, 1)[0] if len(based) > 1 else float("nan")
    print(f"   fitted exponent t ~ n^p: ours p = {slope:.2f} over {n.min():.0f}..{n.max():.0f} "
          f"(p = {upper:.2f} above 1e5; target <= 1.2); spsolve p = {base_slope:.2f} over "
          f"{based[0][0]}..{based[-1][0]}")


def nonlinear(repeat):
    from fem.bh_curves import BH_CURVES
    from mrcal.calibration.sweep import FilmSweep, run_sweep

    saturating = Materials(steel=BH_CURVES["aisi_1010"], mr_fluid=BH_CURVES["lord_mrf_132dg"])
    mesh = mesh_section(section_example(EXTREME))
    neighbour = MagnetostaticProblem(mesh_section(section_example(EXTREME - 0.25e-3)),
                                     saturating, 1.76e6)
    problem = MagnetostaticProblem(mesh, saturating, 1.76e6, system=neighbour.system)
    linear = MagnetostaticProblem(mesh, Materials(), 1.76e6, system=neighbour.system)
    t_linear, _ = best_of(repeat, lambda: linear.solve(2.0))
    print(f"4. saturating materials, extreme position at 2 A, default mesh, best of {repeat}:")
    for label, start in (("from A = 0", None),
                         ("from the neighbouring eccentricity", neighbour.solve(2.0))):
        t_newton, field = best_of(repeat, lambda: problem.solve(2.0, start))
        print(f"   Newton {label}: {field.iterations} iterations, {t_newton:.2f} s "
              f"({t_newton / field.iterations * 1e3:.0f} ms per iteration); linear solve "
              f"{t_linear * 1e3:.0f} ms: ratio {t_newton / t_linear:.1f}x; final relative "
              f"residual {field.residuals[-1]:.1e}; peak steel "
              f"{field.peak_by_material()['steel']:.2f} T")
    sweep = FilmSweep(0.25e-3, 4.75e-3, 10, (0.5, 1.0, 1.5, 2.0), 2.5e-3, 2.0)
    t_lin, _ = best_of(1, lambda: run_sweep(section_example(), Materials(), MeshSpacing(), sweep))
    for max_cg, label in ((0, "every Newton step factorised (baseline)"),
                          (10, "kept factorisations + CG (default)")):
        t_sat, results = best_of(1, lambda: run_sweep(section_example(), saturating,
                                                       MeshSpacing(), sweep, workers=2,
                                                       max_cg=max_cg))
        iterations = [f.iterations for r in results for f in r.fields.values()]
        print(f"   sweep of 10 positions x 4 currents (AISI 1010), 2 processes, {label}: "
              f"{t_sat:.1f} s, {sum(iterations)} Newton iterations ({np.mean(iterations):.1f} "
              f"per solve, {t_sat * 2 / len(iterations):.2f} s per solve per process); linear "
              f"sweep {t_lin:.2f} s")
    default_calibrate()


def default_calibrate():
    """The default `mrcal calibrate` (figures, VTU) linear and with materials.model = nonlinear
    (19 films x 4 currents + 4 low currents, the paper's steel made saturating, MRF-132DG)."""
    import mrcal

    print("5. the whole default `mrcal calibrate` through the API (compute + save):")
    times = {}
    for model, target in (("linear", 5.0), ("nonlinear", 30.0)):
        study = mrcal.Study.default().with_values({"materials.model": model})
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            calibration = mrcal.calibrate(study)
            calibration.save(folder)
            times[model] = time.perf_counter() - start
        record = calibration.record
        newton = record.get("newton_iterations")
        detail = (f"; {newton['solves']} solves, {newton['total']} Newton iterations "
                  f"({newton['mean']:.1f} per solve, max {newton['max']})" if newton else "")
        print(f"   {model}: {times[model]:.1f} s (target <= {target:.0f} s){detail}")
    print(f"   ratio nonlinear / linear: {times['nonlinear'] / times['linear']:.1f}x")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-unknowns", type=float, default=1e6)
    parser.add_argument("--max-baseline", type=float, default=3e5,
                        help="largest system solved with spsolve too (it grows about as n^2)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only-nonlinear", action="store_true", help="run parts 4 and 5 alone")
    parser.add_argument("--only-calibrate", action="store_true", help="run part 5 alone")
    args = parser.parse_args()
    if args.only_nonlinear:
        nonlinear(args.repeat)
        return
    if args.only_calibrate:
        default_calibrate()
        return
    one_solve(args.repeat)
    whole_calibrate()
    print("3. solve time against unknowns (extreme position, factorisation + solve):")
    scaling(args.max_unknowns, args.max_baseline)
    nonlinear(args.repeat)


if __name__ == "__main__":
    main()
