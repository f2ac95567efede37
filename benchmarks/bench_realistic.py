"""Wall and CPU time of the whole realistic run (issue 21: ``mrcal run --config
examples/realistic.toml`` in at most 30 s on 2 cores), against the same run with the bilinear
film as the baseline measured in the same invocation.

Each run is ``python -m mrcal run -q --config examples/realistic.toml`` (the baseline with
``--set damper.model=bilinear``) in a fresh process into a temporary folder: wall time, the CPU
time of the process and its pool workers (``resource.RUSAGE_CHILDREN``) and the stage times of
its run.json. The compiled kernels are loaded once first (a cold numba cache would add its
one-off compile to the first run). CPU times are given because the machine is usually shared.

Run by hand:  python benchmarks/bench_realistic.py [--repeat N]   (about a minute per repeat)
"""

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).parents[1]
REALISTIC = ROOT / "examples" / "realistic.toml"
TARGET_S = 30.0


def warm_kernels():
    """Load (or compile, once) every compiled kernel the run-ups call: 1 ms of the realistic
    rig's exact Bingham run-up and of the bilinear one, on the paper's linear law."""
    import mrcal
    from dynamics import InductionLaw
    from dynamics.rotor.runup import RunUp
    from dynamics.rotor.stick import integration
    from mrcal.config.schema.dynamics import build_scenario

    for model in ("bingham", "bilinear"):
        study = mrcal.Study.from_toml(REALISTIC).with_values({"damper.model": model})
        setup = build_scenario(study, InductionLaw.paper())
        name = next(iter(setup.currents))
        system = RunUp(setup.rotor, (setup.damper, setup.damper), setup.speed,
                       setup.currents[name], setup.min_film)
        integration(system, setup.settings, 1e-3).advance_to(1e-3)


def timed_run(extra=()):
    """(wall s, CPU s, {stage: wall s}) of one realistic run with the ``extra`` arguments."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "run"
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        started = time.perf_counter()
        subprocess.run([sys.executable, "-m", "mrcal", "run", "-q", "--config", str(REALISTIC),
                        *extra, "--out", str(out)], cwd=ROOT, check=True)
        wall = time.perf_counter() - started
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        record = json.loads((out / "run.json").read_text())
        stages = {name: s["wall_time_s"] for name, s in record["stages"].items()}
    return wall, cpu, stages


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1, help="runs of each kind (default 1)")
    args = parser.parse_args(argv)
    warm_kernels()
    kinds = {"exact Bingham": (), "bilinear (baseline)": ("--set", "damper.model=bilinear")}
    print(f"{'run':<22}{'wall s':>8}{'cpu s':>8}  stages (wall s)")
    walls = {kind: [] for kind in kinds}
    for _ in range(args.repeat):
        for kind, extra in kinds.items():
            wall, cpu, stages = timed_run(extra)
            walls[kind].append(wall)
            print(f"{kind:<22}{wall:>8.1f}{cpu:>8.1f}  "
                  + ", ".join(f"{k} {v:.1f}" for k, v in stages.items()), flush=True)
    exact, baseline = (min(walls[k]) for k in kinds)
    print(f"realistic run: {exact:.1f} s wall (target <= {TARGET_S:g} s), "
          f"{exact / baseline:.2f} x the bilinear run's {baseline:.1f} s")


if __name__ == "__main__":
    main()
