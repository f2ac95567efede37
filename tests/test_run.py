"""End to end: ``mrcal run --quick``, its files, its report, ``--resume`` and a failing stage."""

import base64
import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from mrcal.cli import main
from mrcal.io.output import read_csv

sys.path.insert(0, str(Path(__file__).parent / "golden"))
from regenerate import golden_values  # noqa: E402

GOLDEN = json.loads((Path(__file__).parent / "golden" / "quick_run.json").read_text())
STAGES = ("mesh", "calibrate", "compare", "campbell", "simulate")


def _run_record(out):
    return json.loads((out / "run.json").read_text())


def test_every_promised_file_exists_and_is_complete(quick_run):
    for stage in STAGES:
        folder = quick_run / stage
        for name in ("config.toml", "version.json", "stage.json"):
            assert (folder / name).stat().st_size > 0, f"{stage}/{name}"
    for path in quick_run.rglob("*.json"):
        json.loads(path.read_text())
    for path in quick_run.rglob("*.csv"):
        columns = read_csv(path)
        lengths = {len(v) for v in columns.values()}
        assert len(lengths) == 1 and lengths.pop() > 0, path
        for name, values in columns.items():
            if values.dtype.kind == "f":
                assert np.all(np.isfinite(values)), f"{path}:{name}"
    import matplotlib.image

    pngs = list(quick_run.rglob("*.png"))
    assert len(pngs) >= 15
    for path in pngs:
        assert matplotlib.image.imread(path).size > 0, path
    for name in ("mesh/mesh.vtu", "calibrate/induction.csv", "calibrate/calibration.json",
                 "compare/compare.md", "campbell/campbell.csv", "simulate/summary.json",
                 "simulate/case_low.csv", "simulate/case_high.csv", "simulate/case_controlled.csv",
                 "report.md", "report.html", "config.toml", "version.json"):
        assert (quick_run / name).exists(), name
    assert not list(quick_run.rglob("*.tmp")), "a temporary file was left behind"


def test_report_embeds_every_figure(quick_run):
    html = (quick_run / "report.html").read_text()
    for path in quick_run.rglob("*.png"):
        if path.parent.name == "mesh" and path.name not in ("mesh.png", "mesh_film_zoom.png"):
            continue
        assert base64.b64encode(path.read_bytes()).decode() in html, path
    assert "<img" in html and 'src="http' not in html  # self-contained
    markdown = (quick_run / "report.md").read_text()
    for heading in ("Findings", "Stages", "Configuration", "Mesh", "Magnetic field",
                    "B(h) table", "Fit against the paper", "Campbell diagram", "Run-up"):
        assert f"## {heading}" in markdown
    # every finding holds on the paper rig but the Campbell one, judged by the amplitude peak
    # (issue 21: the 1 A peak lies well above the critical speed); the realistic rig's margins
    # are asserted in tests/test_realistic.py
    from mrcal.report.findings import FINDINGS
    campbell = FINDINGS["campbell"].claim
    judged = [line for line in markdown.splitlines() if campbell not in line]
    assert "**assumed**" in markdown and "does not hold" not in "\n".join(judged)


def test_key_numbers_are_finite_and_physically_ordered(quick_run):
    calibration = json.loads((quick_run / "calibrate" / "calibration.json").read_text())
    assert calibration["X1"] > 0 and calibration["X2"] > 0
    summary = json.loads((quick_run / "simulate" / "summary.json").read_text())
    cases = summary["cases"]
    assert cases["high"]["peak_amplitude_m"] < cases["low"]["peak_amplitude_m"]
    assert cases["high"]["peak_transmitted_force_N"] > cases["low"]["peak_transmitted_force_N"]
    forward = summary["critical_speeds"]["forward_rad_per_s"]
    assert any(50.0 < w < 400.0 for w in forward)  # a forward critical speed inside the ramp
    assert all(record["status"] == "done" for record in _run_record(quick_run)["stages"].values())


def test_golden_values_of_the_quick_run(quick_run):
    # Deterministic direct solves and eigenvalues: only round-off (BLAS, platform) may move
    # them, far below 1e-7. Regenerate with: python tests/golden/regenerate.py
    values = golden_values(quick_run)
    for key, expected in GOLDEN.items():
        assert values[key] == pytest.approx(expected, rel=1e-7), key


def _copy(quick_run, tmp_path):
    out = tmp_path / "run"
    shutil.copytree(quick_run, out)
    return out


def _rerun(out, *extra):
    status = main(["run", "--quick", "--resume", "-q", "--out", str(out), *extra])
    stages = _run_record(out)["stages"]
    return status, {name for name, record in stages.items() if not record["reused"]}


def test_a_rerun_stage_leaves_no_file_of_the_previous_run(quick_run, tmp_path):
    out = _copy(quick_run, tmp_path)
    (out / "simulate" / "stale_from_before.png").write_bytes(b"")
    status, rerun = _rerun(out, "--set", "fluid.viscosity_Pa_s=0.35")
    assert status == 0 and rerun == {"simulate"}
    assert not (out / "simulate" / "stale_from_before.png").exists()
    assert (out / "calibrate" / "calibration.json").exists()  # stages not rerun are untouched


def test_resume_reruns_nothing_when_nothing_changed(quick_run, tmp_path):
    out = _copy(quick_run, tmp_path)
    before = (out / "simulate" / "case_low.csv").stat().st_mtime_ns
    status, rerun = _rerun(out)
    assert status == 0 and rerun == set()
    assert (out / "simulate" / "case_low.csv").stat().st_mtime_ns == before


@pytest.mark.parametrize(
    "override, expected",
    [
        ("fluid.viscosity_Pa_s=0.35", {"simulate"}),
        ("rotor.mass_kg=21", {"campbell", "simulate"}),
        ("sweep.currents_A=[1.0, 2.0]", {"calibrate", "compare", "simulate"}),
    ],
)
def test_a_changed_key_reruns_only_the_dependent_stages(quick_run, tmp_path, override, expected):
    status, rerun = _rerun(_copy(quick_run, tmp_path), "--set", override)
    assert status == 0 and rerun == expected


def test_a_failing_stage_keeps_earlier_outputs_and_says_why(quick_run, tmp_path, capsys):
    out = _copy(quick_run, tmp_path)
    # a nearly inviscid, non-MR film cannot hold a large imbalance: the film closes
    status, rerun = _rerun(out, "--set", "rotor.eccentricity_um=500", "--set",
                           "fluid.viscosity_Pa_s=1e-5", "--set", "fluid.k_tau_Pa_per_T2=0",
                           "--set", "current.cases=low")
    assert status == 1
    assert rerun == {"campbell", "simulate"}  # the imbalance is a rotor key
    assert "simulate failed" in capsys.readouterr().err
    record = _run_record(out)["stages"]["simulate"]
    assert record["status"] == "failed" and "film" in record["error"].lower()
    assert (out / "calibrate" / "calibration.json").exists()
    assert (out / "simulate" / "case_low.csv").exists()  # the partial case is kept
    assert "Stage simulate failed" in (out / "report.md").read_text()
