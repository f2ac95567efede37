"""The library API as a notebook uses it: no file before ``save``, pyplot untouched, and the same
numbers as ``mrcal run``; and the README's Python example, run as written."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# The notebook: the API block of the README in quick mode, with the checks of a careful user.
NOTEBOOK = r'''
import json, os, sys
import matplotlib
backend = matplotlib.get_backend()
import mrcal

def files():
    return sorted(str(p) for p in __import__("pathlib").Path(".").rglob("*"))

before = files()
study = mrcal.Study.default()
cal = mrcal.calibrate(study, mrcal.CalibrateOptions(quick=True))
camp = mrcal.campbell(study)
runs = mrcal.simulate(study, law=cal.law, options=mrcal.SimulateOptions(quick=True))
fig = runs.plot_overlay()
assert files() == before, "the API wrote files before save"
cal.save(__import__("pathlib").Path("out/cal"))
runs.save(__import__("pathlib").Path("out/sim"))
assert matplotlib.get_backend() == backend, (backend, matplotlib.get_backend())
assert "matplotlib.pyplot" not in sys.modules, "pyplot was imported"
print(json.dumps({"X1": cal.X1, "X2": cal.X2, "forward": camp.critical_speeds["forward_rad_per_s"],
                  "peaks": {n: runs[n].summary["peak_amplitude_m"] for n in runs},
                  "samples": runs["low"].time.size,
                  "journal": float(abs(runs["low"].column("journal_y_B2_m")).max()),
                  "fig": type(fig).__name__}))
'''


def _fresh(code, cwd):
    done = subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin",
                               "MPLBACKEND": "svg"})
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout


@pytest.mark.slow  # tests/test_notebook.py runs the README's API example by default
def test_notebook_matches_the_command_line_run(quick_run, tmp_path):
    # MPLBACKEND=svg: a backend the library would change if it called matplotlib.use("Agg")
    got = json.loads(_fresh(NOTEBOOK, tmp_path).strip().splitlines()[-1])
    calibration = json.loads((quick_run / "calibrate" / "calibration.json").read_text())
    summary = json.loads((quick_run / "simulate" / "summary.json").read_text())
    # the same code path on the same inputs: only JSON round-off (none for repr floats) may differ
    assert got["X1"] == pytest.approx(calibration["X1"], rel=1e-9)
    assert got["X2"] == pytest.approx(calibration["X2"], rel=1e-9)
    assert got["forward"] == pytest.approx(summary["critical_speeds"]["forward_rad_per_s"],
                                           rel=1e-9)
    for name, peak in got["peaks"].items():
        assert peak == pytest.approx(summary["cases"][name]["peak_amplitude_m"], rel=1e-9), name
    assert got["fig"] == "Figure" and got["samples"] > 100 and got["journal"] > 0
    # save wrote what the subcommands write
    for name in ("calibration.json", "induction.csv", "config.toml", "version.json"):
        assert (tmp_path / "out" / "cal" / name).exists(), name
    for name in ("summary.json", "case_low.csv", "case_high.csv", "case_controlled.csv",
                 "overlay.png"):
        assert (tmp_path / "out" / "sim" / name).exists(), name


def test_with_values_takes_the_keys_and_units_of_set():
    import mrcal

    study = mrcal.Study.default().with_values({"rotor.mass_kg": 25,
                                               "fluid.viscosity_mPa_s": 400})
    assert study.si("rotor")["mass"] == 25.0
    assert study.si("fluid")["viscosity"] == pytest.approx(0.4)
    with pytest.raises(mrcal.ConfigError, match="rotor.mass"):
        mrcal.Study.default().with_values({"rotor.mass": 25})  # no unit


def test_the_library_defaults_are_the_command_line_defaults():
    from mrcal.stages.simulate import SimulateOptions
    from mrcal.stages.calibrate import CalibrateOptions
    from mrcal.cli import build_parser

    args = build_parser().parse_args(["run"])
    assert CalibrateOptions().quick == args.quick and SimulateOptions().quick == args.quick


def _readme_python_blocks():
    text = (ROOT / "README.md").read_text()
    return [block for block in re.findall(r"```python\n(.*?)```", text, re.S)
            if "import mrcal" in block]


@pytest.mark.slow
def test_the_readme_python_example_runs_as_written(tmp_path):
    blocks = _readme_python_blocks()
    assert blocks, "the README has no Python example"
    for block in blocks:
        _fresh(block, tmp_path)


def test_the_readme_python_example_names_only_public_api():
    import mrcal

    blocks = _readme_python_blocks()
    assert blocks, "the README has no Python example"
    for name in set(re.findall(r"\bmrcal\.([A-Za-z_]+)", "\n".join(blocks))):
        assert hasattr(mrcal, name), name


def test_every_public_method_of_the_result_classes_is_typed():
    """The result classes' methods and properties state what they return (issue 23), and the
    hints resolve (the names imported for annotations only are given as an editor has them)."""
    import inspect
    import typing

    from matplotlib.figure import Figure

    from mrcal.calibration.fit import LawFit
    from mrcal.config.study import Study

    import mrcal

    names = {"Figure": Figure, "Fit": LawFit, "Study": Study}
    untyped = []
    for cls in (mrcal.Calibration, mrcal.Comparison, mrcal.CampbellResult, mrcal.RunUps,
                mrcal.RunUpCase, mrcal.MeshResult, mrcal.BearingMap, mrcal.StudyResult,
                mrcal.OptimizationResult, mrcal.Scenario):
        for name, member in vars(cls).items():
            function = getattr(member, "fget", member)
            if (name.startswith("_") and name != "__getitem__") or not inspect.isfunction(function):
                continue
            if "return" not in typing.get_type_hints(function, localns=names):
                untyped.append(f"{cls.__name__}.{name}")
    assert untyped == []
