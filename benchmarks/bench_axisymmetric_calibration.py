"""Cost of issue 20 §3-§4 in the calibration (docs/theory.md §14).

Prints, in one run, on the default mesh with linear materials and on the quick mesh with the
B-H curves:
- the wall time of ``calibrate`` with fem.formulation = "planar" (the baseline) and
  "axisymmetric" (plus the two concentric sweeps over the clearance), and their ratio;
- the time of the coil's inductance alone (mrcal.calibration.inductance.position_inductance on
  every position of the planar sweep, re-run on the kept problems) against the sweep's solve
  time, and their ratio;
- the planar and axisymmetric X1, X2 and the film B difference at 2.5 mm, 1 A.

Run by hand:  python benchmarks/bench_axisymmetric_calibration.py  (about two minutes)
"""

import time

from fem import MagnetostaticProblem
from mrcal.calibration.inductance import position_inductance
from mrcal.config.study import Study
from mrcal.stages.calibrate import CalibrateOptions, calibrate


def timed(study, quick):
    start = time.perf_counter()
    calibration = calibrate(study, CalibrateOptions(quick=quick))
    return calibration, time.perf_counter() - start


def inductance_time(calibration):
    """Seconds of position_inductance over the sweep, on each position's problem (rebuilt
    first, untimed, where a parallel sweep dropped it)."""
    problems = []
    for position in calibration.positions:
        materials, density, solver, formulation = position.source
        problems.append(position.problem or MagnetostaticProblem(
            position.mesh, materials, density, formulation, solver=solver))
    start = time.perf_counter()
    for position, problem in zip(calibration.positions, problems):
        position_inductance(problem, position.fields)
    return time.perf_counter() - start


def main():
    for model, quick in (("linear", False), ("nonlinear", True)):
        base = Study.default().with_values({"materials.model": model})
        planar, t_planar = timed(base, quick)
        axi, t_axi = timed(base.with_values({"fem.formulation": "axisymmetric"}), quick)
        solve = sum(p.time_solve_s for p in planar.positions)
        t_l = inductance_time(planar)
        versus = axi.record["axisymmetric"]["axisymmetric_vs_planar_concentric"]
        fits = {k: s.fit for k, s in axi.concentric.items()}
        print(f"{model} ({'quick' if quick else 'default'} mesh, "
              f"{planar.positions[0].mesh.n_elements} elements):")
        print(f"  calibrate planar {t_planar:.1f} s, axisymmetric {t_axi:.1f} s: ratio "
              f"{t_axi / t_planar:.2f}")
        print(f"  inductance {t_l:.2f} s against the sweep's solves {solve:.1f} s: ratio "
              f"{t_l / solve:.3f}")
        print(f"  X1 planar eccentric {planar.X1:.4f}, planar concentric "
              f"{fits['planar'].X1:.4f}, axisymmetric {fits['axisymmetric'].X1:.4f} A/T; X2 "
              f"{planar.X2 * 1e-3:.4f}, {fits['planar'].X2 * 1e-3:.4f}, "
              f"{fits['axisymmetric'].X2 * 1e-3:.4f} A/(T mm); axisymmetric - planar "
              f"concentric: X1 {100 * versus['X1_relative']:+.2f} %, X2 "
              f"{100 * versus['X2_relative']:+.2f} %, B(2.5 mm, 1 A) "
              f"{100 * versus['B_relative_at_clearance']:+.2f} %")
        coil = axi.record["coil_flux"]
        print(f"  coil at 2.5 mm: axisymmetric {coil['apparent_H'][0]:.4f} H, planar estimate "
              f"{coil['planar_estimate']['apparent_H'][0]:.4f} H")


if __name__ == "__main__":
    main()
