"""Freed memory kept by the process: an assembly's large temporaries reuse pages already mapped.

A P2 assembly at 800k unknowns passes about 1 GB through arrays of 10-120 MB: scikit-fem's COO
data, rows, columns and their copies, scipy's COO -> CSC output, the interior matrix. glibc's
malloc serves every block above its mmap threshold (at most 32 MB when left to adjust itself)
with fresh pages and returns them to the system when freed, so each such array is faulted in
page by page (and zeroed by the kernel) every time. On the 2-core virtual machine of the
benchmarks this kernel time was 0.7-1.0 s of an 800k assembly of 1.4 s of user time, on every
repetition (benchmarks/peers_ngsolve.py --stages prints it, as ``sys``); NGSolve's own
assembly of the same system spends 0.1 s there.

``keep_freed_memory`` raises glibc's mmap and trim thresholds (``mallopt``) to ``KEPT_BYTES``:
blocks below it come from the heap, and freed heap memory stays mapped until more than
``KEPT_BYTES`` lies free at its top. From the second assembly in a process on (a sweep, a
Newton run, a benchmark's repetitions) the kernel time drops to about 0.05 s; the first one
gains a little (temporaries of one stage reuse those of an earlier one). The cost is memory:
the process keeps what it freed, so its resident size stays near its peak instead of falling
back after each assembly. Peak memory is unchanged. The setting is process-wide and is made
once, by the first MagnetostaticProblem; off glibc (or where mallopt refuses) nothing changes.
"""

import ctypes
import platform

KEPT_BYTES = 1 << 30
"""mmap and trim thresholds, bytes: arrays up to 1 GiB (a P2 assembly of some 7M unknowns)
reuse freed memory; more than this lying free at the top of the heap is returned."""

_M_TRIM_THRESHOLD = -1  # glibc's malloc.h
_M_MMAP_THRESHOLD = -3
_state = {"kept": None}


def keep_freed_memory():
    """Make glibc keep freed memory for reuse (see the module docstring), once per process.

    Returns
    -------
    bool
        True when the thresholds are set (now or by an earlier call), False off glibc or when
        mallopt refused them.
    """
    if _state["kept"] is None:
        _state["kept"] = _set_thresholds(KEPT_BYTES)
    return _state["kept"]


def _set_thresholds(size):
    """glibc's mmap and trim thresholds set to ``size`` bytes; False if not glibc or refused."""
    if platform.system() != "Linux" or platform.libc_ver()[0] != "glibc":
        return False
    try:
        mallopt = ctypes.CDLL("libc.so.6").mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    # the trim threshold first: with the mmap threshold raised, freed blocks reach the heap
    return bool(mallopt(_M_TRIM_THRESHOLD, size)) and bool(mallopt(_M_MMAP_THRESHOLD, size))
