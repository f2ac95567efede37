"""The command line: help, version, configuration display, layering, and bad input (exit 2)."""

import subprocess
import sys
import tomllib

import pytest

from mrcal import __version__
from mrcal.cli import SUBCOMMANDS, main
from mrcal.stages import module_name


def run(argv, capsys):
    status = main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_help_lists_every_subcommand(capsys):
    status, out, _ = run(["--help"], capsys)
    assert status == 0
    for name in (*SUBCOMMANDS, "config"):
        assert name in out


# the options each subcommand adds to the common ones: its help must show them and its purpose
OWN_OPTIONS = {"mesh": ("--quick", "--eccentricity-mm"), "calibrate": ("--quick",),
               "compare": ("--calibration", "--quick"), "campbell": (),
               "simulate": ("--calibration", "--quick"), "run": ("--quick", "--resume"),
               "study": ("--executor", "--workers", "--scheduler", "--resume"),
               "optimize": ("--executor", "--force-cap-N", "--bound", "--maxiter"),
               "bearing": ("--calibration",)}


@pytest.mark.parametrize("name", SUBCOMMANDS)
def test_subcommand_help_states_its_purpose_options_and_units(name, capsys):
    import importlib

    status, out, _ = run([name, "--help"], capsys)
    assert status == 0
    module = importlib.import_module(module_name(name))
    words = " ".join(out.split())
    assert " ".join(module.HELP.split())[:60] in words
    for option in OWN_OPTIONS[name]:
        assert option in out, option
    assert "--set" in out and "--out" in out and "clearance_mm" in out


def test_version(capsys):
    status, out, _ = run(["--version"], capsys)
    assert status == 0 and __version__ in out


def test_config_show_prints_the_complete_defaults(capsys):
    status, out, _ = run(["config", "show"], capsys)
    assert status == 0
    table = tomllib.loads(out)
    for section in ("geometry", "materials", "mesh", "sweep", "fluid", "damper", "rotor",
                    "speed", "current", "integrator", "outputs"):
        assert section in table
    assert table["geometry"]["clearance_mm"] == 2.5
    assert "(assumed)" in out and "(paper)" in out


def test_layering_defaults_file_then_set(tmp_path, capsys):
    study = tmp_path / "study.toml"
    assert main(["config", "write", str(study)]) == 0
    text = study.read_text().replace("clearance_mm = 2.5", "clearance_mm = 3.0")
    text = text.replace("turns = 240", "turns = 300")
    study.write_text(text)
    status, out, _ = run(["config", "show", "--config", str(study),
                          "--set", "geometry.clearance_um=2600"], capsys)
    assert status == 0
    resolved = tomllib.loads(out)["geometry"]
    assert resolved["clearance_mm"] == pytest.approx(2.6)  # --set wins over the file
    assert resolved["turns"] == 300  # the file wins over the default
    assert resolved["shaft_radius_mm"] == 15.0  # untouched default


@pytest.mark.parametrize(
    "argv, words",
    [
        (["config", "show", "--set", "geometry.clearence_mm=2"], ["geometry.clearence_mm", "unknown key"]),
        (["config", "show", "--set", "geometry.clearance_mm=-1"], ["geometry.clearance_mm", "positive"]),
        (["config", "show", "--set", "geometry.clearance_mm=wide"], ["geometry.clearance_mm", "number"]),
        (["config", "show", "--set", "geometry.clearance=2"], ["geometry.clearance", "missing unit"]),
        (["config", "show", "--set", "geometry.clearance_A=2"], ["geometry.clearance_A", "wrong unit"]),
        (["config", "show", "--set", "fluid.viscosity_Pa_s=0"], ["fluid.viscosity_Pa_s", "positive"]),
        (["config", "show", "--set", "sweep.currents_A=[1, -2]"], ["sweep.currents_A", "positive"]),
        (["config", "show", "--config", "/nonexistent/study.toml"], ["--config", "not found"]),
        (["mesh", "--eccentricity-mm", "3.0"], ["eccentricity"]),
    ],
)
def test_bad_input_exits_2_with_one_line(argv, words, tmp_path, capsys):
    status, _, err = run([*argv, "--out", str(tmp_path / "out")] if argv[0] != "config" else argv,
                         capsys)
    assert status == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    for word in words:
        assert word in lines[0]


def test_malformed_toml_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[geometry\nclearance_mm = 2.5\n")
    status, _, err = run(["config", "show", "--config", str(bad)], capsys)
    assert status == 2 and "malformed TOML" in err and len(err.strip().splitlines()) == 1


def test_eccentricity_of_the_sweep_beyond_the_clearance_is_refused(capsys):
    # film_min = 0 would put the extreme position at e = c (contact)
    status, _, err = run(["config", "show", "--set", "sweep.film_min_mm=0"], capsys)
    assert status == 2 and "sweep.film_min_mm" in err


def test_python_dash_m_is_the_same_program():
    done = subprocess.run([sys.executable, "-m", "mrcal", "config", "show", "--set",
                           "geometry.clearance_mm=-1"], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.strip() == "mrcal: error: geometry.clearance_mm: must be positive, got -1"


def test_an_output_folder_that_cannot_be_made_is_an_input_error(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    status, _, err = run(["campbell", "--out", str(blocker)], capsys)
    assert status == 2 and err.startswith("mrcal: error: --out") and "Traceback" not in err
