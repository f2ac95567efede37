"""Parameter studies and the optimised schedule: the same study on a process pool and on an
in-process Dask cluster, resume and faults, the study file's errors, the samplers, and the
optimiser on a problem with a known answer through the same code path."""

import csv
import dataclasses
import json
import shutil
import sys

import numpy as np
import pytest

import mrcal
from mrcal.errors import ConfigError
from mrcal.io.folder import verify
from mrcal.studies import DaskExecutor, LocalExecutor, parse_study_file, run_study
from mrcal.studies.executors import DASK_MISSING, executor_from
from mrcal.studies.optimize import ControlWindow, Evaluation, OptimizeOptions, optimize
from mrcal.studies.table import TIMING_COLUMNS

# A short run-up keeps each point about a second: 0.2 s of profile, a quarter of it in quick
# mode, still crossing the speeds of the ramp (50 -> 400 rad/s); no PNGs (they cost more than
# the run-up here and are checked by the run tests)
BASE = """
[speed]
end_time_s = 0.2
ramp_start_s = 0.0
ramp_duration_s = 0.2
[outputs]
figures = false
"""

STUDY = """
[study]
base = "base.toml"
quick = true
[vary]
"rotor.eccentricity_um" = [150, 250]
"current.high_A" = [1.5, 2.0]
"""


def _write_study(folder, text=STUDY, base=BASE):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "base.toml").write_text(base)
    (folder / "study.toml").write_text(text)
    return folder / "study.toml"


def _rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def _without_timing(rows):
    return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows]


@pytest.fixture(scope="module")
def studies(tmp_path_factory):
    """The 2 x 2 study run on LocalExecutor(2) and on an in-process Dask LocalCluster."""
    root = tmp_path_factory.mktemp("study")
    spec = parse_study_file(_write_study(root / "input"))
    local = run_study(spec, root / "local", LocalExecutor(2))
    dask = None
    try:
        import dask.distributed  # noqa: F401
        dask = run_study(spec, root / "dask", DaskExecutor(workers=2, processes=False))
    except ImportError:
        pass
    return spec, local, dask


def test_local_pool_and_dask_give_the_same_study_csv(studies):
    spec, local, dask = studies
    if dask is None:
        pytest.skip("dask is not installed")
    a, b = _rows(local.folder / "study.csv"), _rows(dask.folder / "study.csv")
    assert len(a) == 4 and all(r["status"] == "done" for r in a)
    assert _without_timing(a) == _without_timing(b)


def test_a_rotor_only_study_calibrates_once_and_every_point_uses_that_law(studies):
    spec, local, _ = studies
    upstream = list((local.folder / "upstream").iterdir())
    assert len(upstream) == 1  # no varied key reaches the FEM: one calibration for all
    calibration = mrcal.io.output.read_json(upstream[0] / "calibrate" / "calibration.json")
    for row in local.rows:
        assert row["X1_A_per_T"] == pytest.approx(calibration["X1"], rel=1e-12)
        assert row["X2_A_per_T_m"] == pytest.approx(calibration["X2"], rel=1e-12)


def test_a_study_row_is_the_run_up_of_its_point_computed_directly(studies):
    """An independent path: the library's simulate() of the point's configuration with the
    shared law gives the numbers of the row (same integrator, same inputs: equal to round-off
    of the CSV's 12 digits)."""
    from dynamics import InductionLaw
    from mrcal.studies.table import support_peaks

    spec, local, _ = studies
    row = local.rows[3]
    values = {k: row[k] for k in spec.keys}
    law = InductionLaw(X1=row["X1_A_per_T"], X2=row["X2_A_per_T_m"])
    runs = mrcal.simulate(spec.base.with_values(values), law=law,
                          options=mrcal.SimulateOptions(quick=True))
    high = runs["high"]
    assert row["high.peak_amplitude_m"] == pytest.approx(high.summary["peak_amplitude_m"],
                                                         rel=1e-9)
    peaks = support_peaks(high.columns)
    assert row["high.peak_force_B1_N"] == pytest.approx(peaks["B1"], rel=1e-9)
    assert row["high.peak_force_B2_N"] == pytest.approx(peaks["B2"], rel=1e-9)
    # and the physics the grid shows: more imbalance, larger orbit; more current, smaller
    by = {(r["rotor.eccentricity_um"], r["current.high_A"]): r for r in local.rows}
    assert by[(250, 2.0)]["high.peak_amplitude_m"] > by[(150, 2.0)]["high.peak_amplitude_m"]
    assert by[(250, 2.0)]["high.peak_amplitude_m"] < by[(250, 1.5)]["high.peak_amplitude_m"]


def test_point_folders_hold_what_mrcal_run_writes_for_their_stages(studies):
    spec, local, _ = studies
    for row in local.rows:
        folder = local.folder / "points" / row["point"]
        for name in ("config.toml", "version.json", "run.json", "report.html", "point.json",
                     "campbell/stage.json", "campbell/critical_speeds.json",
                     "simulate/stage.json", "simulate/summary.json", "simulate/case_low.csv"):
            assert (folder / name).is_file(), name
        assert verify(folder) and verify(folder / "simulate")
        point_study = mrcal.Study.from_toml(folder / "config.toml")
        assert point_study.si("rotor")["eccentricity"] == pytest.approx(
            row["rotor.eccentricity_um"] * 1e-6)
    page = (local.folder / "study.html").read_text()
    for row in local.rows:
        assert f"points/{row['point']}/report.html" in page
    assert "data:image/png;base64," in page  # the figures are embedded
    assert (local.folder / "study_map.png").is_file()
    assert (local.folder / "study_pareto.png").is_file()
    assert verify(local.folder)


def test_resume_skips_verified_points_and_reruns_a_damaged_one(studies, tmp_path):
    spec, local, _ = studies
    out = tmp_path / "resumed"
    shutil.copytree(local.folder, out)
    damaged = out / "points" / "p0001" / "simulate" / "summary.json"
    damaged.write_text(damaged.read_text() + " ")
    result = run_study(spec, out, LocalExecutor(1),
                       mrcal.studies.StudyOptions(resume=True))
    before = {r["point"]: r for r in local.rows}
    after = {r["point"]: r for r in result.rows}
    for point in ("p0000", "p0002", "p0003"):  # skipped: their saved rows, wall time and all
        assert after[point] == before[point]
    assert after["p0001"]["wall_time_s"] != before["p0001"]["wall_time_s"]  # it ran again
    assert _without_timing([after["p0001"]]) == _without_timing([before["p0001"]])
    assert verify(out / "points" / "p0001")


def test_a_failing_point_is_recorded_and_the_study_goes_on(tmp_path, cli):
    # an integrator budget of 5 right-hand sides cannot finish a run-up: that point stops
    text = ('[study]\nbase = "base.toml"\nquick = true\ncalibration = "config"\n[vary]\n'
            '"integrator.max_rhs" = [5, 200000]\n')
    path = _write_study(tmp_path / "input", text)
    status, _, err = cli(["study", path, "--out", tmp_path / "out", "--workers", "1", "-q"])
    assert status == 1 and "1 of 2 points failed" in err
    rows = {r["point"]: r for r in _rows(tmp_path / "out" / "study.csv")}
    assert rows["p0000"]["status"] == "failed" and "integrator.max_rhs" in rows["p0000"]["error"]
    assert rows["p0001"]["status"] == "done" and float(rows["p0001"]["low.peak_amplitude_m"]) > 0


BAD_STUDIES = [
    ('[vary]\n"rotor.mass" = [20, 25]\n', "rotor.mass: missing unit"),
    ('[vary]\n"current.high_A" = [2.0, 3.0]\n', "current.high_A: 3 A exceeds"),
    ('[vary]\n"rotor.mass_kg" = {start = 1, stop = 2}\n', "[vary] rotor.mass_kg: a grid range"),
    ('[study]\nquik = true\n[vary]\n"rotor.mass_kg" = [20]\n', "[study] quik: unknown key"),
    ('[study]\nmax_points = 3\n[vary]\n"rotor.mass_kg" = [20, 21]\n"current.high_A" = [1.5, 2]\n',
     "4 points"),
    ('[sample]\nmethod = "lhs"\n[vary]\n"rotor.mass_kg" = {low = 10, high = 30}\n',
     "[sample] n: expected a positive integer"),
    ('[sample]\nmethod = "sobol"\nn = 4\n[vary]\n"rotor.mass_kg" = {low = 10, high = 30}\n',
     "[sample] method: must be one of random, lhs"),
    ('[study]\ncalibration = "config"\n[vary]\n"geometry.clearance_mm" = [2, 3]\n',
     "only the FEM calibration reads it"),
    ("[vary]\n", "[vary]: missing"),
]


@pytest.mark.parametrize("text, message", BAD_STUDIES)
def test_a_bad_study_file_exits_2_with_one_line_naming_the_problem(tmp_path, cli, text,
                                                                   message):
    path = tmp_path / "study.toml"
    path.write_text(text)
    out = tmp_path / "out"
    status, _, err = cli(["study", path, "--out", out, "-q"])
    assert status == 2
    assert err.count("\n") == 1 and message in err, err
    assert not out.exists()  # refused before anything is written


def test_study_has_no_config_option(cli, tmp_path):
    status, _, err = cli(["study", tmp_path / "s.toml", "--config", "x.toml"])
    assert status == 2 and "--config" in err


def test_asking_for_dask_without_it_names_the_install_command(monkeypatch):
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(ConfigError, match=r"pip install 'mrcal-sfd\[dask\]'"):
        executor_from("dask")
    assert "mrcal-sfd[dask]" in DASK_MISSING


def test_grid_ranges_and_samples(tmp_path):
    base = tmp_path / "base.toml"
    base.write_text(BASE)
    grid = tmp_path / "grid.toml"
    grid.write_text('[vary]\n"rotor.mass_kg" = {start = 10, stop = 30, num = 5}\n'
                    '"damper.model" = ["bilinear", "bingham"]\n')
    points = [v for _, v in parse_study_file(grid).points()]
    assert len(points) == 10 and points[0] == {"rotor.mass_kg": 10.0, "damper.model": "bilinear"}
    assert sorted({p["rotor.mass_kg"] for p in points}) == [10.0, 15.0, 20.0, 25.0, 30.0]
    n = 8
    text = (f'[sample]\nmethod = "METHOD"\nn = {n}\nseed = 3\n[vary]\n'
            '"rotor.mass_kg" = {low = 10, high = 30}\n"speed.campbell_points" = {low = 50, high = 70}\n')
    for method in ("lhs", "random"):
        path = tmp_path / f"{method}.toml"
        path.write_text(text.replace("METHOD", method))
        first = [v for _, v in parse_study_file(path).points()]
        assert first == [v for _, v in parse_study_file(path).points()]  # seeded
        mass = np.array([p["rotor.mass_kg"] for p in first])
        assert len(first) == n and np.all((mass >= 10) & (mass < 30))
        assert all(isinstance(p["speed.campbell_points"], int) for p in first)
        if method == "lhs":  # one point in each of the n strata of every axis
            strata = np.floor((mass - 10) / 20 * n).astype(int)
            assert sorted(strata) == list(range(n))


def test_the_schedule_window_reproduces_the_paper_table_and_runs_with_config(tmp_path):
    study = mrcal.Study.default()
    window = ControlWindow.from_study(study)
    assert (window.start_rad_per_s, window.end_rad_per_s, window.high_A, window.low_A) == \
        (140.0, 370.0, 2.0, 1.0)
    assert window.values()["current.control_speeds_rad_per_s"] == \
        list(study.canonical(["current"])["current"]["control_speeds_rad_per_s"])
    path = tmp_path / "schedule.toml"
    path.write_text(dataclasses.replace(window, start_rad_per_s=180.0).fragment())
    loaded = mrcal.Study.from_toml(path).si("current")
    assert loaded["control_speeds"] == (0.0, 180.0, 200.0, 330.0, 370.0, 1000.0)
    assert loaded["control_currents"] == (1.0, 1.0, 2.0, 2.0, 1.0, 1.0)


@dataclasses.dataclass(frozen=True)
class CappedBowl:
    """min (x - 2)^2 + (y - 1)^2 subject to x + y <= 2, with the exact (L1) penalty of the
    schedule objective: weight 10 exceeds the Lagrange multiplier (1), so the penalised
    minimum is the constrained one, (1.5, 0.5), on the cap as the force cap is."""

    names = ("x", "y")
    bounds = ((-4.0, 4.0), (-4.0, 4.0))
    penalty: float = 10.0

    def __call__(self, v):
        x, y = v
        excess = max(0.0, x + y - 2.0)
        return Evaluation((x - 2.0) ** 2 + (y - 1.0) ** 2 + self.penalty * excess,
                          {"status": "done", "excess": excess})


def test_the_optimiser_finds_a_known_constrained_optimum_through_the_executor():
    result = optimize(CappedBowl(), LocalExecutor(2),
                      OptimizeOptions(popsize=15, maxiter=150, seed=1, tol=1e-10))
    # DE converges the population to tol 1e-10 of the values: the position to about 1e-4
    assert result.x == pytest.approx([1.5, 0.5], abs=2e-3)
    assert result.value == pytest.approx(0.5, abs=1e-4)
    assert result.record["status"] == "done"  # records come back from the workers
    assert len(result.history) > 30 and {"x", "y", "objective", "generation"} <= \
        set(result.history[0])
    assert result.converged


def test_the_optimiser_reports_each_generation_and_a_stop_without_convergence(caplog):
    # three generations cannot reach tol 1e-10: the stop is said, the best so far kept
    caplog.set_level("INFO", logger="mrcal")
    result = optimize(CappedBowl(), LocalExecutor(1),
                      OptimizeOptions(popsize=5, maxiter=3, seed=1, tol=1e-10))
    lines = [r.getMessage() for r in caplog.records]
    generations = [line for line in lines if line.startswith("generation ")]
    assert len(generations) == 1 + max(h["generation"] for h in result.history)
    best = min(h["objective"] for h in result.history)
    assert generations[-1].endswith(f"best objective so far {best:.4g}")
    assert not result.converged and "not converged" in repr(result)
    assert any("without converging" in line and "--maxiter" in line for line in lines)


@pytest.mark.slow
def test_the_optimised_schedule_beats_the_hand_choice_on_the_paper_rig(tmp_path, cli):
    """Quick run-ups with the paper's law, a small budget: the best schedule's controlled peak
    is no larger than the hand-chosen one's, at no larger peak force (the hand choice is in
    the first generation and the force cap is its force)."""
    out = tmp_path / "opt"
    status, _, err = cli(["optimize", "--quick", "--calibration", "config", "--popsize", "2",
                          "--maxiter", "2", "--out", out, "-q"])
    assert status == 0, err
    summary = mrcal.io.output.read_json(out / "optimize.json")
    best, reference = summary["best_record"], summary["reference"]
    assert best["peak_amplitude_m"] <= reference["peak_amplitude_m"]
    assert best["peak_force_N"] <= reference["peak_force_N"] * (1 + 1e-9)
    assert mrcal.Study.from_toml(out / "best_schedule.toml")
    assert (out / "best" / "report.html").is_file() and (out / "history.csv").is_file()


SHORT_PROFILE = {"speed.end_time_s": 0.2, "speed.ramp_start_s": 0.0, "speed.ramp_duration_s": 0.2,
                 "outputs.figures": False}


class InProcess:
    """An executor that runs the points one after the other in this process: no interpreter
    to start (most of a tiny study's time on a loaded machine), the same rows."""

    def __enter__(self):
        return self

    def __exit__(self, *error):
        pass

    def completed(self, fn, items):
        for i, item in enumerate(items):
            yield i, fn(item)

    def map(self, fn, items):
        return [fn(item) for item in items]


@pytest.mark.parametrize("profile", [pytest.param(SHORT_PROFILE, id="short profile"),
                                     pytest.param({}, id="as shipped", marks=pytest.mark.slow)])
def test_every_map_of_the_shipped_study_varies(tmp_path, profile):
    # the shipped study on the corners of its grid (2 x 2 of its 3 x 3; the [damper] law
    # instead of the FEM: the keys varied are the rotor's): both maps of the page's case vary
    # and the page states no flat map. By default on the short profile of these tests (the
    # keys act on the case shown), the shipped quick profile (20 s) in the slow run
    from mrcal.studies.figures import flat_maps
    from mrcal.studies.spec import ConfiguredLaw, Grid

    spec = parse_study_file("examples/study.toml")
    corners = Grid({key: [values[0], values[-1]] for key, values in spec.design.axes.items()})
    spec = dataclasses.replace(spec, design=corners, calibration=ConfiguredLaw(),
                               base=spec.base.with_values(profile))
    result = run_study(spec, tmp_path / "out", InProcess())
    assert not result.failed and len(result.rows) == 4
    assert {k for k in spec.keys} == {"current.high_A", "damper.clearance_mm"}
    role = json.loads((result.folder / "study.json").read_text())["figure_case"]
    assert role == "high" and flat_maps(result.rows, role) == []
    assert "Every point gives the same" not in result.page.read_text()
    assert repr(result).startswith("StudyResult(4 points, 0 failed, case high")
    assert result._repr_mimebundle_()["image/png"]   # the Pareto plot, inline in a notebook


def test_a_flat_map_is_found_and_stated_on_the_page(tmp_path):
    # the old shipped study's flaw: a key the case shown ignores gives one colour per map
    from mrcal.studies.figures import flat_maps
    from mrcal.studies.page import write_page

    row = {"status": "done", "controlled.peak_amplitude_m": 3e-4,
           "controlled.peak_force_B1_N": 100.0, "controlled.peak_force_B2_N": 90.0}
    rows = [{**row, "point": f"p{i}", "current.high_A": a} for i, a in enumerate((1.5, 2.0))]
    assert flat_maps(rows, "controlled") == ["peak orbit radius", "peak transmitted force"]
    page = write_page(tmp_path, {}, rows, ["current.high_A"], "controlled", []).read_text()
    assert page.count("Every point gives the same") == 2
    rows[1]["controlled.peak_amplitude_m"] = 2e-4
    assert flat_maps(rows, "controlled") == ["peak transmitted force"]
