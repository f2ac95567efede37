"""The resolved Scenario (mrcal/scenario.py): built once by the schema's builders, read by every
stage; and the three bugs of re-deriving it downstream (issue 23), each with its regression test:
the report's speed range, the realistic rig's fluid caveat, the optimiser's window bounds."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import mrcal
from mrcal.config.schema.dynamics import build_scenario, resolved_scenario
from mrcal.io.output import write_json

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
# a speed table that stops at 250 rad/s: the run-up never reaches the default ramp's 400 rad/s,
# nor the second forward critical speed (453 rad/s)
TABLE_250 = {"speed.profile": "table", "speed.table_times_s": [0.0, 2.0, 3.0],
             "speed.table_speeds_rad_per_s": [50.0, 250.0, 250.0]}


def _units_in_keys(node, path=""):
    """Every numeric leaf of a summary sits under a key with a unit suffix or a pure number's
    name; returns the keys that have neither."""
    pure = {"nodes", "kappa", "rtol", "max_rhs", "turns", "time_scale", "campbell_points"}
    bad = []
    for key, value in node.items():
        if isinstance(value, dict):
            bad += _units_in_keys(value, f"{path}{key}.")
        elif isinstance(value, (int, float, list)) and not isinstance(value, bool) \
                and "_" not in key and key not in pure:
            bad.append(path + key)
    return bad


def test_the_scenario_holds_the_cases_by_role_with_their_labels():
    scenario = build_scenario(mrcal.Study.default().with_values({"current.low_A": 0.5}))
    assert list(scenario.cases) == ["low", "high", "controlled"]
    assert scenario.labels == {"low": "0.5 A", "high": "2 A", "controlled": "controlled"}
    assert scenario.cases["low"].profile.current == 0.5
    assert scenario.levels.low == 0.5 and scenario.levels.high == 2.0
    assert scenario.has_paper_cases and not scenario.can_stick
    assert scenario.speed_range == (50.0, 400.0)
    only = build_scenario(mrcal.Study.default().with_values({"current.cases": "time_table"}))
    assert list(only.cases) == ["time_table"] and not only.has_paper_cases


def test_the_summary_is_json_with_units_in_every_key_and_names_the_objects():
    study = mrcal.Study.from_toml(EXAMPLES / "realistic.toml")
    summary = json.loads(json.dumps(resolved_scenario(study).summary()))
    assert _units_in_keys(summary) == []
    damper = summary["damper"]
    assert damper["yield_stress"]["name"] == "MRF-132DG"
    assert damper["rheology"]["kind"] == "Bingham" and summary["can_stick"] is True
    assert damper["viscosity_Pa_s"] == pytest.approx(0.112)       # the fluid's own, not 0.33
    assert summary["cases"]["low"]["label"].endswith(" A")
    assert summary["rotor"]["mass_kg"] == study.si("rotor")["mass"]


def test_every_built_object_has_a_summary():
    scenario = build_scenario(mrcal.Study.default().with_values({"current.dynamics": "rl"}))
    for obj in (scenario.rotor, scenario.damper, scenario.damper.rheology,
                scenario.damper.yield_stress, scenario.damper.law, scenario.speed,
                scenario.settings, scenario.drive, *scenario.currents.values()):
        summary = obj.summary()
        assert isinstance(summary, dict) and summary, obj
        json.dumps(summary)


def test_simulate_writes_the_scenario_into_summary_json(tmp_path):
    study = mrcal.Study.default().with_values({
        "current.cases": "low", "speed.end_time_s": 0.05, "speed.profile": "constant",
        "outputs.figures": False})
    runs = mrcal.simulate(study)
    runs.save(tmp_path)
    written = json.loads((tmp_path / "summary.json").read_text())
    assert written["scenario"] == json.loads(json.dumps(runs.scenario.summary()))
    assert list(written["cases"]) == ["low"] and (tmp_path / "case_low.csv").exists()


# --------------------------------------------------------------------------- regressions


def test_the_reports_speed_range_is_the_recorded_scenarios(tmp_path):
    """The report reads the speed range from the run's summary.json: a 250 rad/s table passes
    one forward critical speed (198 rad/s), not two as the 50-400 rad/s keys would say."""
    from mrcal.report.page import _finding_blocks, scenario_of_run

    study = mrcal.Study.default().with_values(TABLE_250)
    write_json(tmp_path / "simulate" / "summary.json",
               {"scenario": resolved_scenario(study).summary()})
    write_json(tmp_path / "campbell" / "critical_speeds.json",
               {"forward_rad_per_s": [198.5, 453.4], "backward_rad_per_s": [197.2, 263.6]})
    # the report is handed the default study: only the recorded scenario knows the table
    scenario = scenario_of_run(tmp_path, mrcal.Study.default())
    assert scenario["speed_range_rad_per_s"] == [50.0, 250.0]
    text = " ".join(getattr(b, "text", "") for b in _finding_blocks(tmp_path, scenario, set()))
    assert "1 forward critical speed(s) in the run-up range 50–250 rad/s" in text
    assert "453.4" not in text.split("forward critical speed(s)")[1].split("backward")[0]


def test_the_realistic_fluid_caveat_describes_mrf_132dg_not_k_tau(tmp_path):
    from mrcal.report.page import fluid_caveat

    study = mrcal.Study.from_toml(EXAMPLES / "realistic.toml")
    text = fluid_caveat(resolved_scenario(study).summary())
    assert "MRF-132DG" in text and "k_tau" not in text and "0.112 Pa s" in text
    # the caveat of a study whose fluid.k_tau is changed but not used still names MRF-132DG
    other = study.with_values({"fluid.k_tau_Pa_per_T2": 999.0})
    assert "999" not in fluid_caveat(resolved_scenario(other).summary())


def test_the_optimisers_window_stays_inside_a_speed_table_that_stops_at_250():
    from mrcal.studies.optimize import bound_limits, default_space

    study = mrcal.Study.default().with_values(TABLE_250)
    space = default_space(study)
    assert space.bounds["start_rad_per_s"] == (50.0, 250.0)
    assert space.bounds["end_rad_per_s"] == (50.0, 250.0)
    assert bound_limits(study)["end_rad_per_s"][:2] == (50.0, 250.0)
    with pytest.raises(mrcal.ConfigError, match="--bound end_rad_per_s"):
        default_space(study, overrides={"end_rad_per_s": (100.0, 400.0)})
    # the ramp's own range is unchanged
    assert default_space(mrcal.Study.default()).bounds["end_rad_per_s"] == (50.0, 400.0)


def test_the_damper_takes_a_yield_stress_law_and_no_k_tau():
    import dataclasses

    from dynamics import ShortMRDamper
    from dynamics.film.yield_stress import QuadraticYieldStress

    names = {f.name for f in dataclasses.fields(ShortMRDamper)}
    assert "k_tau" not in names and "yield_stress" in names
    damper = build_scenario(mrcal.Study.default()).damper
    assert damper.yield_stress == QuadraticYieldStress(150.0)
    b = np.array([0.0, 0.5, 1.0])
    assert np.allclose(damper.yield_stress.tau_y(b), 150.0 * b * b)
    assert math.isclose(build_scenario(mrcal.Study.default().with_values(
        {"fluid.yield_stress": "MRF-132DG"})).damper.yield_stress.tau_y(np.array(0.5)), 27.9e3,
        rel_tol=2e-3)  # the published curve's 27.9 kPa at 0.5 T (tests/test_realistic.py)


def test_the_api_resolves_the_scenario_simulate_runs():
    quick = mrcal.SimulateOptions(quick=True)
    scenario = mrcal.resolve_scenario(mrcal.Study.default(), options=quick)
    assert isinstance(scenario, mrcal.Scenario) and scenario.time_scale == 0.25
    assert scenario.end_time == pytest.approx(0.9)
    with pytest.raises(mrcal.ArgumentError, match="study"):
        mrcal.resolve_scenario(None)
