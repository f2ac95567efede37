"""``python -m mrcal``: the same command line as the ``mrcal`` console script."""

import sys

from mrcal.cli import main

sys.exit(main())
