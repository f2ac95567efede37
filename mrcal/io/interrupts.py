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


def install():
    """Both signals raise; returns the previous handlers, for :func:`restore`."""
    _received.clear()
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
