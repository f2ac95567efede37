"""fem.memory: freed large arrays are served again from pages already mapped."""

import platform
import resource

import numpy as np
import pytest

from fem.memory import keep_freed_memory

SIZE = 200 * 2**20 // 8  # float64 entries of 200 MB (an 800k assembly's COO data: 115 MB)


def page_faults_of_a_fresh_array():
    """Minor page faults while a 200 MB array is allocated and written, after an equal one was
    written and freed."""
    np.ones(SIZE)  # allocated, written and freed
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    array = np.ones(SIZE)
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
    del array
    return faults


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="glibc's mallopt only")
def test_a_freed_large_array_is_reused_without_page_faults():
    assert keep_freed_memory()
    # fresh pages would fault at least once per 2 MB huge page (100 faults; 51 200 with 4 kB
    # pages); reused heap memory faults not at all: 20 leaves room for the interpreter's own
    # (about 600 measured here without the setting)
    assert page_faults_of_a_fresh_array() < 20
    assert keep_freed_memory()  # once per process, and it stays on
