"""``python -m mrcal``: the same command line as the ``mrcal`` console script (mrcal.entry)."""

import sys

from mrcal.entry import main

sys.exit(main())
