"""Time of the exact (stick-slip) Bingham run-up against the bilinear one, per case, on both rigs
(issue 21: at most 2 times the bilinear case's).

Prints, for each case of the paper rig (1 A, 2 A, controlled) and of the realistic rig
(examples/realistic.toml: 3 mA, 40 mA, controlled; its nonlinear calibration first, or the one
given) in one run: the wall and CPU time of the bilinear run-up (kappa = 1000, the default,
LSODA, the default settings) and of the exact Bingham run-up (same settings), their CPU ratio,
the right-hand sides, the stick/slip events and the peaks of both (relative difference). CPU
times are given because the machine is usually shared: the ratio of CPU times is the measure.

Run by hand:  python benchmarks/bench_bingham.py [--calibration calibration.json]
              [--only paper|realistic]   (about a minute with the realistic calibration)
"""

import argparse
import time
from pathlib import Path

from dynamics.rotor import response
from dynamics.rotor.runup import RunUp
from dynamics.rotor.stick import integration

KEYS = ("peak_amplitude_m", "peak_transmitted_force_N")
REALISTIC = Path(__file__).parents[1] / "examples" / "realistic.toml"


def rigs(calibration=None, only=None):
    """``{rig name: (study, law)}``: the paper rig (the default study) and the realistic one."""
    import mrcal
    from dynamics import InductionLaw
    from mrcal.config.schema.dynamics import build_law
    from mrcal.stages.calibrate import calibrate

    out = {}
    if only in (None, "paper"):
        study = mrcal.Study.default()
        out["paper"] = (study, build_law(study))
    if only in (None, "realistic"):
        study = mrcal.Study.from_toml(REALISTIC)
        law = (InductionLaw.from_json(calibration) if calibration
               else calibrate(study).law)
        out["realistic"] = (study, law)
    return out


def run(study, law, model, case):
    """Wall and CPU time (s), result and peaks of one case with the film ``model``."""
    from mrcal.config.schema.dynamics import build_scenario

    setup = build_scenario(study.with_values({"damper.model": model}), law)
    system = RunUp(setup.rotor, (setup.damper, setup.damper), setup.speed,
                   setup.currents[case], setup.min_film)
    wall, cpu = time.perf_counter(), time.process_time()
    runner = integration(system, setup.settings, setup.end_time)
    runner.advance_to(setup.end_time)
    result = runner.result()
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return wall, cpu, result, response.peak(result.outputs(system))


def main(argv=None):
    from mrcal.config.schema.dynamics import build_currents

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calibration", type=Path, help="calibration.json of the realistic rig "
                        "(default: calibrate it here, about 15 s)")
    parser.add_argument("--only", choices=("paper", "realistic"))
    args = parser.parse_args(argv)
    ratios = {}
    for rig, (study, law) in rigs(args.calibration, args.only).items():
        cases = list(build_currents(study))
        run(study, law, "bilinear", cases[0])       # loads (or compiles) the cached kernels
        run(study, law, "bingham", cases[0])
        print(f"{rig} rig\n{'case':<11}{'bil wall':>9}{'bil cpu':>8}{'bing wall':>10}"
              f"{'bing cpu':>9}{'ratio':>7}{'rhs bil':>9}{'rhs bing':>9}{'events':>7}"
              "  peak differences")
        for case in cases:
            wall_b, cpu_b, result_b, peaks_b = run(study, law, "bilinear", case)
            wall_x, cpu_x, result_x, peaks_x = run(study, law, "bingham", case)
            ratios[f"{rig} {case}"] = cpu_x / cpu_b
            diffs = ", ".join(f"{k}: {peaks_b[k] / peaks_x[k] - 1:+.2e}" for k in KEYS)
            print(f"{case:<11}{wall_b:>9.2f}{cpu_b:>8.2f}{wall_x:>10.2f}{cpu_x:>9.2f}"
                  f"{cpu_x / cpu_b:>7.2f}{result_b.n_rhs:>9}{result_x.n_rhs:>9}"
                  f"{len(result_x.events):>7}  {diffs}")
    worst = max(ratios, key=ratios.get)
    print(f"exact Bingham / bilinear run-up CPU time: worst {ratios[worst]:.2f} ({worst}), "
          f"mean {sum(ratios.values()) / len(ratios):.2f} (target <= 2)")


if __name__ == "__main__":
    main()
