"""SIGINT and SIGTERM as exceptions that are never lost.

The command line installs :func:`install` first thing (``python -m mrcal`` before any heavy
import): both signals raise :class:`Interrupted` (SIGTERM as :class:`Terminated`), a
KeyboardInterrupt, so every atomic write cleans up after itself. A signal that arrives inside
code that swallows exceptions (a weakref callback of a process pool starting up) is still
remembered: :func:`check` raises it again at the next safe point, and the command line asks
:func:`received` before it reports success.

:func:`deferred` holds both signals around a critical section (pool start-up, submission, a
lock): they are raised when it ends. The hold is the handler's own, not only the thread's signal
mask: CPython runs a Python handler in the main thread whichever thread the kernel delivered the
signal to, and a thread that does not block it (BLAS, a pool's helpers) would otherwise let it
raise in the middle of the section. Stopping a pool (:func:`stop_pool`) is held too: a second
signal cannot cut it in two.

One line at the end: while a command runs, :func:`silenced_after_signal` keeps its log quiet once
a signal came (the last line is the interrupt's), :func:`warn_at_end` holds a warning about the
result until the command has ended whole, and a signal after its last line changes nothing
(:func:`command_ended`, then :func:`ignore`).
"""

import contextlib
import os
import signal
import sys

SIGNALS = (signal.SIGINT, signal.SIGTERM)
_received = []
_holding = 0  # depth of held sections: a signal meanwhile is remembered, not raised


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT)."""

    status = 130


class Terminated(Interrupted):
    """SIGTERM, raised like Ctrl-C."""

    status = 143


def _stop(signum):
    return Terminated() if signum == signal.SIGTERM else Interrupted()


def _raise(signum, frame):
    _received.append(signum)
    if not _holding:
        raise _stop(signum)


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
    """Both signals raise; returns the previous handlers, for :func:`restore`. A signal
    received under an outer :func:`install` (``python -m mrcal`` installs before it loads the
    command line, which installs again) is kept."""
    global _next_hook
    if signal.getsignal(signal.SIGINT) is not _raise:
        _received.clear()
    if _TRACKER_NOTE not in sys.warnoptions:
        sys.warnoptions.append(_TRACKER_NOTE)
    if sys.unraisablehook is not _drop_swallowed_signal:
        _next_hook, sys.unraisablehook = sys.unraisablehook, _drop_swallowed_signal
    return {s: signal.signal(s, _raise) for s in SIGNALS}


def restore(previous):
    """Put back the handlers :func:`install` returned; leaving the outermost install forgets
    its signals (a later command of the same process starts afresh)."""
    global _holding
    for signum, handler in previous.items():
        signal.signal(signum, handler)
    if previous.get(signal.SIGINT) is not _raise:
        _received.clear()
        _holding = 0


def command_ended():
    """The command's work is done and said: a signal from now on is remembered, never raised
    (until the outermost :func:`restore`), so it cannot add a second line to the last one."""
    global _holding
    _holding += 1


def ignore():
    """The command has ended: a signal from now on changes nothing. Ignored, not left to
    Python's handler, which the interpreter's shutdown resets to the default (killed by the
    signal, exit -2) while it still runs."""
    for signum in SIGNALS:
        signal.signal(signum, signal.SIG_IGN)


def received():
    """The status of the first signal received since :func:`install` (130 or 143), or None."""
    if not _received:
        return None
    return 143 if _received[0] == signal.SIGTERM else 130


def check():
    """Raise again a signal that code swallowed (e.g. a weakref callback ignores exceptions)."""
    if _received:
        raise _stop(_received[0])


@contextlib.contextmanager
def held():
    """The body runs whole: SIGINT and SIGTERM meanwhile are only remembered (see
    :func:`check`). They are blocked in this thread too, so a process forked meanwhile starts
    with both blocked until :func:`in_worker` has set its own handlers."""
    global _holding
    _holding += 1
    try:
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
        try:
            yield
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
    finally:
        _holding -= 1


@contextlib.contextmanager
def whole():
    """The body (a file being written) runs held (:func:`held`); a signal sent meanwhile is
    raised at its end, once the file is whole or gone. A signal that came before (a stopping
    command saving what it reached) or an outer held section leaves the raising to them."""
    before = len(_received)
    with held():
        yield
    if not before and len(_received) > before and not _holding:
        raise _stop(_received[before])


@contextlib.contextmanager
def deferred():
    """Hold SIGINT and SIGTERM for the body (:func:`held`); one sent meanwhile is raised at its
    end."""
    with held():
        yield
    check()


class _QuietAfterSignal:
    """A logging filter (any object with ``filter``: logging is not imported before the
    handlers are installed)."""

    def filter(self, record):
        return not _received


def silenced_after_signal():
    """Drop every log record and Python warning once a signal came (a filter on the root
    logger's handlers, a wrapped ``warnings.showwarning``): a warning on the way out of an
    interrupted command (a point or a run-up cut short, a pool's shutdown) is not news; the
    interrupt's own line is the last word."""
    import logging
    import warnings

    for handler in logging.getLogger().handlers:
        handler.addFilter(_QuietAfterSignal())
    if not getattr(warnings.showwarning, "quiet_after_signal", False):
        warnings.showwarning = _quiet_after_signal(warnings.showwarning)


def _quiet_after_signal(show):
    def showwarning(*args, **kwargs):
        if not _received:
            show(*args, **kwargs)

    showwarning.quiet_after_signal = True
    return showwarning


_at_end = None  # inside said_at_end(): the warnings held until the command has ended


def warn_at_end(logger, message, *args):
    """A warning about a result (e.g. the optimiser stopped before converging). Inside
    :func:`said_at_end` (a command line run) it is held and said once the command has ended
    whole, never if a signal stops it first; elsewhere (the Python API) it is said at once."""
    if _at_end is None:
        logger.warning(message, *args)
    else:
        _at_end.append((logger, message, args))


@contextlib.contextmanager
def said_at_end():
    """Hold :func:`warn_at_end`'s warnings for the body; if it ends without an exception and no
    signal came, the command has ended (:func:`command_ended`): say them."""
    global _at_end
    outer, _at_end = _at_end, []
    try:
        yield
        notes = _at_end
    finally:
        _at_end = outer
    check()
    command_ended()
    for logger, message, args in notes:
        logger.warning(message, *args)


def in_worker():
    """A pool worker: Ctrl-C at the terminal reaches the whole process group, but the parent
    alone decides (it stops the workers); SIGTERM, which stops a worker, is unblocked (a worker
    started inside :func:`deferred` inherits the blocked mask). The worker dies with its parent
    (Linux): a parent gone by any road leaves no worker computing on."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with_parent()
    signal.pthread_sigmask(signal.SIG_UNBLOCK, SIGNALS)


_PR_SET_PDEATHSIG = 1


def _die_with_parent():
    """SIGKILL this process when the thread that started it ends (prctl PR_SET_PDEATHSIG;
    pools start their workers from the main thread); nothing where prctl is not available."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    parent = os.getppid()
    with contextlib.suppress(OSError, AttributeError):
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0 and \
                os.getppid() != parent:
            os._exit(1)  # the parent died before the request: nobody waits for this worker


# a pool's manager thread, once its workers are killed, notices at once; bounded all the same
_STOP_WAIT_S = 10.0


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
    """Kill the workers of ``pool`` and shut it down, held (a second signal changes nothing:
    the command is stopping already). The killed workers break the pool at once, so the wait
    for its manager thread is short, and bounded; it releases the pool's semaphores, which the
    multiprocessing resource tracker would otherwise report at exit."""
    import gc

    with held():
        for process in list((getattr(pool, "_processes", None) or {}).values()):
            with contextlib.suppress(OSError, ValueError, AttributeError):
                process.kill()
        # shutdown(wait=True), with a bounded wait
        manager = getattr(pool, "_executor_manager_thread", None)
        results = getattr(pool, "_result_queue", None)
        pool.shutdown(wait=False, cancel_futures=True)
        if manager is not None and manager.ident is not None:  # started
            manager.join(_STOP_WAIT_S)
            if results is not None and not manager.is_alive():
                results.close()
        del pool, results
        gc.collect()
