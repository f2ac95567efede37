"""The study file: a base configuration and the points to run, as a grid or a sample.

A study file is TOML::

    [study]
    base = "rig.toml"      # optional: a study configuration (relative to this file)
    quick = true           # optional: each point in --quick mode
    [vary]                 # a grid: every combination, keys and units as --set
    "rotor.eccentricity_um" = [150, 250]
    "current.high_A" = {start = 1.5, stop = 2.0, num = 3}

or, for a random or Latin-hypercube sample of ``n`` points within ranges::

    [sample]
    method = "lhs"         # or "random"
    n = 32
    seed = 1
    [vary]
    "rotor.eccentricity_um" = {low = 100, high = 300}

Every point is resolved with :meth:`mrcal.config.Study.with_values` and validated before
anything runs, so a bad key or value is one :class:`~mrcal.errors.ConfigError` naming it.
"""

import dataclasses
import itertools
import logging
import math
from pathlib import Path

import numpy as np

from mrcal.config.schema.magnetics import asks_for_nonlinear_magnetics
from mrcal.config.study import Study, read_toml
from mrcal.errors import ConfigError

STUDY_KEYS = ("base", "quick", "calibration", "max_points")
SAMPLE_KEYS = ("method", "n", "seed")
# Points a study runs unless [study] max_points (or --max-points) says more: a typo in a range
# (num = 1000 on three keys) is refused with its cost estimate instead of running for weeks
DEFAULT_MAX_POINTS = 2000
# Wall seconds per simulated second of one run-up case on one core (benchmarks/bench_rotor.py:
# about 1.1 simulated s per wall s for the default rotor; 3 s/s leaves room for stiffer points)
WALL_PER_SIMULATED_S = 3.0


# --------------------------------------------------------------------------- calibration source


@dataclasses.dataclass(frozen=True)
class FemCalibration:
    """Each distinct [geometry]/[materials]/[mesh]/[sweep] input calibrated once by the FEM
    (the mesh, calibrate and compare stages of ``mrcal run``), its law shared by its points."""

    label = "fem"


@dataclasses.dataclass(frozen=True)
class ConfiguredLaw:
    """The [damper] X1, X2 of each point (as ``mrcal simulate`` without --calibration)."""

    label = "config"


@dataclasses.dataclass(frozen=True)
class CalibrationFile:
    """The law of a calibration.json written by ``mrcal calibrate`` (or a run's calibrate
    stage), shared by every point."""

    path: Path
    label = "file"


def calibration_source(text, where, folder=Path(".")):
    """The calibration source named by ``text``: "fem", "config" or a calibration.json path."""
    if not isinstance(text, str) or not text:
        raise ConfigError(f'{where}: expected "fem", "config" or the path of a calibration.json')
    if text == "fem":
        return FemCalibration()
    if text == "config":
        return ConfiguredLaw()
    from mrcal.calibration.record import OPTION, load_calibration

    path = Path(text) if Path(text).is_absolute() else folder / text
    try:
        load_calibration(path)  # read and checked whole before the first file is written
    except ConfigError as error:
        message = str(error)
        message = message[len(OPTION) + 2:] if message.startswith(OPTION + ": ") else message
        raise ConfigError(f"{where}: {message}") from None
    return CalibrationFile(path)


# --------------------------------------------------------------------------- designs


def _range_values(key, spec, where, limit=DEFAULT_MAX_POINTS):
    """A grid axis from ``{start, stop, num}`` (both ends included); ``num`` above ``limit``
    (the study's max_points) is refused before any list is built."""
    if set(spec) != {"start", "stop", "num"}:
        raise ConfigError(f"{where}: a grid range is {{start = a, stop = b, num = n}}, got "
                          f"keys {', '.join(sorted(spec))}")
    num = spec["num"]
    if not isinstance(num, int) or isinstance(num, bool) or num < 1:
        raise ConfigError(f"{where}: num must be a positive integer, got {num!r}")
    if num > limit:
        raise ConfigError(f"{where}: num = {num} is above [study] max_points = {limit}; raise "
                          "it (or --max-points N) if you mean it")
    start, stop = (_number(spec[k], f"{where}.{k}") for k in ("start", "stop"))
    return [_tidy(v) for v in np.linspace(start, stop, num)]


def _number(value, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def _tidy(value):
    return float(f"{float(value):.12g}")


@dataclasses.dataclass(frozen=True)
class Grid:
    """Every combination of the listed values, the last key varying fastest.

    Parameters
    ----------
    axes : dict
        ``{"section.key_unit": [values in that unit]}``.
    """

    axes: dict

    @classmethod
    def from_table(cls, vary, where, limit=DEFAULT_MAX_POINTS):
        axes = {}
        for key, spec in vary.items():
            at = f"{where} [vary] {key}"
            if isinstance(spec, dict):
                axes[key] = _range_values(key, spec, at, limit)
            elif isinstance(spec, list) and spec:
                axes[key] = list(spec)
            else:
                raise ConfigError(f"{at}: expected a list of values or {{start, stop, num}}, "
                                  f"got {spec!r}")
        return cls(axes)

    @property
    def keys(self):
        return tuple(self.axes)

    def count(self):
        return math.prod(len(v) for v in self.axes.values())

    def points(self):
        """The points as ``[{key: value}]``."""
        return [dict(zip(self.axes, combo)) for combo in itertools.product(*self.axes.values())]


@dataclasses.dataclass(frozen=True)
class Sample:
    """``n`` points within ``{key: (low, high)}``, from a seeded sampler of the unit cube.

    Parameters
    ----------
    ranges : dict
        ``{"section.key_unit": (low, high)}`` in the key's unit.
    n : int
        Number of points.
    seed : int
        Seed of the sampler: the same seed gives the same points.
    sampler : callable
        ``sampler(dimension, seed) -> object with .random(n)`` of shape (n, dimension) in [0, 1).
    integers : tuple of str
        Keys whose values are integers (rounded after scaling).
    """

    ranges: dict
    n: int
    seed: int
    sampler: object
    integers: tuple = ()

    @property
    def keys(self):
        return tuple(self.ranges)

    def count(self):
        return self.n

    def points(self):
        unit = self.sampler(len(self.ranges), self.seed).random(self.n)
        low = np.array([r[0] for r in self.ranges.values()])
        high = np.array([r[1] for r in self.ranges.values()])
        values = low + unit * (high - low)
        points = []
        for row in values:
            point = {}
            for key, value in zip(self.ranges, row):
                point[key] = int(round(value)) if key in self.integers else _tidy(value)
            points.append(point)
        return points


def uniform_random(dimension, seed):
    """Independent uniform draws (numpy's default generator), with a ``random(n)`` method."""
    generator = np.random.default_rng(seed)

    class _Uniform:
        def random(self, n):
            return generator.random((n, dimension))

    return _Uniform()


def latin_hypercube(dimension, seed):
    """A Latin-hypercube sampler (scipy.stats.qmc): one point in each of n strata per axis."""
    from scipy.stats import qmc

    return qmc.LatinHypercube(d=dimension, seed=seed)


# sample.method -> sampler(dimension, seed); a new design is a function here
SAMPLERS = {"random": uniform_random, "lhs": latin_hypercube}


def _sample_from(table, vary, base, where):
    unknown = sorted(set(table) - set(SAMPLE_KEYS))
    if unknown:
        raise ConfigError(f"{where} [sample] {unknown[0]}: unknown key; use "
                          f"{', '.join(SAMPLE_KEYS)}")
    method = table.get("method", "lhs")
    if method not in SAMPLERS:
        raise ConfigError(f"{where} [sample] method: must be one of {', '.join(SAMPLERS)}, got "
                          f"{method!r}")
    n, seed = table.get("n"), table.get("seed", 0)
    for name, value in (("n", n), ("seed", seed)):
        if not isinstance(value, int) or isinstance(value, bool) or value < (1 if name == "n"
                                                                              else 0):
            raise ConfigError(f"{where} [sample] {name}: expected a "
                              f"{'positive' if name == 'n' else 'non-negative'} integer, got "
                              f"{value!r}")
    ranges, integers = {}, []
    for key, spec in vary.items():
        at = f"{where} [vary] {key}"
        if not isinstance(spec, dict) or set(spec) != {"low", "high"}:
            raise ConfigError(f"{at}: a sampled key takes a range {{low = a, high = b}}, got "
                              f"{spec!r}")
        low, high = _number(spec["low"], f"{at}.low"), _number(spec["high"], f"{at}.high")
        if not low < high:
            raise ConfigError(f"{at}: low must be below high, got {low:g} and {high:g}")
        ranges[key] = (low, high)
        if _kind(base, key, at) is int:
            integers.append(key)
    return Sample(ranges, n, seed, SAMPLERS[method], tuple(integers))


def _kind(base, key, where):
    """The Python type of the configuration value ``key`` (bool, int, float, str, list)."""
    section, _, name = key.partition(".")
    try:
        param = base.schema[section]
    except KeyError:
        raise ConfigError(f"{where}: unknown section {section!r}") from None
    for pname, p in param.items():
        if name == p.key(pname) or name.startswith(pname + "_"):
            return p.kind
    return float


# --------------------------------------------------------------------------- the study file


@dataclasses.dataclass(frozen=True)
class StudySpec:
    """A parsed study file: the base study, the design and how each point runs.

    Attributes
    ----------
    base : mrcal.config.Study
        The base configuration of every point (its [study] base file, then --set).
    design : Grid or Sample
        The points.
    quick : bool
        Each point in quick mode.
    calibration : FemCalibration, ConfiguredLaw or CalibrationFile
        Where each point's induction law comes from.
    max_points : int
        The most points this study may run.
    source : str
        The study file, for messages.
    """

    base: Study
    design: object
    quick: bool = False
    calibration: object = FemCalibration()
    max_points: int = DEFAULT_MAX_POINTS
    source: str = "study"

    @property
    def keys(self):
        """The varied keys, in the order of the study file."""
        return self.design.keys

    def points(self):
        """``[(point id, {key: value})]`` in a fixed order."""
        points = self.design.points()
        width = max(4, len(str(len(points) - 1)))
        return [(f"p{i:0{width}d}", values) for i, values in enumerate(points)]

    def studies(self):
        """``[(point id, values, Study)]``: every point resolved and validated.

        Raises
        ------
        ConfigError
            Naming the point, its values and the key at fault.
        """
        resolved = []
        for point, values in self.points():
            try:
                study = self.base.with_values(values)  # validated as the command line does
            except ConfigError as error:
                shown = ", ".join(f"{k} = {v!r}" for k, v in values.items())
                raise ConfigError(f"{error} (study {self.source}, point {point}: {shown})") \
                    from None
            resolved.append((point, values, study))
        return resolved

    def estimated_seconds(self):
        """A rough single-core cost of the run-ups of the study, s."""
        from mrcal.config.schema.dynamics import resolved_scenario
        scenario = resolved_scenario(self.base, quick=self.quick)
        return (self.design.count() * len(scenario.cases) * scenario.end_time
                * WALL_PER_SIMULATED_S)

    def check_size(self):
        """Refuse more points than ``max_points``, with the cost estimate."""
        count = self.design.count()
        if count > self.max_points:
            hours = self.estimated_seconds() / 3600.0
            raise ConfigError(f"{self.source}: {count} points (about {hours:.3g} core-hours), "
                              f"above [study] max_points = {self.max_points}; raise it (or "
                              "--max-points N) if you mean it")


def _study_table(data, where):
    table = data.get("study", {})
    if not isinstance(table, dict):
        raise ConfigError(f"{where} [study]: expected a table")
    unknown = sorted(set(table) - set(STUDY_KEYS))
    if unknown:
        raise ConfigError(f"{where} [study] {unknown[0]}: unknown key; use "
                          f"{', '.join(STUDY_KEYS)}")
    return table


def _base_study(table, folder, where, overrides):
    base = table.get("base")
    if base is not None and (not isinstance(base, str) or not base):
        raise ConfigError(f"{where} [study] base: expected the path of a study configuration")
    path = None if base is None else (Path(base) if Path(base).is_absolute() else folder / base)
    return Study.resolve(path, overrides)


def parse_study_file(path, overrides=(), quick=False, max_points=None):
    """Read the study file ``path`` into a :class:`StudySpec` (nothing is run).

    Parameters
    ----------
    path : path-like
        The study file (TOML).
    overrides : sequence of str
        ``section.key=value`` applied on top of the base, as --set.
    quick : bool
        Quick mode even when the file does not ask for it.
    max_points : int, optional
        Replaces [study] max_points.
    """
    path = Path(path)
    where = str(path)
    data = read_toml(path, option="study file")
    unknown = sorted(set(data) - {"study", "vary", "sample"})
    if unknown:
        raise ConfigError(f"{where} [{unknown[0]}]: unknown table; use [study], [vary], [sample]")
    table = _study_table(data, where)
    base = _base_study(table, path.parent, where, overrides)
    file_quick = table.get("quick", False)
    if not isinstance(file_quick, bool):
        raise ConfigError(f"{where} [study] quick: expected true or false, got {file_quick!r}")
    limit = table.get("max_points", DEFAULT_MAX_POINTS) if max_points is None else max_points
    if not isinstance(limit, int) or isinstance(limit, bool) or limit < 1:
        raise ConfigError(f"{where} [study] max_points: expected a positive integer, got "
                          f"{limit!r}")
    source = calibration_source(table.get("calibration", "fem"), f"{where} [study] calibration",
                                path.parent)
    vary = data.get("vary")
    if not isinstance(vary, dict) or not vary:
        raise ConfigError(f"{where} [vary]: missing; list at least one key to vary, e.g. "
                          '"rotor.eccentricity_um" = [150, 250]')
    if "sample" in data:
        if not isinstance(data["sample"], dict):
            raise ConfigError(f"{where} [sample]: expected a table")
        design = _sample_from(data["sample"], vary, base, where)
    else:
        design = Grid.from_table(vary, where, limit)
    for key in vary:
        if key.partition(".")[0] in ("study", "limits"):
            raise ConfigError(f"{where} [vary] {key}: cannot be varied")
    spec = StudySpec(base, design, quick or file_quick, source, limit, where)
    _check_calibration_keys(spec)
    spec.check_size()
    return spec


# sections that only the FEM calibration reads (docs: the STAGES table of mrcal/stages/run.py)
FEM_ONLY_SECTIONS = ("geometry", "drawing", "materials", "mesh", "sweep", "fem")


def warn_linear_law(study, source, where):
    """One line when the configuration asks for nonlinear magnetics but the law of ``source``
    is the [damper] X1, X2 (the linear law of the paper's form)."""
    if isinstance(source, ConfiguredLaw) and asks_for_nonlinear_magnetics(study):
        logging.getLogger("mrcal").warning(
            '%s = "config": the law is damper.X1, X2 (linear), although materials.model = '
            'nonlinear; use "fem" or a calibration.json of a nonlinear calibration', where)


def _check_calibration_keys(spec):
    """A key that only the FEM calibration reads changes nothing without the FEM."""
    warn_linear_law(spec.base, spec.calibration, f"{spec.source} [study] calibration")
    if isinstance(spec.calibration, FemCalibration):
        return
    for key in spec.keys:
        if key.partition(".")[0] in FEM_ONLY_SECTIONS:
            raise ConfigError(f"{spec.source} [vary] {key}: only the FEM calibration reads it, "
                              f'and this study takes its law from {spec.calibration.label!r}; '
                              'set [study] calibration = "fem"')
