"""Plug-in routes from OUTSIDE the package (issue 23): a module written to tmp_path, declared as
entry points by a tiny ``*.dist-info`` beside it, adds a speed profile, a rheology and a
yield-stress law; ``mrcal simulate`` runs them from a configuration (a subprocess, which finds the
entry points on its PYTHONPATH), and the API runs them after ``register()``.

The plug-ins are chosen so that the result is known without them: the speed profile holds
``speed.omega_start`` (the speed column must be that number), the rheology delegates to
:class:`dynamics.BilinearBingham` and the yield-stress law computes k_tau B^2 in Python. Being
foreign classes they have no compiled form, so the damper integrates them on its generic
(numpy) path, and the orbit must equal the built-in bilinear/quadratic run (compiled kernel).
"""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import mrcal
from dynamics.errors import DynamicsError
from dynamics.protocols import Rheology, SpeedProfile, YieldStressLaw
from dynamics.registry import Registry
from mrcal.config.study import Param, _to_si
from mrcal.errors import ConfigError
from mrcal.io.output import read_csv

ROOT = Path(__file__).resolve().parents[1]

PLUGIN = textwrap.dedent('''
    """A user's plug-ins: nothing here is part of mrcal."""
    import dataclasses

    import numpy as np

    from dynamics import BilinearBingham


    @dataclasses.dataclass(frozen=True)
    class HoldSpeed:
        """omega(t) = omega: written from scratch against the SpeedProfile contract."""
        omega: float

        def omega_at(self, t):
            return np.full_like(np.asarray(t, dtype=float), self.omega)

        def epsilon_at(self, t):
            return np.zeros_like(np.asarray(t, dtype=float))

        def angle_at(self, t):
            return self.omega * np.asarray(t, dtype=float)

        def speed_range(self, t_end):
            return float(self.omega), float(self.omega)


    def hold_speed(study, speed, time_scale):
        return HoldSpeed(speed["omega_start"])


    @dataclasses.dataclass(frozen=True)
    class DelegatingBilinear:
        """The bilinear law through its public methods (no compiled form: the generic path)."""
        kappa: float = 100.0
        name = "delegating_bilinear"

        def _law(self):
            return BilinearBingham(self.kappa)

        def centre_drop(self, h, tau_y, eta, hdot, Z):
            return self._law().centre_drop(h, tau_y, eta, hdot, Z)

        def film_load(self, h, tau_y, eta, hdot, half_length, drop_to_cavitation):
            return self._law().film_load(h, tau_y, eta, hdot, half_length, drop_to_cavitation)

        def yield_margin(self, h, tau_y, eta, hdot, half_length):
            return self._law().yield_margin(h, tau_y, eta, hdot, half_length)


    @dataclasses.dataclass(frozen=True)
    class PythonQuadratic:
        k_tau: float
        name = "python_quadratic"

        def tau_y(self, B):
            return self.k_tau * np.asarray(B) ** 2


    def python_quadratic(study, fluid):
        return PythonQuadratic(fluid["k_tau"])


    def not_a_profile(study, speed, time_scale):
        return object()
''')

ENTRY_POINTS = textwrap.dedent('''
    [mrcal.speed_profiles]
    hold = user_plugins:hold_speed
    no_profile = user_plugins:not_a_profile
    broken = user_plugins_missing:anything

    [mrcal.rheologies]
    delegating_bilinear = user_plugins:DelegatingBilinear

    [mrcal.yield_stress_laws]
    python_quadratic = user_plugins:python_quadratic
''')

OMEGA = 123.0  # rad/s, the held speed: below the first critical speed, a steady orbit
# 30 ms at 123 rad/s: half a revolution of the imbalance, some 100 integrator steps on the
# generic path (about a second), enough for the film to carry the journal off its start
RUN = {"speed.omega_start_rad_per_s": OMEGA, "speed.end_time_s": 0.03, "current.cases": "low"}
PLUGGED = {"speed.profile": "hold", "damper.model": "delegating_bilinear",
           "fluid.yield_stress": "python_quadratic"}
# The same run built in: ConstantSpeed at omega_start, BilinearBingham, QuadraticYieldStress
BUILT_IN = {"speed.profile": "constant", "damper.model": "bilinear",
            "fluid.yield_stress": "quadratic"}


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """A folder with the plug-in module and a dist-info declaring its entry points."""
    folder = tmp_path_factory.mktemp("site")
    (folder / "user_plugins.py").write_text(PLUGIN)
    info = folder / "user_plugins-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: user-plugins\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(ENTRY_POINTS)
    return folder


def _mrcal(site, *args, cwd):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(site)])}
    return subprocess.run([sys.executable, "-m", "mrcal", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def _sets(values):
    return [arg for key, value in values.items() for arg in ("--set", f"{key}={value}")]


@pytest.fixture(scope="module")
def cli_run(site, tmp_path_factory):
    """``mrcal simulate`` of the three plug-ins, found as entry points."""
    out = tmp_path_factory.mktemp("cli")
    done = _mrcal(site, "simulate", "-q", "--out", str(out / "run"),
                  *_sets({**RUN, **PLUGGED}), cwd=out)
    assert done.returncode == 0, done.stderr
    return out / "run", done.stderr


@pytest.fixture(scope="module")
def registered(site):
    """The same plug-ins through ``register()`` in this process (removed afterwards)."""
    sys.path.insert(0, str(site))
    try:
        import user_plugins
    finally:
        sys.path.remove(str(site))
    routes = [(mrcal.plugins.speed_profiles, "hold", user_plugins.hold_speed),
              (mrcal.plugins.rheologies, "delegating_bilinear", user_plugins.DelegatingBilinear),
              (mrcal.plugins.yield_stress_laws, "python_quadratic",
               user_plugins.python_quadratic)]
    for registry, name, builder in routes:
        registry.register(name, builder, replace=True)  # replace: an entry point may have it
    yield user_plugins
    for registry, name, _ in routes:
        registry.unregister(name)


def _case(runs):
    (case,) = runs.values()
    return case


@pytest.fixture(scope="module")
def built_in_orbit():
    study = mrcal.Study.default().with_values({**RUN, **BUILT_IN})
    return _case(mrcal.simulate(study))


# ------------------------------------------------------------------------------- entry points

@pytest.mark.slow
def test_simulate_runs_the_entry_point_plugins_from_a_configuration(cli_run, built_in_orbit):
    folder, stderr = cli_run
    (csv,) = folder.glob("case_*.csv")
    data = read_csv(csv)
    # the plug-in profile holds omega_start: the speed column is that number, exactly
    assert np.all(data["omega_rad_per_s"] == OMEGA)
    config = (folder / "config.toml").read_text()
    for value in PLUGGED.values():
        assert f'"{value}"' in config
    assert "Traceback" not in stderr
    assert _same_orbit(data, built_in_orbit)


def test_entry_point_plugins_validate_and_show_in_the_configuration(site, tmp_path):
    # config show validates the whole study (it builds the cases: every contract is checked)
    shown = _mrcal(site, "config", "show", *_sets(PLUGGED), cwd=tmp_path)
    assert shown.returncode == 0, shown.stderr      # a broken plug-in stops nothing else
    for key, value in PLUGGED.items():
        assert f'{key.split(".")[1]} = "{value}"' in shown.stdout
    # the choices the entry points add are listed with their key's comment
    assert "(choice) (plug-ins: hold, no_profile)\nprofile = " in shown.stdout
    # the broken entry point is one line naming it, not a traceback
    assert "Traceback" not in shown.stderr
    (line,) = [x for x in shown.stderr.splitlines() if "broken" in x]
    assert "plug-in broken = user_plugins_missing:anything (entry point group " \
           "mrcal.speed_profiles) failed to load: ModuleNotFoundError" in line


# ------------------------------------------------------------------------------- register()

def _same_orbit(columns, reference):
    """The journal orbit of a plug-in run against the built-in one.

    The plug-ins evaluate the same closed forms on the same quadrature nodes as the compiled
    kernel (the damper's generic path), so the forces agree to rounding and the integrator
    takes the same steps: the orbits agree to rounding too (2e-13 of the orbit's size,
    measured). 1e-8 of the size leaves room for rounding on other machines yet is 1000 times
    below the integrator's rtol 1e-5, at which a different step sequence or a different law
    would show (twice the yield stress moves the orbit by 70 % of its size).
    """
    size = max(np.max(np.abs(reference.column("journal_y_B2_m"))), 1e-9)
    for name in ("journal_y_B1_m", "journal_z_B1_m", "journal_y_B2_m", "journal_z_B2_m"):
        ours = np.interp(reference.column("time_s"), columns["time_s"], columns[name])
        assert np.max(np.abs(ours - reference.column(name))) <= 1e-8 * size, name
    return True


def test_registered_plugins_run_through_the_api(registered, built_in_orbit):
    study = mrcal.Study.default().with_values({**RUN, **PLUGGED})
    case = _case(mrcal.simulate(study))
    assert np.all(case.column("omega_rad_per_s") == OMEGA)
    columns = {name: case.column(name) for name in
               ("time_s", "journal_y_B1_m", "journal_z_B1_m", "journal_y_B2_m",
                "journal_z_B2_m")}
    assert _same_orbit(columns, built_in_orbit)


def test_a_registered_choice_validates_and_is_listed(registered):
    study = mrcal.Study.default().with_values({"speed.profile": "hold"})
    assert study.si("speed")["profile"] == "hold"
    assert "hold" in mrcal.plugins.speed_profiles.names()
    with pytest.raises(ConfigError, match=r"speed.profile: must be one of ramp, constant, "
                                          r"table.*hold.*got 'nope'"):
        mrcal.Study.default().with_values({"speed.profile": "nope"})
    # the products conform to the Protocols (the contract the registry checks)
    assert isinstance(registered.HoldSpeed(1.0), SpeedProfile)
    assert isinstance(registered.DelegatingBilinear(), Rheology)
    assert isinstance(registered.PythonQuadratic(1.0), YieldStressLaw)


# ------------------------------------------------------------------------------- the registry

def test_register_refuses_a_duplicate_a_bad_name_and_a_non_callable():
    registry = Registry("speed.profile", "mrcal.no_such_group", {"ramp": lambda: None})
    with pytest.raises(DynamicsError, match="'ramp' is already a choice") as error:
        registry.register("ramp", lambda: None)
    assert error.value.field == "speed.profile"
    replacement = registry.register("ramp", lambda: 1, replace=True)
    assert registry["ramp"] is replacement
    with pytest.raises(DynamicsError, match="must be callable"):
        registry.register("mine", 42)
    with pytest.raises(DynamicsError, match="non-empty word"):
        registry.register("two words", lambda: None)
    with pytest.raises(DynamicsError, match="must be one of ramp, got 'x'"):
        registry["x"]


def test_entry_points_load_once_lazily_and_a_broken_one_is_reported(site, caplog,
                                                                    monkeypatch):
    monkeypatch.syspath_prepend(str(site))
    registry = Registry("speed.profile", "mrcal.speed_profiles", {}, contract=SpeedProfile)
    assert not registry._loaded                               # nothing read at construction
    assert registry.names() == ("hold", "no_profile")
    (record,) = caplog.records
    assert "plug-in broken = user_plugins_missing:anything (entry point group " \
           "mrcal.speed_profiles) failed to load: ModuleNotFoundError" in record.getMessage()
    assert "failed to load" in registry.why_missing("broken")
    # choosing it is refused naming the key, the choices and the reason (exit 2 on the CLI)
    param = Param("hold", None, "a speed profile", source="choice", choices=registry)
    with pytest.raises(ConfigError) as refused:
        _to_si("speed.profile", "broken", param, None)
    assert str(refused.value).startswith("speed.profile: must be one of hold, no_profile, got "
                                         "'broken'; plug-in broken = user_plugins_missing:")
    registry.names()
    assert len(caplog.records) == 1                           # loaded once
    product = registry.build("hold", None, {"omega_start": 5.0}, 1.0)
    assert product.speed_range(1.0) == (5.0, 5.0)
    # a builder whose product breaks the contract is refused, naming what it lacks
    with pytest.raises(DynamicsError, match=r"the builder of 'no_profile' returned an instance "
                       r"of object, which lacks omega_at, epsilon_at, angle_at, speed_range of "
                       r"the SpeedProfile contract"):
        registry.build("no_profile", None, {}, 1.0)


# ------------------------------------------------------------------------------- the docs

def _python_blocks(text):
    blocks, inside = [], None
    for line in text.splitlines():
        if inside is None and line.strip() == "```python":
            inside = []
        elif inside is not None and line.strip() == "```":
            blocks.append("\n".join(inside))
            inside = None
        elif inside is not None:
            inside.append(line)
    return blocks


def test_the_worked_examples_of_docs_extending_run():
    before = {group: registry.names() for group, registry in mrcal.plugins.REGISTRIES.items()}
    blocks = _python_blocks((ROOT / "docs" / "extending.md").read_text())
    assert len(blocks) >= 7            # one per route of the table's worked examples
    namespace = {}
    try:
        for block in blocks:
            exec(compile(block, "docs/extending.md", "exec"), namespace)
        # what the examples claim: the choices validate and build; the plug-in law ran
        assert namespace["runs"].summary["law"]["kind"] == "saturating"
        study = namespace["study"]
        assert study.si("materials")["steel_curve"] == "my_steel"
    finally:
        for group, registry in mrcal.plugins.REGISTRIES.items():
            for name in set(registry.names()) - set(before[group]):
                registry.unregister(name)


# ------------------------------------------------------------------------------- contracts

def test_the_built_ins_satisfy_their_contracts_and_a_stranger_does_not():
    from dynamics import (BilinearBingham, Bingham, ConstantCurrent, ConstantSpeed,
                          CurrentVsSpeed, PaperLaw, SineRamp, SpeedTable)
    from dynamics.film.yield_stress import QuadraticYieldStress, mrf_132dg
    from dynamics.protocols import CompiledLaw, CurrentProfile, InductionModel
    from fem.axisymmetric import Axisymmetric
    from fem.formulation import Formulation, Planar
    from fem.linear_solver import SolverFactory, default_spsolve, factorized_solve
    from mrcal.studies.executors import DaskExecutor, Executor, LocalExecutor

    cases = {SpeedProfile: (ConstantSpeed(1.0), SineRamp(1.0, 2.0, 0.0, 1.0),
                            SpeedTable((0.0, 1.0), (1.0, 2.0))),
             CurrentProfile: (ConstantCurrent(1.0), CurrentVsSpeed((0.0, 1.0), (1.0, 2.0))),
             InductionModel: (PaperLaw.paper(),),
             Rheology: (Bingham(), BilinearBingham()),
             YieldStressLaw: (QuadraticYieldStress(150.0), mrf_132dg()),
             CompiledLaw: (PaperLaw.paper(), QuadraticYieldStress(150.0), mrf_132dg()),
             Formulation: (Planar(), Axisymmetric()),
             SolverFactory: (factorized_solve, default_spsolve),
             Executor: (LocalExecutor(1), DaskExecutor())}
    for contract, objects in cases.items():
        for obj in objects:
            assert isinstance(obj, contract), (contract.__name__, obj)
        assert not isinstance(object(), contract), contract.__name__


def test_the_public_annotations_resolve():
    import inspect
    import typing

    import dynamics

    functions = [getattr(mrcal.api, name) for name in mrcal.api.__all__
                 if inspect.isfunction(getattr(mrcal.api, name))]
    for name in dynamics.__all__:
        obj = getattr(dynamics, name)
        members = vars(obj).values() if inspect.isclass(obj) else (obj,)
        for member in members:
            member = getattr(member, "fget", None) or getattr(member, "__func__", member)
            if inspect.isfunction(member):
                functions.append(member)
    hinted = [f for f in functions if typing.get_type_hints(f)]  # raises on an unknown name
    assert len(hinted) >= 57, [f.__qualname__ for f in functions if f not in hinted]
    # every API function states what it takes (from its argument checks) and returns
    for name in mrcal.api.__all__:
        function = getattr(mrcal.api, name)
        if inspect.isfunction(function):
            signature = inspect.signature(function)
            assert signature.return_annotation is not inspect.Signature.empty, name
            assert signature.parameters["study" if "study" in signature.parameters else
                                        next(iter(signature.parameters))].annotation \
                is not inspect.Parameter.empty, name


def test_a_registry_pickles_by_reference_as_a_study_sent_to_a_worker_does():
    import pickle

    study = pickle.loads(pickle.dumps(mrcal.Study.default()))
    assert study.schema["speed"]["profile"].choices is mrcal.plugins.speed_profiles
    assert pickle.loads(pickle.dumps(mrcal.plugins.rheologies)) is mrcal.plugins.rheologies


def test_the_report_describes_a_plugin_yield_stress_law(registered):
    # the fluid caveat read a table's rows of every law but the quadratic one
    from mrcal.report.page import fluid_caveat

    study = mrcal.Study.default().with_values({"fluid.yield_stress": "python_quadratic",
                                               "fluid.k_tau_Pa_per_T2": 150.0})
    from mrcal.config.schema.dynamics import resolved_scenario
    text = fluid_caveat(resolved_scenario(study).summary())
    # tau_y(0.5 T) = 150 Pa/T^2 x 0.25 T^2 = 37.5 Pa
    assert "yield-stress law python_quadratic" in text and "0.0375 kPa at 0.5 T" in text
