"""The command's entry point, shared by the ``mrcal`` console script and ``python -m mrcal``.

The signal handlers go in before the command line is imported (numpy, scipy and the schema take
a noticeable time to load), so that SIGINT or SIGTERM at any moment after the interpreter has
started ends with 130 or 143 and one line, never a traceback.
"""

import os
import sys

from mrcal.io import interrupts


def main() -> int:
    """Run the command line on ``sys.argv``; returns its exit status."""
    interrupts.install()  # first: a signal during the imports below ends cleanly too
    try:
        from mrcal.cli import EXIT_INTERRUPTED, main as command_line
    except KeyboardInterrupt as stop:  # a signal while the interpreter loads the command line
        sys.stderr.write("mrcal: interrupted; nothing was written\n")
        sys.stderr.flush()
        os._exit(getattr(stop, "status", 130))
    try:
        status = command_line()
    except KeyboardInterrupt as stop:  # a signal just as the command line reported its end
        sys.stderr.write("mrcal: interrupted; files written so far are complete\n")
        status = getattr(stop, "status", 130)
    interrupts.ignore()  # ended: a signal now changes nothing (nor kills the exit with -2)
    if status in EXIT_INTERRUPTED:
        # leave at once: an interrupt in the middle of an extension module's import can leave the
        # interpreter's shutdown to re-raise it (exit by SIGINT); every file is already whole
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    return status
