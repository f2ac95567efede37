"""SIGINT and SIGTERM as exceptions that are never lost.

The command line installs :func:`install` first thing (``python -m mrcal`` before any heavy
import): both signals raise :class:`Interrupted` (SIGTERM as :class:`Terminated`), a
KeyboardInterrupt, so every atomic write cleans up after itself. A signal that arrives inside
code that swallows exceptions (a weakref callback of a process pool starting up) is still
remembered: :func:`check` raises it again at the next safe point, and the command line asks
:func:`received` before it reports success. :func:`deferred` blocks both signals around a
critical section (pool start-up, submission, shutdown); they are delivered when it ends.
"""

import contextlib
import signal
import sys

SIGNALS = (signal.SIGINT, signal.SIGTERM)
_received = []


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT)."""

    status = 130


class Terminated(Interrupted):
    """SIGTERM, raised like Ctrl-C."""

    status = 143


def _raise(signum, frame):
    _received.append(signum)
    raise Terminated() if signum == signal.SIGTERM else Interrupted()


# A pool (or a Dask cluster) stopped by a signal leaves its semaphores to multiprocessing's
# resource tracker, which frees them and says so on stderr ("leaked semaphore objects"): not
# the user's news. The tracker is started with this process's -W options (sys.warnoptions).
_TRACKER_NOTE = "ignore::UserWarning:multiprocessing.resource_tracker"


_next_hook = sys.unraisablehook


def _drop_swallowed_signal(unraisable):
    """``sys.unraisablehook``: a signal raised inside a callback that swallows exceptions (a
    weakref's, importlib's module lock's) is already remembered and raised again by
    :func:`check`, so CPython's "Exception ignored ..." traceback of it is dropped; anything
    else goes on to the hook that was there before."""
    if isinstance(unraisable.exc_value, Interrupted):
        return
    _next_hook(unraisable)


def install():
    """Both signals raise; returns the previous handlers, for :func:`restore`."""
    global _next_hook
    _received.clear()
    if _TRACKER_NOTE not in sys.warnoptions:
        sys.warnoptions.append(_TRACKER_NOTE)
    if sys.unraisablehook is not _drop_swallowed_signal:
        _next_hook, sys.unraisablehook = sys.unraisablehook, _drop_swallowed_signal
    return {s: signal.signal(s, _raise) for s in SIGNALS}


def restore(previous):
    for signum, handler in previous.items():
        signal.signal(signum, handler)


def received():
    """The status of the first signal received since :func:`install` (130 or 143), or None."""
    if not _received:
        return None
    return 143 if _received[0] == signal.SIGTERM else 130


def check():
    """Raise again a signal that code swallowed (e.g. a weakref callback ignores exceptions)."""
    if _received:
        raise Terminated() if _received[0] == signal.SIGTERM else Interrupted()


@contextlib.contextmanager
def deferred():
    """Block SIGINT and SIGTERM for the body; a signal sent meanwhile is raised at its end."""
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)
    check()


def in_worker():
    """A pool worker: Ctrl-C at the terminal reaches the whole process group, but the parent
    alone decides (it stops the workers); SIGTERM, which stops a worker, is unblocked (a worker
    started inside :func:`deferred` inherits the blocked mask)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, SIGNALS)


@contextlib.contextmanager
def process_pool(workers, mp_context, **kwargs):
    """A ``concurrent.futures.ProcessPoolExecutor`` that an interrupt cannot hang: started
    inside :func:`deferred`, its workers ignoring Ctrl-C (:func:`in_worker`, or
    ``initializer`` which must call it), and killed, never waited on, when the body raises or
    a signal arrives while it shuts down."""
    from concurrent.futures import ProcessPoolExecutor

    kwargs.setdefault("initializer", in_worker)
    with deferred():
        pool = ProcessPoolExecutor(workers, mp_context=mp_context, **kwargs)
    try:
        yield pool
        pool.shutdown(wait=True)  # every task is done: quick
        check()  # a signal swallowed by the pool's callbacks meanwhile
    except BaseException:
        stop_pool(pool)
        raise


def stop_pool(pool):
    """Kill the workers of ``pool`` and shut it down (the killed workers break it at once,
    so the wait is short; it releases the pool's semaphores, which the multiprocessing
    resource tracker would otherwise report at exit). A second signal meanwhile changes
    nothing: the command is stopping already."""
    import gc

    try:
        for process in list((getattr(pool, "_processes", None) or {}).values()):
            with contextlib.suppress(OSError, ValueError, AttributeError):
                process.kill()
        pool.shutdown(wait=True, cancel_futures=True)
    except KeyboardInterrupt:
        pass
    del pool
    gc.collect()
