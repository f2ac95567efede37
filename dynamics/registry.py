"""Registries of named choices a user can extend without editing the package.

A :class:`Registry` maps the names of one configuration choice (``speed.profile``,
``damper.model``, ...) to builders. It starts with the built-in ones, takes more through
:meth:`Registry.register`, and, on its first read, loads the entry points of its group
(``importlib.metadata.entry_points(group="mrcal.rheologies")``): an installed package adds a
choice by declaring one, the entry point's name being the choice and its object the builder::

    [project.entry-points."mrcal.rheologies"]
    power_law = "my_fluids:PowerLaw"

It is read when a value is validated, not frozen at import: a choice registered before the
configuration is checked validates, is listed among the choices, and builds. A plug-in that
fails to load (an import error, an object that is not callable, a name already taken) is one
warning line naming the entry point, and is left out; choosing it is refused with that reason.

Only the standard library is used, so ``dynamics`` (and ``mrcal``, which wraps the choice tables
of its configuration in the same class) stay free of any plug-in framework.
"""

from __future__ import annotations

import functools
import importlib
import logging
import sys
from collections.abc import Callable, Iterator, Mapping
from importlib.metadata import entry_points
from typing import Any

from dynamics.errors import DynamicsError

log = logging.getLogger(__name__)


class Registry:
    """Named builders of one configuration choice, extensible at run time and by entry points.

    Parameters
    ----------
    key : str
        The configuration key whose choices these are (``"speed.profile"``): named in every
        message, and the ``field`` of the errors raised (the command line maps it to exit 2).
    group : str
        The entry-point group of plug-ins (``"mrcal.speed_profiles"``).
    builtins : mapping of str to callable
        The built-in choices, in the order they are listed.
    contract : type, optional
        The :class:`typing.Protocol` a builder's product must satisfy (checked by
        :meth:`checked`); None: not checked.

    Notes
    -----
    A registry pickles by reference (its module and group), as a module-level function does:
    a configuration sent to a worker process names its choices' registry there, which has the
    built-ins and the entry points, but not what a script registered in the parent (a study's
    workers are spawned: a plug-in they need is an entry point, or registered by a module they
    import).
    """

    def __init__(self, key: str, group: str, builtins: Mapping[str, Callable[..., Any]],
                 contract: type | None = None) -> None:
        self.key, self.group, self.contract = key, group, contract
        self._module = sys._getframe(1).f_globals.get("__name__")  # where it is defined
        _DEFINED[self._module, group] = self
        self._builders: dict[str, Callable[..., Any]] = {}
        self._broken: dict[str, str] = {}
        self._loaded = False
        for name, builder in builtins.items():
            self._add(name, builder, replace=False)
        self._builtin = tuple(self._builders)

    # -- extension

    def register(self, name: str, builder: Callable[..., Any], *,
                 replace: bool = False) -> Callable[..., Any]:
        """Add the choice ``name`` built by ``builder``; returns ``builder``.

        Parameters
        ----------
        name : str
            The value a configuration gives (non-empty, no spaces).
        builder : callable
            What builds the object of that choice (its signature is the registry's: see the
            module that defines it and docs/extending.md).
        replace : bool
            Replace an existing choice of that name (a built-in included) instead of refusing.

        Raises
        ------
        DynamicsError
            ``field`` the registry's key: a bad name, a builder that is not callable, or a name
            already registered without ``replace=True``.
        """
        self._load()
        return self._add(name, builder, replace)

    def unregister(self, name: str) -> None:
        """Remove the choice ``name`` (for tests and notebooks that registered one)."""
        self._load()
        if name not in self._builders:
            raise DynamicsError(self.key, f"no choice {name!r} to remove; the choices are "
                                f"{', '.join(self._builders)}")
        del self._builders[name]

    def _add(self, name, builder, replace):
        if not isinstance(name, str) or not name or name != name.strip() or " " in name:
            raise DynamicsError(self.key, f"a choice's name must be a non-empty word, got "
                                f"{name!r}")
        if not callable(builder):
            raise DynamicsError(self.key, f"the builder of {name!r} must be callable, got "
                                f"{type(builder).__name__}")
        if name in self._builders and not replace:
            raise DynamicsError(self.key, f"{name!r} is already a choice "
                                f"({_describe(self._builders[name])}); pass replace=True to "
                                "replace it")
        self._builders[name] = builder
        self._broken.pop(name, None)
        return builder

    # -- entry points

    def _load(self):
        """Load the group's entry points, once (a plug-in that registers more is not loaded
        twice: the flag is set first)."""
        if self._loaded:
            return
        self._loaded = True
        for point in _installed_entry_points(tuple(sys.path)).select(group=self.group):
            self._load_one(point)

    def _load_one(self, point):
        where = f"plug-in {point.name} = {point.value} (entry point group {self.group})"
        try:
            builder = point.load()
        except Exception as error:  # any failure of a foreign module is the plug-in's
            return self._refuse(point.name, f"{where} failed to load: "
                                f"{type(error).__name__}: {_one_line(error)}")
        if point.name in self._builders:
            return log.warning("%s ignored: %s already names a choice of %s (%s)", where,
                               point.name, self.key, _describe(self._builders[point.name]))
        if not callable(builder):
            return self._refuse(point.name, f"{where} is not callable (a "
                                f"{type(builder).__name__})")
        self._builders[point.name] = builder

    def _refuse(self, name, reason):
        self._broken[name] = reason
        log.warning("%s; it is not a choice of %s", reason, self.key)

    # -- reading (each loads the entry points first)

    def names(self) -> tuple[str, ...]:
        """The choices, built-in first, then in the order they were registered."""
        self._load()
        return tuple(self._builders)

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self.names())

    def __contains__(self, name: object) -> bool:
        return name in self.names()

    def __getitem__(self, name: str) -> Callable[..., Any]:
        self._load()
        if name not in self._builders:
            raise DynamicsError(self.key, f"must be one of {', '.join(self._builders)}, got "
                                f"{name!r}{self.why_missing(name)}")
        return self._builders[name]

    def added(self) -> tuple[str, ...]:
        """The choices that are not built in: registered or from entry points."""
        return tuple(name for name in self.names() if name not in self._builtin)

    def keys(self) -> tuple[str, ...]:
        """The choices (as a dict's keys: the registry reads like the table it replaced)."""
        return self.names()

    def items(self) -> tuple[tuple[str, Callable[..., Any]], ...]:
        """``(name, builder)`` of every choice."""
        self._load()
        return tuple(self._builders.items())

    def why_missing(self, name: object) -> str:
        """``"; <reason>"`` when ``name`` is a plug-in that failed to load, else ``""``."""
        self._load()
        reason = self._broken.get(name) if isinstance(name, str) else None
        return f"; {reason}" if reason else ""

    def build(self, name: str, *args: Any, **kwargs: Any) -> Any:
        """The object of the choice ``name``: its builder called with the arguments, its product
        checked against the contract (:meth:`checked`)."""
        return self.checked(name, self[name](*args, **kwargs))

    def checked(self, name: str, product: Any) -> Any:
        """``product`` if it satisfies the registry's contract, else a :class:`DynamicsError`
        (``field`` the key) naming the choice and the members it lacks."""
        if self.contract is None:
            return product
        missing = missing_members(product, self.contract)
        if missing:
            raise DynamicsError(self.key, f"the builder of {name!r} returned an instance of "
                                f"{type(product).__name__}, which lacks {', '.join(missing)} "
                                f"of the {self.contract.__name__} contract "
                                f"({', '.join(protocol_members(self.contract))})")
        return product

    def __repr__(self) -> str:
        return f"Registry({self.key}: {', '.join(self.names())})"

    def __reduce__(self):
        return _defined, (self._module, self.group)


_DEFINED: dict[tuple[str, str], Registry] = {}
"""Every registry by (the module that defines it, its group): what unpickling looks up."""


def _defined(module, group):
    """The registry of ``group`` defined by ``module`` (imported if need be)."""
    importlib.import_module(module)
    return _DEFINED[module, group]


@functools.lru_cache(maxsize=4)
def _installed_entry_points(path):
    """Every entry point of the distributions on ``path`` (sys.path as a tuple): one scan of
    the installed metadata (about 20 ms) for all the registries of a process, not one each."""
    return entry_points()


def protocol_members(protocol: type) -> tuple[str, ...]:
    """The attributes and methods a :class:`typing.Protocol` class declares (not inherited
    from ``object`` or ``Protocol`` itself; of the special methods, ``__call__`` only), in
    their order of declaration."""
    names = []
    for klass in reversed(protocol.__mro__):
        if klass is object or not getattr(klass, "_is_protocol", False) or \
                klass.__module__ == "typing":
            continue
        for name in (*getattr(klass, "__annotations__", {}), *vars(klass)):
            if (not name.startswith("_") or name == "__call__") and name not in names:
                names.append(name)
    return tuple(names)


def missing_members(obj: object, protocol: type) -> tuple[str, ...]:
    """The members of ``protocol`` that ``obj`` lacks (empty: it conforms, as far as
    ``isinstance`` with a runtime-checkable Protocol can tell: by presence, not signature)."""
    return tuple(name for name in protocol_members(protocol) if not hasattr(obj, name))


def _describe(builder):
    module = getattr(builder, "__module__", None) or "?"
    return f"{module}.{getattr(builder, '__qualname__', type(builder).__name__)}"


def _one_line(error):
    return " ".join(str(error).split()) or type(error).__name__
