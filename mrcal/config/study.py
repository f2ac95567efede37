"""Layered study configuration: built-in defaults, then a TOML file, then ``--set`` overrides.

Every numeric key states its unit as a suffix (``clearance_mm``); any unit of the same dimension
is accepted and converted, so inside the code every value is an SI float. The schema (one
:class:`Param` per quantity) lives in :mod:`mrcal.config.schema`; this module knows nothing of physics.
"""

import dataclasses
import difflib
import hashlib
import json
import logging
import math
import tomllib
from pathlib import Path

from collections.abc import Mapping

from mrcal.config import units
from mrcal.errors import ArgumentError, ConfigError, short_repr
from mrcal.io.user_file import read_small_text

SOURCES = ("paper", "assumed", "choice")
CHECKS = (None, "positive", "nonnegative")


@dataclasses.dataclass(frozen=True)
class Param:
    """One configuration quantity.

    Parameters
    ----------
    default : float, int, bool, str, list of float or dict
        Default value, written in ``unit``. A dict is a TOML table of names (e.g. a drawing's
        physical groups) checked by the schema's ``validate``, stored as given.
    unit : str or None
        Canonical unit token (see :data:`mrcal.config.units.UNITS`); None for dimensionless or text values.
    doc : str
        What the quantity is, and why the default was chosen.
    source : {"paper", "assumed", "choice"}
        Where the default comes from: the paper, our assumption, or a numerical setting.
    check : {None, "positive", "nonnegative"}
        Sign constraint applied to a number and to every element of a list.
    choices : tuple of str or dynamics.registry.Registry, optional
        Allowed values of a text parameter; a registry is read when a value is checked, so a
        choice registered after import (a plug-in) is allowed.
    empty : bool
        A list parameter that may be empty (e.g. an optional table; its default is then []).
    maximum : float, optional
        Largest value of a dimensionless number (a value with a unit is bounded by
        :data:`mrcal.config.units.SANE_MAGNITUDE` of its dimension).
    """

    default: object
    unit: str | None
    doc: str
    source: str = "assumed"
    check: str | None = None
    choices: tuple | object | None = None
    empty: bool = False
    maximum: float | None = None

    def __post_init__(self):
        if self.unit is not None and self.unit not in units.UNITS:
            raise ValueError(f"unknown unit token {self.unit!r}")
        if self.source not in SOURCES:
            raise ValueError(f"source must be one of {SOURCES}, not {self.source!r}")
        if self.check not in CHECKS:
            raise ValueError(f"check must be one of {CHECKS}, not {self.check!r}")

    @property
    def kind(self):
        """Python type of the value: bool, int, float, str or list."""
        return type(self.default)

    def key(self, name):
        """The canonical configuration key, ``name_unit``."""
        return f"{name}_{self.unit}" if self.unit else name


# --------------------------------------------------------------------------- key parsing


def _match_key(section, key, schema):
    """Map a user key to ``(name, unit token)``, or raise naming what is wrong with it."""
    params = schema[section]
    for name in sorted(params, key=len, reverse=True):
        param = params[name]
        if key == name:
            if param.unit is None:
                return name, None
            raise ConfigError(
                f"{section}.{key}: missing unit; write {param.key(name)} "
                f"(or another {units.dimension(param.unit)} unit: "
                f"{', '.join(units.same_dimension(param.unit))})"
            )
        if key.startswith(name + "_"):
            token = key[len(name) + 1 :]
            if param.unit is None:
                if token in units.UNITS:
                    raise ConfigError(f"{section}.{key}: {name} is dimensionless; write it as {name}")
                continue
            return name, _check_unit(section, key, name, param, token)
    hint = difflib.get_close_matches(key, [p.key(n) for n, p in params.items()], n=1)
    raise ConfigError(
        f"{section}.{key}: unknown key" + (f" (did you mean {hint[0]}?)" if hint else "")
    )


def _check_unit(section, key, name, param, token):
    if token not in units.UNITS:
        raise ConfigError(
            f"{section}.{key}: unknown unit {token!r}; {name} is a {units.dimension(param.unit)}: "
            f"use one of {', '.join(units.same_dimension(param.unit))}"
        )
    if units.dimension(token) != units.dimension(param.unit):
        raise ConfigError(
            f"{section}.{key}: wrong unit {token!r} (a {units.dimension(token)}); {name} is a "
            f"{units.dimension(param.unit)}: use one of {', '.join(units.same_dimension(param.unit))}"
        )
    return token


# --------------------------------------------------------------------------- value checks


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check_number(where, value, param):
    if not _is_number(value):
        raise ConfigError(f"{where}: expected a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        digits = value.bit_length() * 0.30103  # log10(2): decimal digits of a huge integer
        raise ConfigError(f"{where}: the number is too large (about 10^{digits:.0f})") from None
    if not math.isfinite(number):
        raise ConfigError(f"{where}: must be finite, got {value!r}")
    if param.check == "positive" and not number > 0:
        raise ConfigError(f"{where}: must be positive, got {value!r}")
    if param.check == "nonnegative" and not number >= 0:
        raise ConfigError(f"{where}: must be zero or positive, got {value!r}")
    if param.maximum is not None and number > param.maximum:
        raise ConfigError(f"{where}: must be at most {param.maximum:g}, got {value!r}")


def _to_si(where, value, param, token):
    """Check the type and sign of a user value and convert it to SI."""
    kind = param.kind
    if kind is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: expected true or false, got {value!r}")
        return value
    if kind is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected text, got {value!r}")
        if param.choices and value not in param.choices:
            raise ConfigError(f"{where}: must be one of {', '.join(param.choices)}, got "
                              f"{value!r}{_why_missing(param.choices, value)}")
        return value
    if kind is int:
        if not (isinstance(value, int) and not isinstance(value, bool)):
            raise ConfigError(f"{where}: expected an integer, got {value!r}")
        _check_number(where, value, param)
        return value
    if kind is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a table such as {{name = value}}, got {value!r}")
        return value
    if kind in (list, tuple):
        if not isinstance(value, list) or not (value or param.empty):
            raise ConfigError(f"{where}: expected a non-empty list of numbers such as [1.0, 2.0], "
                              f"got {value!r}")
        for item in value:
            _check_number(where, item, param)
        return _sane(where, units.to_si(value, token) if token else
                     tuple(float(v) for v in value), token)
    _check_number(where, value, param)
    return _sane(where, units.to_si(value, token) if token else float(value), token)


def _sane(where, si, token):
    """A converted value must stay finite (1e308 Hz is inf rad/s) and within the sanity bound
    of its dimension (:data:`mrcal.config.units.SANE_MAGNITUDE`)."""
    values = si if isinstance(si, (list, tuple)) else (si,)
    if not all(math.isfinite(v) for v in values):
        raise ConfigError(f"{where}: too large: not finite once converted to SI")
    if token is not None:
        limit = units.SANE_MAGNITUDE[units.dimension(token)]
        worst = max((abs(v) for v in values), default=0.0)
        if worst > limit:
            raise ConfigError(f"{where}: {units.from_si(worst, token):g} is beyond any damper "
                              f"rig (the sanity bound is {units.sane_limit(token):g} "
                              f"{units.symbol(token)})")
    return si


def plain_value(value):
    """A value from Python code as TOML would give it: numpy scalars as Python numbers, numpy
    arrays and tuples as lists (so ``np.int64(3)`` is accepted like ``np.float64(3.0)``)."""
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (np.ndarray, tuple)):
        return [plain_value(v) for v in (value.tolist() if isinstance(value, np.ndarray)
                                         else value)]
    if isinstance(value, list):
        return [plain_value(v) for v in value]
    return value


# --------------------------------------------------------------------------- the study


class Study:
    """A resolved, checked configuration; values are stored in SI.

    Use :meth:`resolve` to build one from the layers. Library objects are built from it with
    :meth:`build`, which maps their validation errors back onto configuration keys.
    """

    def __init__(self, values, schema, given=None):
        self._values = values
        self.schema = schema
        self._given = dict(given or {})  # (section, name) -> (user key, origin) of each layer

    # -- construction

    @classmethod
    def defaults(cls, schema=None):
        """The built-in default study."""
        schema = _default_schema() if schema is None else schema
        values = {}
        for section, params in schema.items():
            values[section] = {
                name: _to_si(f"{section}.{p.key(name)}", _plain(p.default), p, p.unit)
                for name, p in params.items()
            }
        return cls(values, schema)

    @classmethod
    def resolve(cls, config_file=None, overrides=(), schema=None):
        """Layer defaults < ``config_file`` (TOML) < ``overrides`` (``section.key=value``)."""
        study = cls.defaults(schema)
        if config_file is not None:
            study = study.updated(read_toml(config_file), origin=str(config_file), layer=True)
        for text in overrides:
            study = study.updated(parse_override(text), origin="--set", layer=True)
        return study

    @classmethod
    def default(cls):
        """The built-in default study: the paper rig, exactly what ``mrcal run`` uses.

        >>> Study.default().si("rotor")["mass"]
        20.0
        """
        return cls.defaults()

    @classmethod
    def from_toml(cls, path):
        """The defaults with the TOML study file ``path`` layered on top (as ``--config``)."""
        if not isinstance(path, (str, Path)) and not hasattr(path, "__fspath__"):
            raise ArgumentError(f"path: expected the path of a TOML study file, got "
                                f"{type(path).__name__} {short_repr(path)}")
        return cls.resolve(config_file=path)

    def with_values(self, values):
        """A new study with ``{"section.key_unit": value}`` applied, as ``--set`` does.

        Parameters
        ----------
        values : dict
            Flat mapping of dotted keys, each with its unit in the name (``"rotor.mass_kg"``),
            to values in that unit.

        >>> Study.default().with_values({"rotor.mass_kg": 25}).si("rotor")["mass"]
        25.0
        """
        from mrcal.config.schema import validate

        if not isinstance(values, Mapping):
            raise ArgumentError(f"values: expected a dict such as {{'rotor.mass_kg': 25}}, got "
                                f"{type(values).__name__} {short_repr(values)}")
        table = {}
        for dotted, value in values.items():
            if not isinstance(dotted, str):
                raise ArgumentError(f"values: a key must be text such as 'rotor.mass_kg', got "
                                    f"{type(dotted).__name__} {short_repr(dotted)}")
            section, dot, key = dotted.partition(".")
            if not dot or not section or not key:
                raise ConfigError(f"{dotted}: expected a key of the form section.key_unit")
            table.setdefault(section, {})[key] = plain_value(value)
        study = self.updated(table, origin="with_values")
        validate(study)  # the cross-key checks of the command line: one shared validation
        return study

    def updated(self, table, origin="input", layer=False):
        """A new study with the nested ``table`` (user keys with units) applied on top.

        ``layer``: a layer of :meth:`resolve` (the file, a --set), whose keys are remembered so
        that a later layer giving a quantity in another unit is one warning line."""
        values = {section: dict(v) for section, v in self._values.items()}
        given = dict(self._given)
        for section, entries in table.items():
            if section not in self.schema:
                hint = difflib.get_close_matches(section, list(self.schema), n=1)
                raise ConfigError(
                    f"{section}: unknown section" + (f" (did you mean {hint[0]}?)" if hint else "")
                    + f" in {origin}"
                )
            if not isinstance(entries, dict):
                raise ConfigError(f"{section}: expected a table of keys in {origin}")
            seen = {}
            for key, value in entries.items():
                name, token = _match_key(section, key, self.schema)
                if name in seen:
                    raise ConfigError(f"{section}.{key}: {name} is already given as {seen[name]}")
                seen[name] = key
                param = self.schema[section][name]
                values[section][name] = _to_si(f"{section}.{key}", value, param, token)
                if layer:
                    _warn_other_unit(given, section, name, key, origin)
                    given[section, name] = (key, origin)
        return Study(values, self.schema, given)

    # -- access

    def si(self, section):
        """The values of ``section`` in SI, keyed by quantity name."""
        if section not in self._values:
            raise ConfigError(f"{section}: unknown section")
        return dict(self._values[section])

    def source(self, section, name):
        """Where the default of ``section.name`` comes from: paper, assumed or choice."""
        return self.schema[section][name].source

    def key(self, section, name):
        """The canonical key ``section.name_unit``."""
        return f"{section}.{self.schema[section][name].key(name)}"

    def is_default(self, section, name):
        """True when ``section.name`` still has its built-in default value."""
        param = self.schema[section][name]
        return self._values[section][name] == _to_si("", _plain(param.default), param, param.unit)

    def build(self, section, cls, labels=None, **extra):
        """Construct the frozen dataclass ``cls`` from ``section``.

        Fields are taken by name from the section (SI values); ``extra`` adds or replaces
        arguments. An exception with a ``field`` attribute raised by ``cls`` is re-raised as a
        :class:`ConfigError` that names the configuration key, or ``labels[field]`` for a field
        that does not come from the configuration (e.g. a command-line option).
        """
        values = self.si(section)
        kwargs = {
            f.name: values[f.name]
            for f in dataclasses.fields(cls)
            if f.init and f.name in values
        }
        kwargs.update(extra)
        try:
            return cls(**kwargs)
        except ValueError as error:
            field = getattr(error, "field", None)
            if field is None:
                raise
            raise ConfigError(f"{self._field_key(section, field, labels)}: {_message(error)}") from error

    def _field_key(self, section, field, labels=None):
        if labels and field in labels:
            return labels[field]
        if field in self.schema.get(section, {}):
            return self.key(section, field)
        return f"{section}.{field}"

    def canonical(self, sections=None):
        """Nested dict in canonical units (the keys a user writes), for TOML and hashing."""
        out = {}
        for section in sections or self.schema:
            out[section] = {}
            for name, param in self.schema[section].items():
                value = self._values[section][name]
                if param.unit is not None:
                    value = units.from_si(value, param.unit)
                    value = [_tidy(v) for v in value] if isinstance(value, list) else _tidy(value)
                elif isinstance(value, tuple):
                    value = list(value)
                out[section][param.key(name)] = value
        return out

    def hash(self, *sections):
        """Short SHA-256 of the canonical values of ``sections`` (all when none given)."""
        data = self.canonical(sections or None)
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def effective(self):
        """This study with the values a run uses written out (see
        :func:`~mrcal.config.schema.dynamics.effective_study`): what config.toml records.
        Writers of run folders (mrcal.io.provenance) call it, so they import no schema."""
        from mrcal.config.schema.dynamics import effective_study
        return effective_study(self)

    def to_toml(self, annotate=True):
        """The resolved configuration as TOML text; with ``annotate``, one comment per key."""
        lines = []
        for section, entries in self.canonical().items():
            lines.append(f"[{section}]")
            for name, param in self.schema[section].items():
                key = param.key(name)
                if annotate:
                    unit = f" [{units.symbol(param.unit)}]" if param.unit else ""
                    lines.append(f"# {param.doc}{unit} ({param.source})"
                                 f"{_plug_in_note(param.choices)}")
                lines.append(f"{key} = {_toml_value(entries[key])}")
            lines.append("")
        return "\n".join(lines)


# --------------------------------------------------------------------------- helpers


def _default_schema():
    from mrcal.config.schema import load_schema

    return load_schema()


def _warn_other_unit(given, section, name, key, origin):
    """One line when a later layer gives a quantity in another unit than an earlier one (a
    file's clearance_mm and --set clearance_um): the later value wins, as always, but a user
    who meant to edit the first may not know the second exists."""
    earlier = given.get((section, name))
    if earlier is not None and earlier[0] != key:
        logging.getLogger("mrcal").warning(
            "%s.%s given twice in different units: %s.%s in %s, then %s.%s in %s; the "
            "last one is used", section, name, section, earlier[0], earlier[1], section, key,
            origin)


def _plug_in_note(choices):
    """`` (plug-ins: a, b)`` for the choices a registry holds beyond its built-in ones
    (dynamics.registry.Registry.added), else "": without plug-ins the text is unchanged."""
    added = getattr(choices, "added", None)
    names = added() if added else ()
    return f" (plug-ins: {', '.join(names)})" if names else ""


def _why_missing(choices, value):
    """The reason a plug-in choice is absent (it failed to load), if ``choices`` is a
    registry that knows one (dynamics.registry.Registry.why_missing), else ""."""
    why = getattr(choices, "why_missing", None)
    return why(value) if why else ""


def _plain(value):
    return list(value) if isinstance(value, tuple) else value


def _tidy(value):
    """Drop the last-digit noise of a unit round trip (2.5000000000000004 -> 2.5)."""
    return float(f"{value:.12g}")


def _message(error):
    text = str(error)
    field = getattr(error, "field", None)
    prefix = f"{field}: "
    return text[len(prefix) :] if field and text.startswith(prefix) else text


def _toml_value(value):
    if isinstance(value, dict):
        entries = (f"{json.dumps(k)} = {_toml_value(v)}" for k, v in value.items())
        return "{" + ", ".join(entries) + "}"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, float):
        return repr(value)
    return str(value)


MAX_CONFIG_BYTES = 1 << 20  # a study file is a few kB; anything larger is not one


def read_toml(path, option="--config"):
    """Read a TOML study file; a missing, special, huge, non-UTF-8 or malformed file is a
    :class:`ConfigError` (a FIFO or a device is never opened: it could block or never end)."""
    path = Path(path)
    text = read_small_text(path, option, MAX_CONFIG_BYTES)
    try:
        return tomllib.loads(text)
    except ValueError as error:  # TOMLDecodeError, or an integer of more than 4300 digits
        raise ConfigError(f"{option}: malformed TOML in {path}: {error}") from None


def parse_override(text):
    """Parse ``section.key=value`` into ``{section: {key: value}}``.

    The value is read as a TOML value (number, boolean, list, quoted string); anything that is
    not valid TOML is taken as plain text, so ``--set damper.model=bilinear`` works unquoted.
    """
    target, sep, raw = text.partition("=")
    section, dot, key = target.strip().partition(".")
    if not sep or not dot or not section or not key:
        raise ConfigError(f"--set {text}: expected section.key=value")
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    except ValueError:  # an integer of more than 4300 digits
        raise ConfigError(f"--set {target.strip()}: the number is too large") from None
    return {section: {key.strip(): value}}
