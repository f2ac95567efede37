"""Hostile input and faults against the command line (issue 10): no traceback, no lost or stale
result, no hang, on any input.

Every case runs ``python -m mrcal`` in a subprocess in its own folder (tests/hostile.py), so the
exit status, the streams, a hang (killed at the case's timeout) and the folder left behind are the
ones a user would get. Each refused case asserts:

- the exit status: 2 for an input error, 1 for a stopped computation, 0 for valid input;
- exactly one line on stderr, and no "Traceback" in either stream;
- the folder afterwards: nothing added, removed or rewritten (an existing result folder keeps its
  config.toml and version.json byte for byte and by mtime; a new --out is absent or empty), and no
  temporary file anywhere.

The refused cases are mostly interpreter start-up, so they run a few at a time (one batch per
module); the computing cases use --quick with a shortened run-up and share one finished run.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import pytest


from hostile import (Case, changes, environment, finish, interrupt, leftovers, mrcal,
                     old_result, processes_in, run_batch, selected_cases, snapshot, start,
                     tracebacks)

# a quick run that passes the forward critical speed (198 rad/s) with one case in about 5 s:
# the ramp 1.2 s and end 1.6 s are scaled by 0.25 under --quick (a 0.3 s ramp, 0.4 s run)
SHORT_RUN = ("--quick", "-q", "--set", "current.cases=low", "--set", "speed.ramp_duration_s=1.2",
             "--set", "speed.end_time_s=1.6")
# a run-up of a few milliseconds for the simulate cases that only need files to exist
TINY_SIM = ("--quick", "-q", "--set", "speed.end_time_s=0.05")


# ================================================================ set-up helpers of the cases

def _write(name, data):
    def setup(folder):
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(data, bytes):
            path.write_bytes(data)
        else:
            path.write_text(data)
    return setup


def _calibration(content):
    """A calibration.json with ``content`` (dict, list or raw text) as cal.json."""
    text = content if isinstance(content, str) else json.dumps(content)
    return _write("cal.json", text)


def _both(*setups):
    def setup(folder):
        for one in setups:
            one(folder)
    return setup


def _existing(folder):
    old_result(folder / "out")


def _fifo(folder):
    os.mkfifo(folder / "study.toml")


def _directory(name):
    def setup(folder):
        (folder / name).mkdir()
    return setup


def _file(name):
    return _write(name, "an ordinary file, not a folder\n")


GOOD_CAL = {"X1": 0.32, "X2": 677.0, "X2_per_mm": 0.677,
            "units": {"X1": "A/T", "X2": "A/(T m)"}}


def cal(**changes_):
    content = {**GOOD_CAL, **changes_}
    return {k: v for k, v in content.items() if v is not _DROP}


_DROP = object()


# ================================================================ refused inputs (exit 2)

def refused(id, *args, setup=_existing, words=(), timeout=60.0, status=2):
    return Case(id, tuple(args), status=status, setup=setup, words=tuple(words), timeout=timeout)


HUGE_INT = "1" + "0" * 400  # 10**400: a TOML integer no float can hold

USAGE = [  # argparse: one line, exit 2 (the audit saw 2-3 lines of usage)
    refused("usage-no-subcommand", setup=None),
    refused("usage-unknown-subcommand", "frobnicate", setup=None),
    refused("usage-unknown-option-run", "run", "--bogus", "--out", "out", words=("--bogus",)),
    refused("usage-campbell-has-no-quick", "campbell", "--quick", "--out", "out"),
    refused("usage-bad-float-eccentricity", "mesh", "--eccentricity-mm", "abc", "--out", "out",
            words=("eccentricity",)),
    refused("usage-config-without-action", "config", setup=None),
    refused("usage-config-write-without-file", "config", "write", setup=None),
    refused("usage-set-without-value", "simulate", "--out", "out", "--set"),
    refused("usage-out-without-value", "calibrate", "--out"),
    refused("usage-calibration-without-value", "compare", "--out", "out", "--calibration"),
]

CONFIG_VALUES = [  # bad values: refused before anything is written, naming the key
    refused("show-negative-clearance", "config", "show", "--set", "geometry.clearance_mm=-1",
            setup=None, words=("clearance",)),
    refused("show-float-overflow-set", "config", "show", "--set", "rotor.mass_kg=1e400",
            setup=None, words=("mass_kg",)),
    refused("show-toml-integer-overflow", "config", "show", "--config", "study.toml",
            setup=_write("study.toml", f"[rotor]\nmass_kg = {HUGE_INT}\n"), words=("mass_kg",)),
    refused("simulate-toml-integer-overflow", "simulate", *TINY_SIM, "--out", "out",
            "--config", "study.toml",
            setup=_both(_existing, _write("study.toml", f"[rotor]\nmass_kg = {HUGE_INT}\n")),
            words=("mass_kg",)),
    refused("simulate-float-overflow-set", "simulate", *TINY_SIM, "--out", "out",
            "--set", "rotor.mass_kg=1e400", words=("mass_kg",)),
    refused("campbell-inf-after-unit-conversion", "campbell", "-q", "--out", "out",
            "--set", "speed.omega_end_Hz=1e308", words=("omega_end",)),
    refused("simulate-inf-after-unit-conversion", "simulate", *TINY_SIM, "--out", "out",
            "--set", "speed.omega_end_Hz=1e308", words=("omega_end",)),
    refused("calibrate-subnormal-currents", "calibrate", "--quick", "-q", "--out", "out",
            "--set", "sweep.currents_A=[1e-320]", words=("currents",)),
    refused("calibrate-empty-currents", "calibrate", "--quick", "-q", "--out", "out",
            "--set", "sweep.currents_A=[]", words=("currents",)),
    refused("show-nan-value", "config", "show", "--set", "fluid.viscosity_Pa_s=nan", setup=None,
            words=("viscosity",)),
    refused("show-inf-value", "config", "show", "--set", "rotor.mass_kg=inf", setup=None,
            words=("mass_kg",)),
    refused("show-zero-damper-clearance", "config", "show", "--set", "damper.clearance_mm=0",
            setup=None, words=("clearance",)),
    refused("show-negative-viscosity", "config", "show", "--set", "fluid.viscosity_Pa_s=-0.33",
            setup=None, words=("viscosity",)),
    refused("show-zero-rtol", "config", "show", "--set", "integrator.rtol=0", setup=None,
            words=("rtol",)),
    refused("show-film-range-reversed", "config", "show", "--set", "sweep.film_min_mm=5",
            setup=None, words=("film_m",)),
    refused("show-wrong-type-bool", "config", "show", "--set", "rotor.mass_kg=true", setup=None,
            words=("mass_kg",)),
    refused("show-wrong-unit", "config", "show", "--set", "geometry.clearance_kg=2", setup=None,
            words=("clearance",)),
    refused("show-unknown-key", "config", "show", "--set", "geometry.clearence_mm=2", setup=None,
            words=("clearence",)),
    refused("show-set-without-equals", "config", "show", "--set", "geometry.clearance_mm",
            setup=None),
    refused("show-int-too-many-digits", "config", "show", "--set", "geometry.turns=" + "9" * 5000,
            setup=None, words=("turns",)),
    refused("show-non-utf8-set-value", "config", "show", "--set",
            os.fsdecode(b"geometry.clearance_mm=\xff\xfe"), setup=None, words=("clearance",)),
    refused("show-nested-list", "config", "show", "--set",
            "rotor.support_positions_mm=[[1, 2], [3]]", setup=None, words=("support_positions",)),
    refused("show-support-list-too-short", "config", "show", "--set",
            "rotor.support_positions_mm=[1.0]", setup=None, words=("support_positions",)),
    refused("show-negative-cage-stiffness", "config", "show", "--set",
            "rotor.cage_stiffness_N_per_m=[-1.0, 4e5]", setup=None, words=("cage_stiffness",)),
    refused("show-speed-table-not-increasing", "config", "show", "--set", "speed.profile=table",
            "--set", "speed.table_times_s=[1.0, 0.5]", "--set",
            "speed.table_speeds_rad_per_s=[50.0, 400.0]", setup=None, words=("table_times",)),
    refused("show-speed-table-lengths-differ", "config", "show", "--set", "speed.profile=table",
            "--set", "speed.table_times_s=[0.0, 1.0, 2.0]", "--set",
            "speed.table_speeds_rad_per_s=[50.0, 400.0]", setup=None, words=("table",)),
    refused("show-unknown-profile", "config", "show", "--set", "speed.profile=zigzag",
            setup=None, words=("profile",)),
    refused("show-unknown-integrator", "config", "show", "--set", "integrator.method=EULER",
            setup=None, words=("method",)),
    refused("show-unknown-cases", "config", "show", "--set", "current.cases=bogus", setup=None,
            words=("cases",)),
    refused("show-negative-end-time", "config", "show", "--set", "speed.end_time_s=-1",
            setup=None, words=("end_time",)),
    refused("mesh-eccentricity-beyond-clearance", "mesh", "--quick", "-q", "--out", "out",
            "--eccentricity-mm", "3", words=("eccentricity",)),
    refused("mesh-eccentricity-negative-beyond", "mesh", "--quick", "-q", "--out", "out",
            "--eccentricity-mm", "-2.5", words=("eccentricity",)),
    refused("mesh-eccentricity-nan", "mesh", "--quick", "-q", "--out", "out",
            "--eccentricity-mm", "nan", words=("eccentricity",)),
    refused("mesh-eccentricity-overflow", "mesh", "--quick", "-q", "--out", "out",
            "--eccentricity-mm", "1e400", words=("eccentricity",)),
]

CONFIG_FILES = [  # --config files that are not TOML text of reasonable size
    refused("show-non-utf8-config", "config", "show", "--config", "study.toml",  # Latin-1 slip
            setup=_write("study.toml", "[geometry]\n# r\u00e9sum\u00e9\nclearance_mm = 2.0\n"
                         .encode("latin-1")), words=("study.toml",)),
    refused("mesh-non-utf8-config", "mesh", "--quick", "-q", "--out", "out",
            "--config", "study.toml",
            setup=_both(_existing, _write("study.toml", b"[geometry]\nclearance_mm = 2.0 # \xff\xfe\n")),
            words=("study.toml",)),
    refused("run-non-utf8-config", "run", "--quick", "-q", "--out", "out", "--config", "study.toml",
            setup=_both(_existing, _write("study.toml", b"\xff\xfe[\x00g\x00e\x00o\x00]\x00")),
            words=("study.toml",)),
    refused("show-config-fifo", "config", "show", "--config", "study.toml", setup=_fifo,
            words=("study.toml",), timeout=10),
    refused("run-config-fifo", "run", "--quick", "-q", "--out", "out", "--config", "study.toml",
            setup=_both(_existing, _fifo), words=("study.toml",), timeout=10),
    refused("show-config-dev-zero", "config", "show", "--config", "/dev/zero", setup=None,
            words=("/dev/zero",), timeout=20),
    refused("campbell-config-dev-zero", "campbell", "-q", "--out", "out", "--config", "/dev/zero",
            words=("/dev/zero",), timeout=20),
    refused("show-config-directory", "config", "show", "--config", "study.toml",
            setup=_directory("study.toml"), words=("study.toml",)),
    refused("show-config-missing", "config", "show", "--config", "absent.toml", setup=None,
            words=("absent.toml",)),
    refused("show-config-not-toml", "config", "show", "--config", "study.toml",
            setup=_write("study.toml", "[geometry\nclearance_mm = = 2\n"), words=("study.toml",)),
    refused("show-config-unknown-section", "config", "show", "--config", "study.toml",
            setup=_write("study.toml", "[gearbox]\nteeth = 3\n"), words=("gearbox",)),
    refused("show-config-wrong-value-type", "config", "show", "--config", "study.toml",
            setup=_write("study.toml", '[geometry]\nclearance_mm = "wide"\n'),
            words=("clearance",)),
]

CALIBRATION_FILES = [  # --calibration files: refused, the existing result folder untouched
    refused("simulate-calibration-missing", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "absent.json", words=("--calibration",)),
    refused("simulate-calibration-not-json", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration("{X1: 0.3,")),
            words=("--calibration",)),
    refused("simulate-calibration-json-array", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration([0.32, 677.0])),
            words=("--calibration",)),
    refused("simulate-calibration-without-X1", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration(cal(X1=_DROP))),
            words=("X1",)),
    refused("simulate-calibration-fit-is-a-number", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration(cal(fit=3))),
            words=("fit",)),
    refused("simulate-calibration-sweep-is-a-string", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration(cal(sweep="x"))),
            words=("sweep",)),
    refused("simulate-calibration-X1-string", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration(cal(X1="0.3"))),
            words=("X1",)),
    refused("simulate-calibration-X1-nan", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "cal.json",
            setup=_both(_existing, _calibration('{"X1": NaN, "X2": 677.0}')), words=("X1",)),
    refused("simulate-calibration-directory", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _directory("cal.json")),
            words=("--calibration",)),
    refused("simulate-calibration-dev-zero", "simulate", *TINY_SIM, "--out", "out",
            "--calibration", "/dev/zero", words=("--calibration",), timeout=20),
    refused("compare-calibration-not-json", "compare", "-q", "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration("not json at all")),
            words=("--calibration",)),
    refused("compare-calibration-fit-is-a-number", "compare", "-q", "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration(cal(fit=3))),
            words=("fit",)),
    refused("compare-calibration-without-X1", "compare", "-q", "--out", "out",
            "--calibration", "cal.json", setup=_both(_existing, _calibration(cal(X1=_DROP))),
            words=("X1",)),
]

PLACES = [  # output places that cannot be written
    refused("config-write-onto-directory", "config", "write", "place",
            setup=_directory("place"), words=("place",)),
    refused("config-write-parent-is-a-file", "config", "write", "somefile/x.toml",
            setup=_file("somefile"), words=("somefile",)),
    refused("config-write-existing-file-without-force", "config", "write", "study.toml",
            setup=_write("study.toml", "# my edited study\n[geometry]\nclearance_mm = 2.0\n"),
            words=("study.toml",)),
    refused("mesh-out-is-a-file", "mesh", "--quick", "-q", "--out", "out", setup=_file("out"),
            words=("out",)),
    refused("campbell-out-is-a-file", "campbell", "-q", "--out", "out", setup=_file("out"),
            words=("out",)),
    refused("simulate-out-parent-is-a-file", "simulate", *TINY_SIM, "--out", "somefile/out",
            setup=_file("somefile"), words=("somefile",)),
    refused("run-out-is-a-file", "run", "--quick", "-q", "--out", "out", setup=_file("out"),
            words=("out",)),
    refused("calibrate-out-parent-is-a-file", "calibrate", "--quick", "-q",
            "--out", "somefile/out", setup=_file("somefile"), words=("somefile",)),
]

RUN_STAGE_INPUTS = [  # input errors that only a stage would meet: found before any stage runs
    refused("run-unknown-damper-model", "run", "--quick", "-q", "--out", "out",
            "--set", "damper.model=foo", words=("model",)),
    refused("run-zero-campbell-points", "run", "--quick", "-q", "--out", "out",
            "--set", "speed.campbell_points=0", words=("campbell_points",)),
    refused("run-subnormal-currents", "run", "--quick", "-q", "--out", "out",
            "--set", "sweep.currents_A=[1e-320]", words=("currents",)),
    refused("run-inf-after-unit-conversion", "run", "--quick", "-q", "--out", "out",
            "--set", "speed.omega_end_Hz=1e308", words=("omega_end",)),
    refused("run-new-folder-unknown-damper-model", "run", "--quick", "-q", "--out", "fresh",
            "--set", "damper.model=foo", setup=None, words=("model",)),
    refused("run-default-folder-zero-campbell-points", "run", "--quick", "-q",
            "--set", "speed.campbell_points=0", setup=None, words=("campbell_points",)),
]

# sizes with no upper bound: refused at once, with the estimate and how to raise the limit
SIZE_WORDS = ("limit",)
SIZES = [
    refused("mesh-resolution-1e6", "mesh", "-q", "--out", "out", "--set", "mesh.resolution=1e6",
            words=("resolution", *SIZE_WORDS), timeout=20),
    refused("mesh-size-1e-6-mm", "mesh", "-q", "--out", "out", "--set", "mesh.size_mm=1e-6",
            words=("size_mm", *SIZE_WORDS), timeout=20),
    refused("calibrate-resolution-1e6", "calibrate", "-q", "--out", "out",
            "--set", "mesh.resolution=1e6", words=("resolution", *SIZE_WORDS), timeout=20),
    refused("run-resolution-1e6", "run", "-q", "--out", "out", "--set", "mesh.resolution=1e6",
            words=("resolution", *SIZE_WORDS), timeout=20),
    refused("campbell-points-1e9", "campbell", "-q", "--out", "out",
            "--set", "speed.campbell_points=1000000000", words=("campbell_points", *SIZE_WORDS),
            timeout=20),
    refused("run-campbell-points-1e9", "run", "--quick", "-q", "--out", "out",
            "--set", "speed.campbell_points=1000000000", words=("campbell_points", *SIZE_WORDS),
            timeout=20),
    refused("calibrate-quick-positions-100000", "calibrate", "--quick", "-q", "--out", "out",
            "--set", "sweep.quick_positions=100000", words=("quick_positions", *SIZE_WORDS),
            timeout=20),
    refused("calibrate-positions-1e7", "calibrate", "-q", "--out", "out",
            "--set", "sweep.positions=10000000", words=("positions", *SIZE_WORDS), timeout=20),
    refused("campbell-dpi-100000", "campbell", "-q", "--out", "out", "--set", "outputs.dpi=100000",
            words=("dpi", *SIZE_WORDS), timeout=20),
    refused("mesh-dpi-100000", "mesh", "--quick", "-q", "--out", "out",
            "--set", "outputs.dpi=100000", words=("dpi", *SIZE_WORDS), timeout=20),
    refused("simulate-record-interval-1e-9-ms", "simulate", "--quick", "-q", "--out", "out",
            "--set", "integrator.record_interval_ms=1e-9", words=("record_interval", *SIZE_WORDS),
            timeout=20),
    refused("mesh-film-layers-1e6", "mesh", "--quick", "-q", "--out", "out",
            "--set", "mesh.film_layers=1000000", words=("film_layers", *SIZE_WORDS), timeout=20),
]

# ---------------------------------------------------------------- issue 22: the newer surfaces

def _table_law(**changes_):
    """A valid calibration.json with a tabulated law (the linear circuit B = I / (X1 + X2 h)
    on 5 films x 3 currents), then ``changes_`` applied: ``name=value`` replaces a top-level
    entry, ``table_<entry>=value`` an entry of the table."""
    films = [0.25e-3 + k * 1.125e-3 for k in range(5)]
    currents = [0.5, 1.0, 2.0]
    table = {"film_thickness_m": films, "current_A": currents,
             "B_T": [[i / (0.33 + 677.0 * h) for h in films] for i in currents],
             "B_per_A_at_zero_current_T_per_A": [1.0 / (0.33 + 677.0 * h) for h in films]}
    record = {**GOOD_CAL, "tabulated_law": table,
              "sweep": {"film_thickness_range_m": [films[0], films[-1]]}}
    for name, value in changes_.items():
        if name.startswith("table_"):
            table[name[len("table_"):]] = value(table) if callable(value) else value
        else:
            record[name] = value
    return record


def _scaled_B(factor):
    return lambda table: [[b * factor for b in row] for row in table["B_T"]]


def _string_current(table):
    return ["0.5", *table["current_A"][1:]]


TAMPERED_LAWS = [  # class 5: every field of a tabulated law checked by the loader
    refused(f"simulate-table-{name}", "simulate", *TINY_SIM, "--out", "out", "--calibration",
            "cal.json", setup=_both(_existing, _calibration(_table_law(**change))),
            words=("--calibration", *words))
    for name, change, words in [
        ("current-string", {"table_current_A": _string_current}, ("current_A",)),
        ("B-times-1e300", {"table_B_T": _scaled_B(1e300)}, ("B_T",)),
        ("X1-negative", {"X1": -1.0}, ("X1",)),
        ("B-negative", {"table_B_T": _scaled_B(-1.0)}, ("B_T",)),
        ("B-boolean", {"table_B_T": [[True] * 5] * 3}, ("B_T",)),
        ("B-ragged", {"table_B_T": lambda t: [row[:4] for row in t["B_T"]]}, ("B_T",)),
        ("B-null", {"table_B_T": lambda t: [[None, *row[1:]] for row in t["B_T"]]}, ("B_T",)),
        ("films-decreasing", {"table_film_thickness_m": lambda t: t["film_thickness_m"][::-1]},
         ("film_thickness",)),
        ("currents-not-increasing", {"table_current_A": [0.5, 0.5, 2.0]}, ("current_A",)),
        ("B-not-rising-with-current", {"table_B_T": lambda t: t["B_T"][::-1]}, ("B_T",)),
        ("permeance-missing", {"table_B_per_A_at_zero_current_T_per_A": None}, ("B_per_A",)),
        ("table-is-a-list", {"tabulated_law": [1, 2]}, ("tabulated_law",)),
        ("film-range-reversed", {"sweep": {"film_thickness_range_m": [4e-3, 1e-3]}},
         ("film_thickness_range",)),
    ]
]


def _study_file(text, name="study.toml"):
    return _both(_existing, _write(name, text))


STUDY_CAL = '[study]\nquick = true\ncalibration = "cal.json"\n[vary]\n"rotor.mass_kg" = [20, 21]\n'
STUDY_CONFIG = '[study]\nquick = true\ncalibration = "config"\n[vary]\n"rotor.mass_kg" = [20, 21]\n'
STUDY_INPUTS = [  # class 3: everything a study or an optimisation needs, before the first file
    refused("study-calibration-truncated", "study", "study.toml", "-q", "--out", "out",
            setup=_both(_study_file(STUDY_CAL), _calibration('{"X1": 0.32, "X2": 6')),
            words=("calibration",)),
    refused("study-calibration-tampered-table", "study", "study.toml", "-q", "--out", "out",
            setup=_both(_study_file(STUDY_CAL),
                        _calibration(_table_law(table_B_T=_scaled_B(1e300)))), words=("B_T",)),
    refused("study-calibration-X1-string", "study", "study.toml", "-q", "--out", "out",
            setup=_both(_study_file(STUDY_CAL), _calibration(cal(X1="0.3"))), words=("X1",)),
    refused("study-range-num-1e9", "study", "study.toml", "-q", "--out", "out", timeout=20,
            setup=_study_file('[vary]\n"rotor.mass_kg" = {start = 10, stop = 30, '
                              'num = 1000000000}\n'), words=("num", "max_points")),
    refused("study-range-product-too-large", "study", "study.toml", "-q", "--out", "out",
            setup=_study_file('[vary]\n"rotor.mass_kg" = {start = 10, stop = 30, num = 1500}'
                              '\n"rotor.eccentricity_um" = {start = 100, stop = 300, '
                              'num = 1500}\n'), words=("max_points",), timeout=20),
    refused("study-sample-n-1e12", "study", "study.toml", "-q", "--out", "out", timeout=20,
            setup=_study_file('[sample]\nn = 1000000000000\n[vary]\n'
                              '"rotor.mass_kg" = {low = 10, high = 30}\n'),
            words=("max_points",)),
    refused("study-point-cross-key", "study", "study.toml", "-q", "--out", "out",
            setup=_study_file(STUDY_CONFIG.replace('"rotor.mass_kg" = [20, 21]',
                                                   '"current.low_A" = [1.0, 2.5]')),
            words=("low_A",)),
    refused("optimize-popsize-100000", "optimize", "--quick", "-q", "--calibration", "config",
            "--out", "out", "--popsize", "100000", words=("--popsize", "limit")),
    refused("optimize-maxiter-huge", "optimize", "--quick", "-q", "--calibration", "config",
            "--out", "out", "--maxiter", "1000000", words=("--maxiter", "limit")),
    refused("optimize-high-above-max-current", "optimize", "--quick", "-q", "--calibration",
            "config", "--out", "out", "--bound", "high_A=1.5:3", words=("--bound", "high_A",
                                                                        "max_current")),
    refused("optimize-low-negative", "optimize", "--quick", "-q", "--calibration", "config",
            "--out", "out", "--bound", "low_A=-1:0.5", words=("--bound", "low_A")),
    refused("optimize-speed-beyond-profile", "optimize", "--quick", "-q", "--calibration",
            "config", "--out", "out", "--bound", "end_rad_per_s=200:5000",
            words=("--bound", "end_rad_per_s")),
    refused("optimize-bounds-exclude-own-schedule", "optimize", "--quick", "-q",
            "--calibration", "config", "--out", "out", "--bound", "high_A=1.5:1.9",
            words=("--bound",)),
    refused("optimize-calibration-tampered", "optimize", "--quick", "-q", "--calibration",
            "cal.json", "--out", "out",
            setup=_both(_existing, _calibration(_table_law(X1=-1.0))), words=("X1",)),
    refused("optimize-max-evaluations-zero", "optimize", "--quick", "-q", "--calibration",
            "config", "--out", "out", "--max-evaluations", "0", words=("--max-evaluations",)),
]

DASK = [  # class 4: the --scheduler address, checked and connected before anything is written
    refused(f"study-scheduler-{name}", "study", "study.toml", "-q", "--out", "out",
            "--executor", "dask", "--scheduler", address, setup=_study_file(STUDY_CONFIG),
            words=("--scheduler",), timeout=30)
    for name, address in [("garbage", "garbage"), ("no-port", "tcp://127.0.0.1"),
                          ("port-too-large", "tcp://127.0.0.1:99999"),
                          ("refused-port", "tcp://127.0.0.1:1"),
                          ("unknown-host", "tcp://no-such-host.invalid:8786"),
                          ("empty", ""), ("scheme-only", "tcp://")]
] + [
    refused("optimize-scheduler-garbage", "optimize", "--quick", "-q", "--calibration",
            "config", "--out", "out", "--executor", "dask", "--scheduler", "not an address",
            words=("--scheduler",), timeout=30),
    refused("optimize-scheduler-refused", "optimize", "--quick", "-q", "--calibration",
            "config", "--out", "out", "--executor", "dask", "--scheduler", "127.0.0.1:1",
            words=("--scheduler",), timeout=30),
    refused("study-scheduler-with-local", "study", "study.toml", "-q", "--out", "out",
            "--scheduler", "tcp://127.0.0.1:1", setup=_study_file(STUDY_CONFIG),
            words=("--scheduler",)),
]

TARGETS = [  # class 7: every target path checked before the first write
    refused("run-out-child-mesh-is-a-file", "run", "--quick", "-q", "--out", "out",
            setup=_both(_existing, _file("out/mesh")), words=("mesh",)),
    refused("run-out-child-simulate-is-a-file", "run", "--quick", "-q", "--out", "out",
            setup=_both(_existing, _file("out/simulate")), words=("simulate",)),
    refused("simulate-out-empty", "simulate", *TINY_SIM, "--out", "", setup=_existing,
            words=("--out",)),
    refused("run-out-empty", "run", "--quick", "-q", "--out", "", setup=_existing,
            words=("--out",)),
    refused("study-out-empty", "study", "study.toml", "-q", "--out", "",
            setup=_study_file(STUDY_CONFIG), words=("--out",)),
    refused("simulate-config-toml-is-a-folder", "simulate", *TINY_SIM, "--out", "out",
            setup=lambda folder: (folder / "out" / "version.json").mkdir(parents=True),
            words=("version.json",)),
    refused("campbell-out-parent-is-a-file", "campbell", "-q", "--out", "f/g/h",
            setup=_file("f"), words=("f",)),
]

SANITY = [  # class 8: physical sanity as a validation rule, before anything runs
    refused(f"{command}-{key.replace('.', '-')}-{value}", command, *args, "--out", "out",
            "--set", f"{key}={value}", words=(key.partition(".")[2],))
    for command, args in (("run", ("--quick", "-q")),)
    for key, value in [("speed.campbell_max_speed_rad_per_s", "1e308"),
                       ("geometry.air_margin_m", "1e308"),
                       ("rotor.cage_stiffness_N_per_m", "[0, 0]"),
                       ("speed.omega_end_rpm", "1e308"),
                       ("rotor.mass_kg", "1e300"), ("damper.radius_m", "1e200"),
                       ("rotor.eccentricity_m", "1e100"), ("speed.end_time_s", "1e300"),
                       ("fluid.viscosity_Pa_s", "1e200"), ("geometry.max_current_A", "1e30"),
                       ("speed.table_speeds_rad_per_s", "[50, 1e300]")]
] + [
    refused("simulate-table-speed-1e300", "simulate", *TINY_SIM, "--out", "out", "--set",
            "speed.profile=table", "--set", "speed.table_speeds_rad_per_s=[50, 1e300]",
            words=("table_speeds",)),
    refused("campbell-max-speed-1e308-rpm", "campbell", "-q", "--out", "out", "--set",
            "speed.campbell_max_speed_rpm=1e308", words=("campbell_max_speed",)),
    refused("study-point-beyond-sanity", "study", "study.toml", "-q", "--out", "out",
            setup=_study_file(STUDY_CONFIG.replace("[20, 21]", "[20, 1e300]")),
            words=("mass_kg",)),
]

SURPRISES = [  # class 9: refused where the result would be wrong
    refused("simulate-nonlinear-without-calibration", "simulate", *TINY_SIM, "--out", "out",
            "--config", str(Path(__file__).resolve().parents[1] / "examples" / "realistic.toml"),
            words=("--calibration", "nonlinear")),
    refused("simulate-nonlinear-set-without-calibration", "simulate", *TINY_SIM, "--out", "out",
            "--set", "materials.model=nonlinear", words=("--calibration",)),
]

NEW_SURFACES = TAMPERED_LAWS + STUDY_INPUTS + DASK + TARGETS + SANITY + SURPRISES

REFUSED = (USAGE + CONFIG_VALUES + CONFIG_FILES + CALIBRATION_FILES + PLACES + RUN_STAGE_INPUTS
           + SIZES + NEW_SURFACES)


# the hostile inputs of the new surfaces: a representative of each group runs by default, the
# rest with -m slow (each case is mostly an interpreter start-up)
_DEFAULT_NEW = {"simulate-table-current-string", "simulate-table-B-times-1e300",
                "simulate-table-X1-negative", "study-calibration-truncated",
                "study-range-num-1e9", "optimize-popsize-100000",
                "optimize-high-above-max-current", "study-scheduler-garbage",
                "study-scheduler-refused-port", "run-out-child-mesh-is-a-file",
                "simulate-out-empty", "run-speed-campbell_max_speed_rad_per_s-1e308",
                "run-rotor-cage_stiffness_N_per_m-[0, 0]",
                "simulate-nonlinear-without-calibration"}


# of the earlier groups (the subcommand a case runs), the first few of each run by default and
# the rest with -m slow, so that the default suite stays near five minutes on two cores
_DEFAULT_PER_GROUP = 4


def _runs_by_default(case, seen):
    if case in NEW_SURFACES:
        return case.id in _DEFAULT_NEW
    group = case.id.split("-")[0]
    seen[group] = seen.get(group, 0) + 1
    return seen[group] <= _DEFAULT_PER_GROUP


def _marked(cases):
    seen = {}
    return [case if _runs_by_default(case, seen)
            else pytest.param(case, marks=pytest.mark.slow) for case in cases]


@pytest.fixture(scope="module")
def refused_runs(request, tmp_path_factory):
    cases = selected_cases(request, REFUSED, "refused_runs")
    return run_batch(cases, lambda name: tmp_path_factory.mktemp(name[:40]))


@pytest.mark.parametrize("case", _marked(REFUSED), ids=lambda case: case.id)
def test_hostile_input_is_refused_with_one_line_and_nothing_written(case, refused_runs):
    ran = refused_runs[case.id]
    outcome = ran.outcome
    assert outcome.status is not None, f"hang (killed after {case.timeout} s)\n{outcome.describe()}"
    assert not tracebacks(outcome), outcome.describe()
    assert outcome.status == case.status, outcome.describe()
    assert len(outcome.err_lines) == 1, outcome.describe()
    line = outcome.err_lines[0].lower()
    for word in case.words:
        assert word.lower() in line, f"{word!r} not in {line!r}"
    if "limit" in case.words:  # a size refusal states the estimate, a number
        assert any(ch.isdigit() for ch in line.split(":", 1)[-1]), line
    assert changes(ran.before, ran.after) == [], "the refused command wrote in its folder"
    assert leftovers(ran.folder) == []


def test_there_are_at_least_sixty_hostile_cases():
    assert len({case.id for case in REFUSED}) == len(REFUSED) >= 60
    commands = {case.args[0] for case in REFUSED if case.args}
    assert {"config", "mesh", "calibrate", "compare", "campbell", "simulate", "run"} <= commands


# ================================================================ valid inputs (exit 0)

def _unexplained_nulls(value, where="summary"):
    """Paths of null values that sit in an object without a reason (a key naming 'reason')."""
    found = []
    if isinstance(value, dict):
        has_reason = any("reason" in str(k).lower() and v for k, v in value.items())
        for k, v in value.items():
            if v is None and not has_reason:
                found.append(f"{where}.{k}")
            found += _unexplained_nulls(v, f"{where}.{k}")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            if v is None:
                found.append(f"{where}[{i}]")
            found += _unexplained_nulls(v, f"{where}[{i}]")
    return found


def _complete_simulation(expected_cases):
    def check(folder, outcome):
        out = folder / "out"
        summary = json.loads((out / "summary.json").read_text())
        problems = []
        cases = summary.get("cases", {})
        if len(cases) != expected_cases:
            problems.append(f"{len(cases)} cases in summary.json, not {expected_cases}")
        for name in cases:
            csv = out / f"case_{name}.csv"
            if not csv.is_file() or len(csv.read_text().splitlines()) < 2:
                problems.append(f"{csv.name} missing or without samples")
        problems += [f"null without a reason: {p}" for p in _unexplained_nulls(summary)]
        if not list(out.glob("*.png")):
            problems.append("no figure written")
        return problems
    return check


def valid(id, *args, cases=3, timeout=120.0):
    return Case(id, ("simulate", *args, "--out", "out"), status=0, timeout=timeout,
                check=_complete_simulation(cases))


VALID = [
    valid("zero-imbalance", "--quick", "-q", "--set", "rotor.eccentricity_um=0",
          "--set", "speed.end_time_s=1.6", "--set", "speed.ramp_duration_s=1.2"),
    valid("constant-zero-speed", "--quick", "-q", "--set", "speed.profile=constant",
          "--set", "speed.omega_start_rad_per_s=0", "--set", "speed.end_time_s=0.2"),
    valid("very-short-end-time", "--quick", "-q", "--set", "speed.end_time_s=0.001"),
    valid("record-interval-longer-than-run", "--quick", "-q", "--set", "speed.end_time_s=0.05",
          "--set", "integrator.record_interval_ms=100"),
    valid("end-time-before-ramp", "--quick", "-q", "--set", "speed.end_time_s=0.2",
          "--set", "current.cases=low", cases=1),
    valid("zero-current-case", "--quick", "-q", "--set", "current.low_A=0",
          "--set", "current.cases=low", "--set", "speed.end_time_s=0.2", cases=1),
]


@pytest.fixture(scope="module")
def valid_runs(request, tmp_path_factory):
    cases = selected_cases(request, VALID, "valid_runs")
    return run_batch(cases, lambda name: tmp_path_factory.mktemp(name), workers=2)


def _assert_clean_success(outcome):
    assert outcome.status is not None, f"hang\n{outcome.describe()}"
    assert not tracebacks(outcome), outcome.describe()
    assert outcome.status == 0, outcome.describe()
    # with -q only warnings may reach stderr
    assert all("error" not in line.lower() for line in outcome.err_lines), outcome.describe()


@pytest.mark.parametrize("case", VALID, ids=lambda case: case.id)
def test_valid_simulation_exits_0_with_a_complete_summary(case, valid_runs):
    ran = valid_runs[case.id]
    _assert_clean_success(ran.outcome)
    assert case.check(ran.folder, ran.outcome) == []
    assert leftovers(ran.folder) == []


@pytest.mark.slow
@pytest.mark.parametrize("args", [
    ("--quick", "-q", "--set", "rotor.eccentricity_um=0"),  # the audit's command, whole quick run
    # a 9 s ramp: the cases record different numbers of samples (Integration._record drift)
    ("--quick", "-q", "--set", "speed.ramp_duration_s=9", "--set", "speed.end_time_s=9.6"),
    ("-q", "--set", "speed.ramp_duration_s=9", "--set", "speed.end_time_s=9.6"),
], ids=["zero-imbalance-full", "ramp-9s-quick", "ramp-9s"])
def test_slow_valid_simulation_exits_0_with_a_complete_summary(args, tmp_path):
    outcome = mrcal(("simulate", *args, "--out", "out"), tmp_path, timeout=900)
    _assert_clean_success(outcome)
    assert _complete_simulation(3)(tmp_path, outcome) == []
    assert leftovers(tmp_path) == []


# ================================================================ the whole run

@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """One finished SHORT_RUN folder (read-only: copy it before changing anything)."""
    folder = tmp_path_factory.mktemp("short")
    outcome = mrcal(("run", *SHORT_RUN, "--out", "run"), folder, timeout=180)
    assert outcome.status == 0 and not tracebacks(outcome), outcome.describe()
    return folder / "run"


def _copy(run, tmp_path, name="run"):
    target = tmp_path / name
    shutil.copytree(run, target)  # copy2 keeps mtimes: an untouched file keeps its snapshot
    return target


def _key_numbers(run):
    """X1, X2 and the peaks of every case: the numbers a resumed run must reproduce."""
    calibration = json.loads((run / "calibrate" / "calibration.json").read_text())
    summary = json.loads((run / "simulate" / "summary.json").read_text())
    peaks = {name: (case["peak_amplitude_m"], case["peak_transmitted_force_N"])
             for name, case in summary["cases"].items()}
    return calibration["X1"], calibration["X2"], peaks


def _assert_same_numbers(run, reference):
    x1, x2, peaks = _key_numbers(run)
    rx1, rx2, rpeaks = _key_numbers(reference)
    # the chain is deterministic (same mesh, same solver, same tolerances): a resumed run must
    # give the clean run's numbers to round-off, 1e-9 relative
    assert x1 == pytest.approx(rx1, rel=1e-9) and x2 == pytest.approx(rx2, rel=1e-9)
    assert peaks.keys() == rpeaks.keys()
    for name in peaks:
        assert peaks[name] == pytest.approx(rpeaks[name], rel=1e-9), name


def _assert_complete_run(run):
    for name in ("report.html", "report.md", "run.json"):
        assert (run / name).is_file(), name
    record = json.loads((run / "run.json").read_text())
    assert all(stage["status"] == "done" for stage in record["stages"].values()), record
    assert record.get("not_run", []) == []
    assert leftovers(run) == []


# all three cases, ending (0.05 s under --quick) before the ramp starts
BEFORE_THE_RAMP = ("--set", "current.cases=paper", "--set", "speed.end_time_s=0.2")


def test_a_finding_that_cannot_be_assessed_is_reported_and_resume_exits_0(short_run, tmp_path):
    # the run-up ends (0.05 s) before the ramp, so no critical speed is passed: the finding about
    # passing it cannot be assessed, and the report must say so instead of crashing
    run = _copy(short_run, tmp_path)
    outcome = mrcal(("run", *SHORT_RUN, *BEFORE_THE_RAMP, "--resume", "--out", "run"), tmp_path,
                    timeout=180)
    _assert_clean_success(outcome)
    _assert_complete_run(run)
    assert "cannot be assessed" in (run / "report.md").read_text()
    again = mrcal(("run", *SHORT_RUN, *BEFORE_THE_RAMP, "--resume", "--out", "run"), tmp_path,
                  timeout=180)
    _assert_clean_success(again)
    _assert_complete_run(run)


@pytest.mark.slow
def test_the_audit_low_current_run_writes_its_report_and_resumes(tmp_path):
    outcome = mrcal(("run", "--quick", "-q", "--set", "current.low_A=0.9", "--out", "run"),
                    tmp_path, timeout=300)
    _assert_clean_success(outcome)
    run = tmp_path / "run"
    _assert_complete_run(run)
    report = (run / "report.md").read_text()
    if "cannot be assessed" not in report:  # every finding assessed: then none may be missing
        assert "None" not in report
    again = mrcal(("run", "--quick", "-q", "--set", "current.low_A=0.9", "--resume",
                   "--out", "run"), tmp_path, timeout=300)
    _assert_clean_success(again)
    _assert_complete_run(run)


# ---------------------------------------------------------------- stale results

@pytest.mark.parametrize("lost_record", [False, True], ids=["with-stage-json", "stage-json-lost"])
def test_a_failed_run_report_shows_no_result_of_the_previous_run(short_run, tmp_path,
                                                                 lost_record):
    run = _copy(short_run, tmp_path)
    if lost_record:  # an attempt killed before it wrote its record: the old files stay
        (run / "simulate" / "stage.json").unlink()
    old_summary = json.loads((run / "simulate" / "summary.json").read_text())
    old_peak = old_summary["cases"]["low"]["peak_amplitude_m"]
    # a budget of 50 right-hand sides stops the run-up: a stopped computation, exit 1
    outcome = mrcal(("run", *SHORT_RUN, "--set", "integrator.max_rhs=50", "--resume",
                     "--out", "run"), tmp_path, timeout=180)
    assert not tracebacks(outcome), outcome.describe()
    assert outcome.status == 1, outcome.describe()
    assert len(outcome.err_lines) == 1, outcome.describe()
    report = (run / "report.md").read_text()
    assert f"{old_peak * 1e6:.1f}" not in report, "the old run-up's peak orbit is reported"
    summary = run / "simulate" / "summary.json"
    if summary.exists():  # a partial result may be kept, but it must be the new one
        assert json.loads(summary.read_text()) != old_summary
    assert json.loads((run / "run.json").read_text())["stages"]["simulate"]["status"] != "done"
    assert leftovers(run) == []


@pytest.mark.parametrize("args", [
    ("--set", "damper.model=foo"),
    ("--set", "speed.campbell_points=0"),
    ("--set", "rotor.mass_kg=1e400"),
], ids=["bad-model", "zero-campbell-points", "overflow"])
def test_a_refused_run_leaves_a_finished_run_folder_untouched(short_run, tmp_path, args):
    run = _copy(short_run, tmp_path)
    before = snapshot(run)
    outcome = mrcal(("run", *SHORT_RUN, *args, "--out", "run"), tmp_path, timeout=60)
    assert not tracebacks(outcome) and outcome.status == 2, outcome.describe()
    assert len(outcome.err_lines) == 1, outcome.describe()
    assert changes(before, snapshot(run)) == []


def test_a_refused_compare_leaves_a_finished_run_folder_untouched(short_run, tmp_path):
    run = _copy(short_run, tmp_path)
    (tmp_path / "cal.json").write_text(json.dumps(cal(fit=3)))
    before = snapshot(run)
    outcome = mrcal(("compare", "-q", "--calibration", "cal.json", "--out", "run/compare"),
                    tmp_path, timeout=60)
    assert not tracebacks(outcome) and outcome.status == 2, outcome.describe()
    assert changes(before, snapshot(run)) == []


def test_a_standalone_simulate_leaves_no_file_of_an_earlier_simulate(tmp_path):
    first = mrcal(("simulate", *TINY_SIM, "--set", "current.cases=paper", "--out", "out"),
                  tmp_path, timeout=120)
    _assert_clean_success(first)
    assert (tmp_path / "out" / "case_high.csv").exists()
    second = mrcal(("simulate", *TINY_SIM, "--set", "current.cases=low", "--out", "out"),
                   tmp_path, timeout=120)
    _assert_clean_success(second)
    names = {p.name for p in (tmp_path / "out").iterdir()}
    assert "case_low.csv" in names
    assert not names & {"case_high.csv", "case_controlled.csv", "displacement_high.png",
                        "displacement_controlled.png"}, sorted(names)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert list(summary["cases"]) == ["low"]


@pytest.mark.slow  # long: a faster test of the same class runs by default
def test_a_standalone_mesh_leaves_no_file_of_an_earlier_calibrate(tmp_path):
    first = mrcal(("calibrate", "--quick", "-q", "--set", "sweep.quick_positions=2",
                   "--out", "out"), tmp_path, timeout=120)
    _assert_clean_success(first)
    second = mrcal(("mesh", "--quick", "-q", "--out", "out"), tmp_path, timeout=120)
    _assert_clean_success(second)
    names = {p.name for p in (tmp_path / "out").iterdir()}
    assert "mesh.json" in names
    assert not names & {"calibration.json", "induction.csv"}, sorted(names)


def _wait_for(predicate, seconds):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return False


@pytest.mark.slow  # long: a faster test of the same class runs by default
def test_sigterm_leaves_no_temporary_file_and_resume_completes(short_run, tmp_path):
    process = start(("run", *SHORT_RUN, "--out", "run"), tmp_path)
    time.sleep(2.0)
    interrupt(process, signal.SIGTERM)
    stopped = finish(process, timeout=30)
    assert stopped.status is not None, "SIGTERM did not stop the run"
    assert not tracebacks(stopped), stopped.describe()
    assert leftovers(tmp_path) == []
    resumed = mrcal(("run", *SHORT_RUN, "--resume", "--out", "run"), tmp_path, timeout=180)
    _assert_clean_success(resumed)
    _assert_complete_run(tmp_path / "run")
    _assert_same_numbers(tmp_path / "run", short_run)


# ---------------------------------------------------------------- resume after tampering

def _delete(rel):
    def tamper(run):
        (run / rel).unlink()
    return tamper


def _truncate(rel, keep=0.5):
    def tamper(run):
        path = run / rel
        data = path.read_bytes()
        path.write_bytes(data[:int(len(data) * keep)])
    return tamper


def _overwrite(rel, text):
    def tamper(run):
        (run / rel).write_text(text)
    return tamper


TAMPERS = {
    "deleted-case-csv": _delete("simulate/case_low.csv"),
    "truncated-calibration-json": _truncate("calibrate/calibration.json"),
    "truncated-induction-csv": _truncate("calibrate/induction.csv", keep=0.6),
    "malformed-summary-json": _overwrite("simulate/summary.json", '{"cases": {"low": '),
    "summary-json-of-wrong-shape": _overwrite("simulate/summary.json", '[1, 2, 3]\n'),
    "deleted-critical-speeds": _delete("campbell/critical_speeds.json"),
    "truncated-mesh-json": _truncate("mesh/mesh.json"),
    "malformed-stage-json": _overwrite("simulate/stage.json", "[]"),
    "emptied-campbell-csv": _overwrite("campbell/campbell.csv", ""),
    "malformed-run-json": _overwrite("run.json", "{"),
}


def _valid_run_files(run):
    """Every JSON parses to an object and every CSV has a header and equal-length rows."""
    problems = []
    for path in run.rglob("*.json"):
        try:
            if not isinstance(json.loads(path.read_text()), dict):
                problems.append(f"{path.name}: not a JSON object")
        except ValueError as error:
            problems.append(f"{path.name}: {error}")
    for path in run.rglob("*.csv"):
        rows = [line.split(",") for line in path.read_text().splitlines()]
        if len(rows) < 2 or len({len(row) for row in rows}) != 1:
            problems.append(f"{path.name}: empty or ragged")
    return problems


@pytest.fixture(scope="module")
def tampered_runs(request, short_run, tmp_path_factory):
    """Each tampered copy of the short run resumed (two at a time)."""
    names = [name for name in TAMPERS
             if any(getattr(item, "callspec", None) and item.callspec.params.get("tamper") == name
                    for item in request.session.items)]

    def setup_for(name):
        def setup(folder):
            TAMPERS[name](_copy(short_run, folder))
        return setup

    cases = [Case(name, ("run", *SHORT_RUN, "--resume", "--out", "run"), status=0,
                  setup=setup_for(name), timeout=180) for name in names]
    return run_batch(cases, lambda name: tmp_path_factory.mktemp(name), workers=2)


@pytest.mark.parametrize("tamper", list(TAMPERS))
def test_resume_reruns_what_was_damaged(tamper, tampered_runs, short_run):
    ran = tampered_runs[tamper]
    _assert_clean_success(ran.outcome)
    run = ran.folder / "run"
    _assert_complete_run(run)
    assert _valid_run_files(run) == []
    for rel, state in snapshot(short_run).items():  # every file of the clean run is back
        if state[0] == "file":
            assert (run / rel).exists(), rel
    _assert_same_numbers(run, short_run)


# ---------------------------------------------------------------- two runs, one folder

@pytest.mark.slow  # long: a faster test of the same class runs by default
def test_a_second_run_into_a_busy_folder_is_refused(tmp_path):
    # three cases keep the first run busy for a few seconds more than the second's start-up
    first = start(("run", *SHORT_RUN, "--set", "current.cases=paper", "--out", "run"), tmp_path)
    began = time.perf_counter()
    assert _wait_for(lambda: (tmp_path / "run").exists(), 30), "the first run made no folder"
    time.sleep(0.5)
    assert first.poll() is None, "the first run ended before the second one started"
    second = mrcal(("run", *SHORT_RUN, "--out", "run"), tmp_path, timeout=60)
    done = finish(first, timeout=180, started=began)
    assert not tracebacks(second), second.describe()
    assert second.status in (1, 2), second.describe()
    assert len(second.err_lines) == 1, second.describe()
    assert str(first.pid) in second.err_lines[0], "the message does not name the owner's pid"
    _assert_clean_success(done)
    _assert_complete_run(tmp_path / "run")


@pytest.mark.slow  # long: a faster test of the same class runs by default
def test_a_stale_lock_of_a_killed_run_does_not_block(tmp_path):
    killed = start(("run", *SHORT_RUN, "--out", "run"), tmp_path)
    assert _wait_for(lambda: (tmp_path / "run").exists(), 30)
    time.sleep(1.0)
    killed.kill()  # SIGKILL: no clean-up at all, whatever lock it holds is left behind
    finish(killed, timeout=30)
    fresh = mrcal(("run", *SHORT_RUN, "--out", "run"), tmp_path, timeout=180)
    _assert_clean_success(fresh)
    _assert_complete_run(tmp_path / "run")


@pytest.mark.slow  # long: a faster test of the same class runs by default
def test_a_stale_lock_of_a_killed_run_does_not_block_resume(tmp_path):
    killed = start(("run", *SHORT_RUN, "--out", "run"), tmp_path)
    assert _wait_for(lambda: (tmp_path / "run").exists(), 30)
    time.sleep(2.0)
    killed.kill()
    finish(killed, timeout=30)
    resumed = mrcal(("run", *SHORT_RUN, "--resume", "--out", "run"), tmp_path, timeout=180)
    _assert_clean_success(resumed)
    _assert_complete_run(tmp_path / "run")


# ---------------------------------------------------------------- interrupts

@pytest.mark.parametrize("delay_s", [0.15, 0.4, 0.7])
def test_ctrl_c_during_start_up_is_one_line_without_traceback(delay_s, tmp_path):
    old_result(tmp_path / "out")
    before = snapshot(tmp_path / "out")
    process = start(("run", *SHORT_RUN, "--out", "out"), tmp_path)
    time.sleep(delay_s)
    interrupt(process)
    outcome = finish(process, timeout=60)
    assert outcome.status is not None, "hang after Ctrl-C"
    assert not tracebacks(outcome), outcome.describe()
    if outcome.status != 0:  # the interrupt arrived before the run finished
        # 1 or 130 with one line; or killed by the signal itself (-2) before the interpreter
        # could handle it, which prints nothing
        assert outcome.status in (1, 130, -signal.SIGINT), outcome.describe()
        if outcome.status != -signal.SIGINT:
            assert len(outcome.err_lines) == 1, outcome.describe()
        else:
            assert outcome.err_lines == [], outcome.describe()
    assert leftovers(tmp_path) == []
    if delay_s <= 0.4:  # stopped in start-up: nothing of the old folder may be rewritten yet
        assert changes(before, snapshot(tmp_path / "out")) == [] or outcome.status == 0


def _console_script():
    """The code pip writes into the ``mrcal`` console script, for the entry point that
    pyproject.toml names (the same as an installed script, without needing the install)."""
    import tomllib

    target = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())
    module, function = target["project"]["scripts"]["mrcal"].split(":")
    return f"import sys\nfrom {module} import {function}\nsys.exit({function}())"


@pytest.mark.parametrize("delay_s", [0.12, 0.25, 0.4])
def test_ctrl_c_while_the_console_script_loads_is_one_line(delay_s, tmp_path):
    """The console script, not only ``python -m mrcal``, ends a signal during its imports with
    130 and one line (a script whose handlers came only with main() printed a traceback)."""
    process = subprocess.Popen([sys.executable, "-c", _console_script(), "run", *SHORT_RUN,
                                "--out", "out"], cwd=tmp_path, env=environment(),
                               stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    time.sleep(delay_s)
    interrupt(process)
    outcome = finish(process, timeout=60)
    if "init_import_site" in outcome.err:  # CPython itself was still starting: not mrcal's
        return
    assert not tracebacks(outcome), outcome.describe()
    # a short run lasts seconds: the signal always comes before its end
    assert outcome.status in (130, -signal.SIGINT), outcome.describe()
    assert len(outcome.err_lines) <= 1 and leftovers(tmp_path) == [], outcome.describe()


STAGE_NAMES = ("mesh", "calibrate", "compare", "campbell", "simulate")


def _interrupt_at_stage(stage, folder):
    """Start a run (logging on), send SIGINT as soon as ``stage`` starts; the stopped Outcome."""
    args = [a for a in SHORT_RUN if a != "-q"]
    process = start(("run", *args, "--out", "run"), folder)
    began = time.perf_counter()
    lines = []
    for line in process.stderr:  # the run logs "[k/5] <stage> ..." as each stage starts
        lines.append(line)
        if f"] {stage} ..." in line or f"] {stage}:" in line:
            break
    interrupt(process)
    outcome = finish(process, timeout=120, started=began)
    outcome.err = "".join(lines) + outcome.err
    return outcome


@pytest.mark.slow
@pytest.mark.parametrize("stage", STAGE_NAMES)
def test_interrupt_at_each_stage_then_resume_gives_the_clean_numbers(stage, short_run, tmp_path):
    stopped = _interrupt_at_stage(stage, tmp_path)
    assert stopped.status is not None and not tracebacks(stopped), stopped.describe()
    assert stopped.status in (0, 1, 130), stopped.describe()
    assert leftovers(tmp_path) == []
    resumed = mrcal(("run", *SHORT_RUN, "--resume", "--out", "run"), tmp_path, timeout=180)
    _assert_clean_success(resumed)
    _assert_complete_run(tmp_path / "run")
    assert _valid_run_files(tmp_path / "run") == []
    _assert_same_numbers(tmp_path / "run", short_run)


def test_interrupt_during_simulate_then_resume_gives_the_clean_numbers(short_run, tmp_path):
    stopped = _interrupt_at_stage("simulate", tmp_path)
    assert stopped.status is not None and not tracebacks(stopped), stopped.describe()
    assert leftovers(tmp_path) == []
    resumed = mrcal(("run", *SHORT_RUN, "--resume", "--out", "run"), tmp_path, timeout=180)
    _assert_clean_success(resumed)
    _assert_same_numbers(tmp_path / "run", short_run)


# ---------------------------------------------------------------- a full disk

@pytest.fixture
def small_disk(tmp_path):
    """A 300 kB tmpfs (skipped where mounting is not allowed); unmounted afterwards."""
    mount_point = tmp_path / "disk"
    mount_point.mkdir()
    tried = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=300k", "tmpfs", str(mount_point)],
                           capture_output=True, text=True)
    if tried.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {tried.stderr.strip()}")
    yield mount_point
    subprocess.run(["umount", "-l", str(mount_point)], capture_output=True)


def _fill(folder):
    """Fill the disk of ``folder`` to the last byte."""
    try:
        with open(folder / "filler", "wb") as handle:
            while True:
                handle.write(b"\0" * 4096)
                handle.flush()
    except OSError:  # ENOSPC: the disk is full
        pass


def _assert_refused_on_a_full_disk(outcome, folder):
    assert outcome.status is not None, outcome.describe()
    assert not tracebacks(outcome), outcome.describe()
    assert outcome.status in (1, 2), outcome.describe()
    assert len(outcome.err_lines) == 1, outcome.describe()
    assert leftovers(folder) == []


def test_a_run_onto_a_full_disk_stops_with_one_line(small_disk, tmp_path):
    outcome = mrcal(("run", *SHORT_RUN, "--out", str(small_disk / "run")), tmp_path, timeout=120)
    _assert_refused_on_a_full_disk(outcome, small_disk)


def test_config_write_onto_a_full_disk_leaves_nothing(small_disk, tmp_path):
    _fill(small_disk)
    outcome = mrcal(("config", "write", str(small_disk / "study.toml")), tmp_path, timeout=60)
    _assert_refused_on_a_full_disk(outcome, small_disk)
    assert outcome.status == 2, outcome.describe()
    assert not (small_disk / "study.toml").exists()


def test_a_simulate_onto_a_full_disk_keeps_the_earlier_result(small_disk, tmp_path):
    old_result(small_disk / "out")
    before = snapshot(small_disk / "out")
    _fill(small_disk)
    outcome = mrcal(("simulate", *TINY_SIM, "--out", str(small_disk / "out")), tmp_path,
                    timeout=120)
    _assert_refused_on_a_full_disk(outcome, small_disk)
    after = snapshot(small_disk / "out")
    # a full disk found before writing keeps the old folder whole (config.toml, version.json)
    assert {"config.toml", "version.json"} <= after.keys()
    assert after["config.toml"] == before["config.toml"]
    assert after["version.json"] == before["version.json"]


# ================================================================ issue 22: tests by class

# ---------------------------------------------------------------- class 6: the Python API

def _api_misuse():
    import numpy as np

    import mrcal

    study = mrcal.Study.default()
    return {
        "with_values(None)": (lambda: study.with_values(None), "values"),
        "with_values('a=b')": (lambda: study.with_values("a=b"), "values"),
        "with_values([...])": (lambda: study.with_values([("rotor.mass_kg", 3)]), "values"),
        "with_values({1: 2})": (lambda: study.with_values({1: 2}), "values"),
        "with_values low above high": (lambda: study.with_values(
            {"current.low_A": 2, "current.high_A": 1}), "current.high_A"),
        "with_values beyond sanity": (lambda: study.with_values(
            {"speed.omega_end_rpm": 1e308}), "omega_end"),
        "simulate(None)": (lambda: mrcal.simulate(None), "study"),
        "simulate('study.toml')": (lambda: mrcal.simulate("study.toml"), "study"),
        "simulate(S, options={...})": (lambda: mrcal.simulate(study, options={"quick": True}),
                                       "options"),
        "simulate(S, law=3)": (lambda: mrcal.simulate(study, law=3), "law"),
        "simulate(S, bogus=1)": (lambda: mrcal.simulate(study, bogus=1), "bogus"),
        "campbell({...})": (lambda: mrcal.campbell({"rotor.mass_kg": 20}), "study"),
        "calibrate(S, SimulateOptions())": (lambda: mrcal.calibrate(
            study, mrcal.SimulateOptions()), "options"),
        "mesh(S, CalibrateOptions())": (lambda: mrcal.mesh(study, mrcal.CalibrateOptions()),
                                        "options"),
        "run(S, '')": (lambda: mrcal.run(study, ""), "out"),
        "run(S, None)": (lambda: mrcal.run(study, None), "out"),
        "compare(3)": (lambda: mrcal.compare(3), "calibration"),
        "optimize(None, ...)": (lambda: mrcal.optimize(None, mrcal.LocalExecutor(1)),
                                "objective"),
        "run_study(None, ...)": (lambda: mrcal.run_study(None, "out", mrcal.LocalExecutor(1)),
                                 "spec"),
        "LocalExecutor(0)": (lambda: mrcal.LocalExecutor(0), "--workers"),
        "OptimizeOptions(popsize=np.int64(0))": (lambda: mrcal.OptimizeOptions(popsize=0),
                                                 "popsize"),
        "compare({})": (lambda: mrcal.compare({}), "X1"),
        "compare({X1: text})": (lambda: mrcal.compare({"X1": "a", "X2": 3.0}), "X1"),
        "Study.from_toml(None)": (lambda: mrcal.Study.from_toml(None), "path"),
        "default_space(None)": (lambda: mrcal.default_space(None), "study"),
        "ScheduleObjective(None, None)": (lambda: mrcal.ScheduleObjective(None, None), "base"),
        "mesh(S, MeshOptions(eccentricity='a'))": (lambda: mrcal.mesh(
            study, mrcal.MeshOptions(eccentricity="a")), "eccentricity"),
        "LocalExecutor(np.int64(2)) accepted": (lambda: mrcal.LocalExecutor(np.int64(2)), None),
        "OptimizeOptions(popsize=np.int64(3)) accepted": (
            lambda: mrcal.OptimizeOptions(popsize=np.int64(3)), None),
        "with_values np.int64 accepted": (lambda: study.with_values(
            {"rotor.mass_kg": np.int64(25), "current.high_A": np.float32(1.5)}), None),
    }


@pytest.mark.parametrize("name", list(_api_misuse()))
def test_api_misuse_raises_a_value_or_type_error_naming_the_argument(name):
    import mrcal

    call, word = _api_misuse()[name]
    if word is None:  # accepted like the plain Python number
        result = call()
        if isinstance(result, mrcal.Study):
            assert result.si("rotor")["mass"] == 25.0
        return
    with pytest.raises((ValueError, TypeError)) as raised:
        call()
    assert not isinstance(raised.value, AttributeError)
    assert word in str(raised.value), str(raised.value)


def test_a_save_onto_an_output_name_that_is_a_folder_leaves_no_partial_file(tmp_path):
    import mrcal

    study = mrcal.Study.default().with_values({"outputs.figures": False})
    result = mrcal.campbell(study.with_values({"speed.campbell_points": 11}))
    (tmp_path / "out" / "campbell.csv").mkdir(parents=True)
    with pytest.raises(OSError):
        result.save(tmp_path / "out")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["campbell.csv"]
    with pytest.raises(ValueError, match="folder"):
        result.save("")


# ---------------------------------------------------------------- class 2: locks of a tree

def _foreign_lock(folder, pid):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / ".mrcal.lock").write_text(f"{pid}\n")


def test_a_lock_of_pid_1_of_an_older_format_is_stale(tmp_path):
    # pid 1 is alive but is no mrcal run (init, or the container's entry point)
    _foreign_lock(tmp_path / "out", 1)
    outcome = mrcal(("campbell", "-q", "--set", "speed.campbell_points=11", "--set",
                     "outputs.figures=false", "--out", "out"), tmp_path, timeout=60)
    _assert_clean_success(outcome)
    assert not (tmp_path / "out" / ".mrcal.lock").exists()


@pytest.mark.slow
def test_a_lock_whose_pid_started_later_is_stale(tmp_path):
    # the pid of this test's process, but a start time of another process: a reused pid
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / ".mrcal.lock").write_text(json.dumps(
        {"pid": os.getpid(), "start": 1, "boot": None, "host": os.uname().nodename,
         "since_ns": 0}))
    outcome = mrcal(("campbell", "-q", "--set", "speed.campbell_points=11", "--set",
                     "outputs.figures=false", "--out", "out"), tmp_path, timeout=60)
    _assert_clean_success(outcome)


@pytest.mark.parametrize("first, second", [
    ("run", "simulate"),  # a parent busy: its child refused
    pytest.param("simulate", "run", marks=pytest.mark.slow),  # a child busy: its parent refused
], ids=["parent-then-child", "child-then-parent"])
def test_a_busy_tree_refuses_a_parent_or_a_child(first, second, tmp_path):
    folders = {"run": "X", "simulate": "X/simulate"}
    busy = start((first, *SHORT_RUN, "--set", "current.cases=paper", "--out", folders[first]),
                 tmp_path)
    assert _wait_for(lambda: (tmp_path / folders[first] / ".mrcal.lock").exists(), 60)
    other = mrcal((second, *SHORT_RUN, "--out", folders[second]), tmp_path, timeout=60)
    busy.kill()
    finish(busy, timeout=30)
    assert not tracebacks(other), other.describe()
    assert other.status == 2, other.describe()
    assert len(other.err_lines) == 1 and str(busy.pid) in other.err_lines[0], other.describe()


@pytest.mark.slow
def test_a_simultaneous_start_on_one_tree_lets_at_most_one_run(tmp_path):
    args = ("campbell", "-q", "--set", "speed.campbell_points=2001", "--set",
            "outputs.figures=false")
    runs = [start((*args, "--out", out), tmp_path) for out in ("X", "X/a", "X/a/b", "X")]
    outcomes = [finish(p, timeout=120) for p in runs]
    for outcome in outcomes:
        assert outcome.status in (0, 2) and not tracebacks(outcome), outcome.describe()
    # every refusal names the lock; at most one command wrote at a time: a refused one wrote
    # nothing, so if two succeeded, they ran one after the other (never both at once)
    refused = [o for o in outcomes if o.status == 2]
    assert all("in use" in o.err_lines[0] for o in refused), [o.err for o in refused]
    assert refused, "four commands on one tree all succeeded at once"


# ---------------------------------------------------------------- class 1: signals

STUDY_TOML = ('[study]\nquick = true\ncalibration = "config"\n[vary]\n'
              '"rotor.eccentricity_um" = [150, 200, 250, 300]\n')
INTERRUPTED = {
    "study": ("study", "study.toml", "-q", "--workers", "2", "--out", "out"),
    "optimize": ("optimize", "--quick", "-q", "--calibration", "config", "--workers", "2",
                 "--popsize", "2", "--maxiter", "2", "--out", "out"),
}


def _assert_interrupted(outcome, sig):
    assert outcome.status is not None, f"hang after {sig!r}\n{outcome.describe()}"
    if "init_import_site" in outcome.err:
        # the signal came while CPython itself was starting (importing site, before the first
        # line of mrcal): the interpreter reports that, not mrcal; nothing was written
        return
    assert not tracebacks(outcome), outcome.describe()
    assert "Exception ignored" not in outcome.err, outcome.describe()
    if outcome.status == 0:  # finished before the signal arrived
        return
    assert outcome.status in (130 if sig == signal.SIGINT else 143, -sig), outcome.describe()
    assert len(outcome.err_lines) <= 1, outcome.describe()


def _signal_at(command, delay_s, sig, tmp_path):
    (tmp_path / "study.toml").write_text(STUDY_TOML)
    process = start(INTERRUPTED[command], tmp_path)
    time.sleep(delay_s)
    interrupt(process, sig)
    outcome = finish(process, timeout=60)
    _assert_interrupted(outcome, sig)
    assert leftovers(tmp_path) == []
    assert _wait_for(lambda: not processes_in(tmp_path), 5), "pool workers left running"
    return outcome


@pytest.mark.parametrize("command, delay_s, sig", [
    ("study", 0.02, signal.SIGTERM),  # imports
    ("study", 4.0, signal.SIGINT),  # pool start-up and the points
    ("optimize", 5.0, signal.SIGTERM),  # the generations on the pool
], ids=["study-imports-term", "study-pool-int", "optimize-pool-term"])
def test_a_signal_ends_study_and_optimize_with_130_or_143(command, delay_s, sig, tmp_path):
    _signal_at(command, delay_s, sig, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["int", "term"])
@pytest.mark.parametrize("delay_s", [0.01, 0.1, 0.3, 0.8, 1.5, 2.5, 3.5, 5.0, 7.0, 10.0])
@pytest.mark.parametrize("command", list(INTERRUPTED))
def test_a_signal_at_any_moment_of_study_and_optimize(command, delay_s, sig, tmp_path):
    _signal_at(command, delay_s, sig, tmp_path)


def _signal_after_line(args, text, delay_s, sig, folder):
    """Start ``mrcal *args`` (logging on), send ``sig`` ``delay_s`` after the first stderr line
    holding ``text``; the Outcome (stderr whole)."""
    process = start(args, folder)
    began = time.perf_counter()
    lines = []
    for line in process.stderr:
        lines.append(line)
        if text in line:
            break
    time.sleep(delay_s)
    interrupt(process, sig)
    signalled = time.perf_counter()
    outcome = finish(process, timeout=60, started=began)
    outcome.err = "".join(lines) + outcome.err
    outcome.after_signal_s = time.perf_counter() - signalled
    return outcome, process


# the run of the example, with the nonlinear magnetics whose sweep runs on a pool
NONLINEAR_CALIBRATE = ("run", *[a for a in SHORT_RUN if a != "-q"], "--set",
                       "materials.model=nonlinear", "--set", "outputs.figures=false", "--out",
                       "run")


@pytest.mark.parametrize("delay_s, sig", [
    (0.05, signal.SIGINT), pytest.param(1.5, signal.SIGTERM, marks=pytest.mark.slow)],
    ids=["int-pool-start", "term-sweep"])
def test_a_signal_while_the_sweep_pool_starts_or_runs_is_not_lost(delay_s, sig, tmp_path):
    # the nonlinear sweep runs its chains on a pool of two processes
    outcome, process = _signal_after_line(NONLINEAR_CALIBRATE, "] calibrate ...", delay_s, sig,
                                          tmp_path)
    assert outcome.status == (130 if sig == signal.SIGINT else 143), outcome.describe()
    _assert_the_pool_stopped_whole(outcome, tmp_path)


def _assert_the_pool_stopped_whole(outcome, tmp_path):
    """One clean last line, soon, whole files and no worker left, of a stopped sweep."""
    assert not tracebacks(outcome) and "Exception ignored" not in outcome.err, \
        outcome.describe()
    if outcome.status:  # logging is on: the progress lines, then the one line of the stop
        assert outcome.err_lines[-1].startswith("mrcal: interrupted"), outcome.describe()
        # the workers are killed, not waited on: a chain of the sweep lasts many seconds; 5 s
        # leaves room for a loaded machine
        assert outcome.after_signal_s < 5.0, outcome.describe()
    assert leftovers(tmp_path) == []
    assert _wait_for(lambda: not processes_in(tmp_path), 5), "pool workers left running"


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["int", "term"])
@pytest.mark.parametrize("delay_s", [0.0, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0])
def test_a_signal_at_any_moment_of_the_sweep_pool(delay_s, sig, tmp_path):
    outcome, _ = _signal_after_line(NONLINEAR_CALIBRATE, "] calibrate ...", delay_s, sig, tmp_path)
    assert outcome.status in (0, 130 if sig == signal.SIGINT else 143), outcome.describe()
    _assert_the_pool_stopped_whole(outcome, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["int", "term"])
def test_an_optimisation_interrupted_after_its_generations_does_not_claim_it_stopped(sig,
                                                                                     tmp_path):
    """The generations are over and the best schedule's report is running (its Campbell line)
    when the signal comes: the optimiser's "stopped ... without converging" was said already,
    a second line beside the interrupt's, and a claim the stopped command did not keep."""
    args = [a for a in INTERRUPTED["optimize"] if a != "-q"]
    outcome, _ = _signal_after_line(args, "forward critical speeds", 0.0, sig, tmp_path)
    assert outcome.status == (130 if sig == signal.SIGINT else 143), outcome.describe()
    assert "without converging" not in outcome.err, outcome.describe()
    assert outcome.err_lines[-1].startswith("mrcal: interrupted"), outcome.describe()
    assert "generation 2:" in outcome.err, outcome.describe()  # the signal came after them
    assert leftovers(tmp_path) == []
    assert _wait_for(lambda: not processes_in(tmp_path), 5), "pool workers left running"


# ---------------------------------------------------------------- class 4: Dask addresses

@pytest.mark.parametrize("text", ["garbage", "", "tcp://", "tcp://host", "host:0",
                                  "host:65536", "tcp://host:port", "udp://host:8786",
                                  "tcp://ho st:8786", "tcp://host:8786/path", ":8786",
                                  "tcp://-host:8786", None, 8786])
def test_a_scheduler_address_of_the_wrong_form_is_refused_naming_the_option(text):
    from mrcal.studies.executors import scheduler_address

    with pytest.raises(ValueError, match="--scheduler"):
        scheduler_address(text)


@pytest.mark.parametrize("text, address", [
    ("tcp://10.0.0.5:8786", "tcp://10.0.0.5:8786"), ("10.0.0.5:8786", "tcp://10.0.0.5:8786"),
    ("tls://sched.example.org:8786", "tls://sched.example.org:8786"),
    ("tcp://[::1]:8786", "tcp://[::1]:8786")])
def test_a_scheduler_address_of_the_right_form_is_accepted(text, address):
    from mrcal.studies.executors import scheduler_address

    assert scheduler_address(text)[0] == address


def test_a_refused_scheduler_port_is_reported_at_once_without_writing(tmp_path):
    from mrcal.studies.executors import CONNECT_TIMEOUT_S, executor_from

    began = time.perf_counter()
    with pytest.raises(ValueError, match="--scheduler .*refused"):
        executor_from("dask", scheduler="tcp://127.0.0.1:1")
    assert time.perf_counter() - began < CONNECT_TIMEOUT_S  # refused at once, not timed out


def test_an_output_folder_the_dask_workers_do_not_see_is_refused(tmp_path):
    pytest.importorskip("dask.distributed")
    from mrcal.studies.executors import DaskExecutor

    with DaskExecutor(workers=1, processes=False) as executor:
        executor.check_folder(tmp_path)  # seen: no error
        with pytest.raises(ValueError, match="--out .*not visible"):
            executor.check_folder(tmp_path / "elsewhere")


def test_a_relative_out_reaches_the_workers_as_an_absolute_path(tmp_path, monkeypatch):
    import mrcal
    from mrcal.studies.spec import parse_study_file

    monkeypatch.chdir(tmp_path)
    (tmp_path / "study.toml").write_text(STUDY_TOML.replace("[150, 200, 250, 300]", "[150]"))
    spec = parse_study_file("study.toml", ["speed.end_time_s=0.02"])
    seen = []

    class Recording(mrcal.LocalExecutor):
        def check_folder(self, folder):
            seen.append(folder)

    mrcal.run_study(spec, "rel/out", Recording(1))
    assert seen == [tmp_path / "rel" / "out"] and seen[0].is_absolute()


# ---------------------------------------------------------------- class 9: told, not silent

def _warnings_of(argv, capfd):
    from mrcal.cli import main

    status = main([str(a) for a in argv])
    return status, [line for line in capfd.readouterr().err.splitlines() if line.strip()]


def test_a_quantity_given_in_two_units_is_one_warning(tmp_path, capfd):
    (tmp_path / "s.toml").write_text("[rotor]\nmass_kg = 20\n")
    status, lines = _warnings_of(["config", "show", "--config", tmp_path / "s.toml", "--set",
                                  "rotor.mass_g=21000"], capfd)
    assert status == 0 and len(lines) == 1, lines
    assert "mass_kg" in lines[0] and "mass_g" in lines[0]
    # the same unit twice is an ordinary override: no warning
    status, lines = _warnings_of(["config", "show", "--config", tmp_path / "s.toml", "--set",
                                  "rotor.mass_kg=21"], capfd)
    assert status == 0 and lines == [], lines


@pytest.mark.parametrize("keys", [
    ["materials.steel_curve=aisi_1010"],
    ["materials.fluid_curve=table", "materials.fluid_table_H_A_per_m=[0, 1e3, 1e4, 1e5, 1e6]",
     "materials.fluid_table_B_T=[0, 0.01, 0.1, 0.6, 1.5]"]], ids=["steel-curve", "fluid-table"])
def test_a_bh_curve_under_the_linear_model_is_one_warning(keys, capfd):
    status, lines = _warnings_of(["config", "show", *[a for k in keys for a in ("--set", k)]],
                                 capfd)
    assert status == 0 and len(lines) == 1 and "materials.model" in lines[0], lines


def test_a_clearance_outside_the_calibration_files_films_is_one_warning(tmp_path, capfd):
    # films of 1.5 to 4 mm calibrated; the damper's default clearance 1 mm (inside the configured
    # sweep, so the configuration's own warning stays silent)
    (tmp_path / "cal.json").write_text(json.dumps(_table_law(
        sweep={"film_thickness_range_m": [1.5e-3, 4e-3]})))
    argv = ["simulate", *TINY_SIM, "--set", "current.cases=low", "--set",
            "outputs.figures=false", "--calibration", tmp_path / "cal.json", "--out",
            tmp_path / "out"]
    status, lines = _warnings_of(argv, capfd)
    assert status == 0, lines
    assert len(lines) == 1 and "calibration file" in lines[0], lines
    status, lines = _warnings_of([*argv, "--set", "damper.clearance_mm=2"], capfd)
    assert status == 0 and lines == [], lines


_LOCKER = """
import json, sys, time
from mrcal.io.folder import locked
folder, at = sys.argv[1], float(sys.argv[2])
while time.time() < at:
    pass
try:
    with locked(folder):
        began = time.time()
        time.sleep(0.4)
        print(json.dumps({"folder": folder, "held": [began, time.time()]}))
except ValueError as error:
    print(json.dumps({"folder": folder, "refused": str(error)}))
"""


@pytest.mark.parametrize("stale", [False, pytest.param(True, marks=pytest.mark.slow)],
                         ids=["fresh", "over-a-stale-lock"])
def test_locks_taken_at_the_same_instant_on_one_tree_never_overlap(stale, tmp_path):
    folders = ["X", "X/a", "X", "X/a/b", "X", "X/a"]
    (tmp_path / "X").mkdir()
    if stale:  # a lock of a dead process: several commands take it over at once
        dead = subprocess.Popen([sys.executable, "-c", "pass"])
        dead.wait()
        _foreign_lock(tmp_path / "X", dead.pid)
    at = time.time() + 3.0  # every process is past its imports by then
    processes = [subprocess.Popen([sys.executable, "-c", _LOCKER, f, str(at)], cwd=tmp_path,
                                  env=environment(), stdout=subprocess.PIPE, text=True)
                 for f in folders]
    results = [json.loads(p.communicate(timeout=60)[0]) for p in processes]
    held = sorted(r["held"] for r in results if "held" in r)
    assert held, results
    for (_, end), (begin, _) in zip(held, held[1:]):
        assert begin >= end, f"two commands held the tree at once: {results}"
    assert all("in use" in r["refused"] for r in results if "refused" in r), results
    assert leftovers(tmp_path) == [] and not list(tmp_path.rglob(".mrcal.lock*"))


@pytest.mark.slow
@pytest.mark.parametrize("delay_s", [1.0, 4.0, 8.0, 12.0])
def test_a_signal_ends_a_dask_study_and_its_local_cluster(delay_s, tmp_path):
    pytest.importorskip("dask.distributed")
    (tmp_path / "study.toml").write_text(STUDY_TOML)
    process = start(("study", "study.toml", "-q", "--executor", "dask", "--workers", "2",
                     "--out", "out"), tmp_path)
    time.sleep(delay_s)
    interrupt(process, signal.SIGINT)
    outcome = finish(process, timeout=60)
    _assert_interrupted(outcome, signal.SIGINT)
    # the cluster's processes are closed with a bounded timeout (5 s each)
    assert _wait_for(lambda: not processes_in(tmp_path), 15), "Dask workers left running"


def test_a_signal_swallowed_by_a_callback_prints_no_traceback():
    """A signal raised inside a callback that swallows it (importlib's module-lock weakref
    while the command line loads: CI caught its "Exception ignored" traceback) is remembered
    and raised again later, so its report is dropped; any other unraisable error still goes to
    the hook that was there before."""
    import types

    from mrcal.io import interrupts

    reported = []
    previous_hook, sys.unraisablehook = sys.unraisablehook, reported.append
    previous = interrupts.install()
    try:
        def report(error):
            sys.unraisablehook(types.SimpleNamespace(
                exc_type=type(error), exc_value=error, exc_traceback=None,
                err_msg="Exception ignored in", object=None))

        report(interrupts.Interrupted())
        report(interrupts.Terminated())
        assert reported == []
        report(ValueError("a real error"))
        assert [str(r.exc_value) for r in reported] == ["a real error"]
    finally:
        interrupts.restore(previous)
        sys.unraisablehook = previous_hook


# ---------------------------------------------------------------- class 1: the safety net itself

@pytest.fixture
def handlers():
    """The command line's signal handlers for one test, the previous ones put back after."""
    from mrcal.io import interrupts

    previous = interrupts.install()
    yield interrupts
    interrupts.restore(previous)


def _deliver(signum):
    """Run the installed handler of ``signum`` as CPython does when the signal arrives."""
    signal.getsignal(signum)(signum, None)


def test_a_held_section_holds_a_signal_delivered_to_another_thread(handlers):
    """The kernel hands a process's signal to a thread that does not block it (a BLAS or a
    pool thread) when the main thread does, and CPython then runs the Python handler in the
    main thread at its next bytecode, in the middle of the section: a section held by the
    signal mask alone raised there (pool start-up: a worker forked but not yet recorded, never
    stopped). The handler is called here as CPython calls it then (the kernel's choice of
    thread, and when CPython notices, are not reproducible in a test)."""
    finished = []
    with pytest.raises(handlers.Interrupted):
        with handlers.deferred():
            _deliver(signal.SIGINT)
            finished.append("start-up")
    assert finished == ["start-up"]  # raised at the end of the section, not inside it
    assert handlers.received() == 130
    with pytest.raises(handlers.Terminated):  # a second signal raises again, outside a section
        _deliver(signal.SIGTERM)


def test_a_stop_held_by_the_end_of_a_command_adds_no_line(handlers, caplog):
    """A warning about the result (the optimiser not converged) waits for the command's end: it
    is said when the command ends whole, never when a signal stopped it first; after a signal
    the log is silent (the interrupt's line is the last); and a signal once the command has
    ended changes nothing."""
    import logging

    log = logging.getLogger("mrcal")
    caplog.set_level(logging.INFO, logger="mrcal")
    with handlers.said_at_end():
        handlers.warn_at_end(log, "not converged %d", 1)
        assert caplog.messages == []
    assert caplog.messages == ["not converged 1"]
    _deliver(signal.SIGINT)  # after the end: remembered, not raised
    assert handlers.received() == 130

    caplog.clear()
    handlers.restore({signal.SIGINT: signal.default_int_handler})  # a new command
    handlers.install()
    handler = logging.StreamHandler(open(os.devnull, "w"))
    logging.getLogger().addHandler(handler)
    seen = []
    handler.emit = lambda record: seen.append(record.getMessage())
    try:
        with warnings.catch_warnings(record=True) as shown:
            warnings.simplefilter("always")
            handlers.silenced_after_signal()
            with pytest.raises(handlers.Interrupted):
                with handlers.said_at_end():
                    handlers.warn_at_end(log, "not converged %d", 2)
                    log.warning("before the signal")
                    warnings.warn("a Python warning before the signal")
                    _deliver(signal.SIGINT)
            log.warning("on the way out")
            warnings.warn("a Python warning on the way out")
    finally:
        logging.getLogger().removeHandler(handler)
        handler.stream.close()
    assert seen == ["before the signal"]
    assert [str(w.message) for w in shown] == ["a Python warning before the signal"]
    assert "not converged 2" not in caplog.messages


def test_a_pool_worker_dies_with_its_parent():
    """However the parent ends (SIGKILL here: no handler runs), its pool workers do not go on
    computing: in_worker asks the kernel to kill a worker when its parent goes."""
    import contextlib

    from mrcal.io import interrupts

    read, write = os.pipe()
    middle = os.fork()
    if middle == 0:  # the parent of the worker
        worker = os.fork()
        if worker == 0:
            interrupts.in_worker()
            os.write(write, b"ready\n")
            time.sleep(30)
            os._exit(0)
        os.write(write, f"{worker}\n".encode())
        time.sleep(30)
        os._exit(0)
    lines = b""
    while lines.count(b"\n") < 2:
        lines += os.read(read, 64)
    worker = int(next(w for w in lines.split() if w.isdigit()))
    os.kill(middle, signal.SIGKILL)
    os.waitpid(middle, 0)

    def gone():
        try:
            state = Path(f"/proc/{worker}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            return True
        return state in ("Z", "X")  # dead, waiting for its new parent to reap it

    try:
        assert _wait_for(gone, 5), "the worker outlived its parent"
    finally:
        with contextlib.suppress(OSError):
            os.kill(worker, signal.SIGKILL)
        os.close(read)
        os.close(write)


def test_meshing_a_drawing_keeps_the_signal_handlers(handlers):
    """gmsh's API sets Ctrl-C to the default action while it is initialised (interruptible):
    a signal while a drawing is meshed killed the command (exit -2, no line, pool workers left
    computing)."""
    from geometry.drawing import _Session

    with _Session({}):
        assert signal.getsignal(signal.SIGINT) is handlers._raise
    assert signal.getsignal(signal.SIGINT) is handlers._raise
