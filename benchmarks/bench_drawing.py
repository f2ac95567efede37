"""Cost of calibrating from a gmsh drawing against the built-in section (run by hand).

    python benchmarks/bench_drawing.py [--full]

Calibrates the built-in section (the baseline: one tensor-grid topology, its pattern, ordering
and fields reused along the sweep) and the same section drawn in gmsh
(examples/geometries/paper_section.geo: a Delaunay mesh per position), linear materials, the
--quick sweep (4 positions at mesh.quick_resolution) unless --full; prints the mesh, solve and
total times of each and their ratio, and the gap between their X1, X2.
"""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

from mrcal.config import Study  # noqa: E402
from mrcal.stages.calibrate import CalibrateOptions, calibrate  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def timings(calibration):
    """(mesh, solve, total) wall seconds of a calibration."""
    positions = calibration.positions
    return (sum(p.time_mesh_s for p in positions), sum(p.time_solve_s for p in positions),
            calibration.time_s)


def main(full=False):
    options = CalibrateOptions(quick=not full)
    drawn_study = Study.from_toml(ROOT / "examples" / "geometries" / "paper_section.toml")
    drawn_study = drawn_study.with_values(
        {"geometry.file": str(ROOT / "examples" / "geometries" / "paper_section.geo")})
    built_in = calibrate(Study.default(), options)
    drawn = calibrate(drawn_study, options)
    rows = {"built-in (baseline)": built_in, "paper_section.geo": drawn}
    for name, c in rows.items():
        mesh, solve, total = timings(c)
        print(f"{name:20s} {c.positions[0].mesh.n_elements:6d} triangles, "
              f"{len(c.positions)} positions: mesh {mesh:5.2f} s, assemble+solve {solve:5.2f} s, "
              f"total {total:5.2f} s")
    print(f"ratio drawing / built-in: total {drawn.time_s / built_in.time_s:4.2f}, mesh "
          f"{timings(drawn)[0] / timings(built_in)[0]:4.1f}")
    print(f"X1 {drawn.X1:.5f} vs {built_in.X1:.5f} A/T ({drawn.X1 / built_in.X1 - 1:+.3%}), "
          f"X2 {drawn.X2:.2f} vs {built_in.X2:.2f} A/(T m) ({drawn.X2 / built_in.X2 - 1:+.3%})")


if __name__ == "__main__":
    main(full="--full" in sys.argv[1:])
