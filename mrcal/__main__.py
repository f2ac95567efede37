"""``python -m mrcal``: the same command line as the ``mrcal`` console script."""

import os
import sys

from mrcal.io import interrupts

interrupts.install()  # first: SIGINT and SIGTERM during the imports below end cleanly too
try:
    from mrcal.cli import EXIT_INTERRUPTED, main
except KeyboardInterrupt as stop:  # a signal while the interpreter loads the command line
    sys.stderr.write("mrcal: interrupted; nothing was written\n")
    sys.stderr.flush()
    os._exit(getattr(stop, "status", 130))

status = main()
if status in EXIT_INTERRUPTED:
    # leave at once: an interrupt in the middle of an extension module's import can leave the
    # interpreter's shutdown to re-raise it (exit by SIGINT); every file is already whole
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
sys.exit(status)
