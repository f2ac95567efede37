"""Cross-field checks of the run-up configuration (mrcal/schema/dynamics.py validate()).

Refusals go through the command line (exit status 2, the key on stderr) before any computation;
the warnings of an extrapolated law or a long damper go through the "mrcal" logger.
"""

import logging

import pytest

from mrcal.cli import main
from mrcal.config.study import Study
from mrcal.config.schema.dynamics import validate


@pytest.mark.parametrize("settings, key", [
    (["current.low_A=2"], "current.high_A"),                         # low must stay below high
    (["current.high_A=0.5"], "current.high_A"),
    (["damper.min_film_um=1000"], "damper.min_film_um"),            # = the 1 mm clearance
    (["damper.clearance_mm=35"], "damper.clearance_mm"),            # = the 35 mm radius
    (["current.low_A=2.5", "current.high_A=3"], "current.low_A"),   # above the coil's 2 A
    (["current.high_A=2.5"], "current.high_A"),
    (["current.control_currents_A=[1, 1, 2.1, 2, 1, 1]"], "current.control_currents_A"),
    (["current.table_currents_A=[1, 3]"], "current.table_currents_A"),
    (["rotor.support_positions_mm=[1]"], "rotor.support_positions_mm"),
    (["rotor.support_positions_mm=[-200, 0, 250]", "rotor.cage_stiffness_N_per_m=[1, 1, 1]"],
     "rotor.support_positions_mm"),
])
def test_refusals_name_the_key(capsys, settings, key):
    argv = ["config", "show", "-q"]
    for setting in settings:
        argv += ["--set", setting]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert key in err and len(err.strip().splitlines()) == 1


def test_a_higher_coil_limit_admits_higher_currents(capsys):
    assert main(["config", "show", "-q", "--set", "geometry.max_current_A=3", "--set",
                 "current.high_A=2.5"]) == 0


@pytest.mark.parametrize("settings, words", [
    (["damper.clearance_mm=0.1", "damper.min_film_um=5"], "extrapolated"),   # below 0.25 mm
    (["damper.clearance_mm=5"], "extrapolated"),                             # above 4.75 mm
    (["damper.length_mm=40"], "short-damper"),                               # L / 2R = 0.57
])
def test_warnings_outside_the_model_assumptions(caplog, settings, words):
    with caplog.at_level(logging.WARNING, logger="mrcal"):
        validate(Study.resolve(None, settings))
    assert words in caplog.text


def test_the_defaults_validate_without_warnings(caplog):
    with caplog.at_level(logging.WARNING, logger="mrcal"):
        validate(Study.defaults())
    assert not caplog.records
