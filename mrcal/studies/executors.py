"""Where the points of a study run: a local process pool or a Dask cluster.

Both executors are context managers with the same two methods, so a study or an optimiser is
written once:

- ``completed(fn, items)`` yields ``(index, fn(items[index]))`` as each finishes;
- ``map(fn, items)`` (also ``executor(fn, items)``) returns ``[fn(x) for x in items]`` in order,
  the form ``scipy.optimize.differential_evolution(workers=...)`` takes.

Scheduling, transport and fault handling are the engines' own: mrcal only submits. ``fn`` must
be a module-level function (pickled to the workers) that catches its own computation errors.

The contract is :class:`Executor` (a Protocol); :data:`EXECUTORS` maps the names of
``--executor`` to builders ``(workers, scheduler) -> Executor``, extended by
``EXECUTORS.register(name, builder)`` or the entry-point group ``mrcal.executors``.
"""

import concurrent.futures
import contextlib
import logging
import multiprocessing
import numbers
import os
import re
import socket
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any, Protocol, runtime_checkable

from dynamics.registry import Registry

from mrcal.errors import ConfigError
from mrcal.io import interrupts
from mrcal.io.logfilter import warn_once

DASK_MISSING = "--executor dask needs the optional extra: pip install 'mrcal-sfd[dask]'"


@runtime_checkable
class Executor(Protocol):
    """Where a study's points or an optimiser's generations run (a context manager).

    Optional: ``check_folder(folder)``, called once connected, before the first file is written
    (a Dask cluster checks that its workers see the output folder).
    """

    def __enter__(self) -> "Executor":
        """Start (or connect to) the workers."""

    def __exit__(self, kind: Any, error: Any, trace: Any) -> Any:
        """Stop them (cancelling what is queued when ``error`` is set)."""

    def completed(self, fn: Callable[[Any], Any],
                  items: Sequence[Any]) -> Iterator[tuple[int, Any]]:
        """``(index, fn(items[index]))`` as each finishes, in any order."""

    def map(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> list:
        """``[fn(x) for x in items]`` in order (scipy's ``workers=`` form)."""


def positive_integer(value, name, low=1):
    """``value`` as an int (numpy integers accepted, booleans and floats not), at least
    ``low``; else ConfigError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < low:
        raise ConfigError(f"{name}: expected {'a positive' if low == 1 else 'a non-negative'} "
                          f"integer, got {value!r}")
    return int(value)


def _worker_init(level):
    """A pool worker logs warnings (its per-case messages would interleave with the other
    workers'), everything with -v, and draws no bars; the parent alone handles Ctrl-C."""
    interrupts.in_worker()
    level = level if level <= logging.DEBUG else max(level, logging.WARNING)
    logging.basicConfig(level=level, format="mrcal: %(message)s", force=True)
    warn_once()
    logging.getLogger("skfem").setLevel(max(level, logging.WARNING))


class LocalExecutor:
    """A pool of ``workers`` processes on this machine (concurrent.futures).

    Parameters
    ----------
    workers : int, optional
        Number of processes; default: the number of cores (``os.cpu_count()``).
    """

    name = "local"

    def __init__(self, workers=None):
        self.workers = (os.cpu_count() or 1) if workers is None else positive_integer(
            workers, "--workers")
        self._pool = self._session = None

    def __repr__(self):
        return f"LocalExecutor(workers={self.workers})"

    def __enter__(self):
        # spawn: a fresh interpreter per worker, safe whatever threads the parent holds
        context = multiprocessing.get_context("spawn")
        level = logging.getLogger("mrcal").getEffectiveLevel()
        self._session = interrupts.process_pool(self.workers, context,
                                                initializer=_worker_init, initargs=(level,))
        self._pool = self._session.__enter__()
        return self

    def __exit__(self, kind, error, trace):
        # interrupted or failed: the workers are killed, never waited on (a run-up can last
        # minutes); the finished points are already saved
        session, self._session, self._pool = self._session, None, None
        return session.__exit__(kind, error, trace)

    def check_folder(self, folder):
        """The workers are processes of this machine: they see every folder it sees."""

    def _submit_all(self, fn, items):
        with interrupts.deferred():
            return {self._pool.submit(fn, item): i for i, item in enumerate(items)}

    def completed(self, fn, items):
        futures = self._submit_all(fn, items)
        for future in concurrent.futures.as_completed(futures):
            interrupts.check()
            yield futures[future], future.result()

    def map(self, fn, items):
        futures = self._submit_all(fn, items)
        results = [None] * len(futures)
        for future in concurrent.futures.as_completed(futures):
            interrupts.check()
            results[futures[future]] = future.result()
        return results

    __call__ = map


class DaskExecutor:
    """A ``dask.distributed`` cluster: a running scheduler at ``address``, or a LocalCluster
    started here and closed on exit.

    Parameters
    ----------
    address : str, optional
        Scheduler address, e.g. ``"tcp://10.0.0.5:8786"``; None starts a LocalCluster.
    workers : int, optional
        Workers of the LocalCluster (one thread each); default: the number of cores.
    processes : bool
        LocalCluster workers as processes (True) or threads of this process (False: for tests).
    retries : int
        How often Dask resubmits a task whose worker was lost.
    """

    name = "dask"

    def __init__(self, address=None, workers=None, processes=True, retries=2):
        self.address = address
        self.workers = (os.cpu_count() or 1) if workers is None else positive_integer(
            workers, "--workers")
        self.processes = processes
        self.retries = retries
        self._client = self._cluster = None

    def __repr__(self):
        where = self.address or f"LocalCluster(workers={self.workers})"
        return f"DaskExecutor({where})"

    def __enter__(self):
        try:
            from dask import distributed
        except ImportError:
            raise ConfigError(DASK_MISSING) from None
        quiet = logging.getLogger("mrcal").getEffectiveLevel() > logging.DEBUG
        for name in ("distributed", "tornado", "bokeh"):  # their INFO chatter is not ours
            logging.getLogger(name).setLevel(logging.WARNING if quiet else logging.DEBUG)
        if self.address is None:
            # the workers' own logs (heartbeats lost while an interrupted study stops them,
            # cancelled tasks) are the cluster's business; -v shows them
            self._cluster = distributed.LocalCluster(
                n_workers=self.workers, threads_per_worker=1, processes=self.processes,
                dashboard_address=":0",
                silence_logs=logging.CRITICAL if quiet else logging.DEBUG)
            self._client = distributed.Client(self._cluster)
        else:
            try:
                self._client = distributed.Client(self.address,
                                                  timeout=f"{CONNECT_TIMEOUT_S:g}s")
            except (OSError, TimeoutError) as error:
                raise ConfigError(f"--scheduler {self.address}: cannot reach the Dask "
                                  f"scheduler within {CONNECT_TIMEOUT_S:g} s: "
                                  f"{_one_line(error)}") from None
            except Exception:  # e.g. a MemoryError decoding another protocol's bytes
                raise ConfigError(f"--scheduler {self.address}: the address answers, but not "
                                  "as a Dask scheduler") from None
        return self

    def __exit__(self, kind, error, trace):
        client, cluster, self._client, self._cluster = self._client, self._cluster, None, None
        # bounded: an interrupted study must exit, whatever state the cluster is in; the
        # workers killed on the way ("still alive after 4 s, killing") are not the user's news
        logging.getLogger("distributed").setLevel(logging.ERROR)
        for closing in (client, cluster):
            if closing is not None:
                with contextlib.suppress(Exception):
                    closing.close(timeout=CLOSE_TIMEOUT_S)

    def check_folder(self, folder):
        """Refuse an output folder that a worker does not see (another machine's path)."""
        try:
            seen = self._client.run(os.path.isdir, str(folder))
        except Exception as error:
            raise ConfigError(f"--scheduler {self.address}: cannot ask the workers whether they "
                              f"see {folder}: {_one_line(error)}") from None
        blind = [worker for worker, ok in seen.items() if not ok]
        if blind:
            raise ConfigError(f"--out {folder}: not visible to {len(blind)} of {len(seen)} Dask "
                              f"workers (first: {blind[0]}); use a folder they share")

    def completed(self, fn, items):
        from dask import distributed

        futures = self._client.map(fn, list(items), pure=False, retries=self.retries)
        index = {future.key: i for i, future in enumerate(futures)}
        for future in distributed.as_completed(futures):
            yield index[future.key], future.result()

    def map(self, fn, items):
        futures = self._client.map(fn, list(items), pure=False, retries=self.retries)
        return self._client.gather(futures)

    __call__ = map


CONNECT_TIMEOUT_S = 5.0  # a scheduler answers in milliseconds; no answer in 5 s is none
CLOSE_TIMEOUT_S = 5.0
_ADDRESS = re.compile(r"(?:(?P<scheme>tcp|tls|ws|wss)://)?"
                      r"(?P<host>[A-Za-z0-9](?:[A-Za-z0-9.-]*[A-Za-z0-9])?|\[[0-9A-Fa-f:.]+\])"
                      r":(?P<port>[0-9]{1,5})")


def _one_line(error):
    return " ".join(str(error).split()) or type(error).__name__


def scheduler_address(text):
    """``(address, host, port)`` of a ``--scheduler`` value such as ``tcp://10.0.0.5:8786``
    (or ``10.0.0.5:8786``), checked for its form only; else ConfigError naming --scheduler."""
    match = _ADDRESS.fullmatch(text.strip()) if isinstance(text, str) else None
    port = int(match["port"]) if match else 0
    if match is None or not 0 < port < 65536:
        raise ConfigError(f"--scheduler {text}: expected a Dask scheduler address "
                          "[tcp://]HOST:PORT, e.g. tcp://10.0.0.5:8786")
    scheme = match["scheme"] or "tcp"
    return f"{scheme}://{match['host']}:{port}", match["host"].strip("[]"), port


def probe_scheduler(text):
    """Check that something listens at the ``--scheduler`` address, within
    :data:`CONNECT_TIMEOUT_S` (before anything is written); returns the address."""
    address, host, port = scheduler_address(text)
    try:
        with socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_S):
            pass
    except socket.gaierror:
        raise ConfigError(f"--scheduler {text}: unknown host {host!r}") from None
    except TimeoutError:
        raise ConfigError(f"--scheduler {text}: no answer within {CONNECT_TIMEOUT_S:g} s "
                          "(is the address routable?)") from None
    except ConnectionRefusedError:
        raise ConfigError(f"--scheduler {text}: connection refused: no scheduler listens "
                          f"on port {port}") from None
    except (OSError, OverflowError, ValueError) as error:
        raise ConfigError(f"--scheduler {text}: cannot connect: "
                          f"{getattr(error, 'strerror', None) or _one_line(error)}") from None
    return address


def _local(workers, scheduler):
    if scheduler is not None:
        raise ConfigError("--scheduler: only with --executor dask")
    return LocalExecutor(workers)


def _dask(workers, scheduler):
    try:
        import dask.distributed  # noqa: F401  (fail before anything is written)
    except ImportError:
        raise ConfigError(DASK_MISSING) from None
    return DaskExecutor(None if scheduler is None else probe_scheduler(scheduler), workers)


EXECUTORS = Registry("--executor", "mrcal.executors", {"local": _local, "dask": _dask},
                     contract=Executor)
"""``--executor`` names -> builders ``(workers, scheduler) -> Executor`` (either may be None)."""


def executor_from(kind, workers=None, scheduler=None):
    """The executor of the command-line options ``--executor``, ``--workers``, ``--scheduler``."""
    if workers is not None:
        positive_integer(workers, "--workers")
    if kind not in EXECUTORS:
        raise ConfigError(f"--executor: must be one of {', '.join(EXECUTORS)}, got {kind!r}"
                          f"{EXECUTORS.why_missing(kind)}")
    return EXECUTORS.build(kind, workers, scheduler)
