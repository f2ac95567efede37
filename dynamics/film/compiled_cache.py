"""Keep numba's on-disk cache of the compiled film kernel consistent with its sources.

numba (``cache=True``) keys a cached function by the modification time and size of the file it
is defined in only: a kernel in kernel.py that inlines a function of quadrature.py or bingham.py
keeps its old machine code after those files change (numba's documented limitation). Before any
of them is loaded, the digest of the three sources is compared with the one stamped beside the
cache in ``__pycache__``; on a difference their cached files are removed, so numba compiles
afresh (about 20 s once) instead of returning results of earlier code. Caches that numba puts
elsewhere (``NUMBA_CACHE_DIR``, a read-only install) are not checked.
"""

import hashlib
import logging
import os
from pathlib import Path

HERE = Path(__file__).parent
COMPILED_MODULES = ("bingham", "quadrature", "compiled_laws", "kernel")   # every module with cache=True jits
STAMP = "compiled_sources.sha256"
COMPILE_NOTICE = ("compiling the damper kernel with numba (once, about 20 s; cached for the "
                  "next runs)")

log = logging.getLogger("dynamics")
_announced = False


def sources_digest(folder=HERE, modules=COMPILED_MODULES):
    """SHA-256 of the compiled modules' sources, in a fixed order (hex string)."""
    digest = hashlib.sha256()
    for name in modules:
        digest.update((folder / f"{name}.py").read_bytes())
    return digest.hexdigest()


def refresh(folder=HERE, modules=COMPILED_MODULES):
    """Remove the cached machine code of ``modules`` if their sources changed since it was
    stamped; returns the number of files removed (0 when the stamp matches)."""
    cache = folder / "__pycache__"
    digest = sources_digest(folder, modules)
    stamp = cache / STAMP
    try:
        if stamp.read_text() == digest:
            return 0
    except OSError:
        pass                                  # no stamp yet: whatever is cached is unknown
    removed = 0
    try:
        cache.mkdir(exist_ok=True)
        for name in modules:
            for path in [*cache.glob(f"{name}.*.nbi"), *cache.glob(f"{name}.*.nbc")]:
                path.unlink(missing_ok=True)
                removed += 1
        temporary = cache / f"{STAMP}.tmp"
        temporary.write_text(digest)
        temporary.replace(stamp)
    except OSError:
        pass                                  # not writable: numba caches elsewhere, or not at all
    return removed


def is_cold(folder=HERE):
    """True when the kernel has no machine code in its cache: its first call compiles. False
    when numba caches elsewhere (``NUMBA_CACHE_DIR``): nothing is known there."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return False
    return not any((folder / "__pycache__").glob("kernel.*.nbi"))


def announce_compile(folder=HERE):
    """Log :data:`COMPILE_NOTICE` (logger ``dynamics``, INFO; the command line prints it) once
    per process, when the kernel is about to be compiled rather than loaded; returns whether
    it did."""
    global _announced
    if _announced or not is_cold(folder):
        return False
    _announced = True
    log.info(COMPILE_NOTICE)
    return True
