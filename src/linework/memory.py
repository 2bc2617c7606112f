"""Memory settings for the big array passes.

numpy asks the kernel for transparent huge pages (``madvise(MADV_HUGEPAGE)``) on every array of
4 MiB or more, and Embree does the same for its BVH. Where the kernel's huge-page
defragmentation is ``madvise`` (this machine, and the default of many distributions) a page
fault in such memory may stall while the kernel compacts memory to find 2 MiB of contiguous
pages. On a 1.3-million-face mesh, whose temporaries are tens of MiB, that made the view map's
topology in a fresh process 1.7 times slower than with ordinary pages (1.3 s against 0.75 s)
and Embree's build about 1.3 times slower; on a mesh four times smaller the memory is reused
and the difference vanishes, so the stalls were what made the time grow faster than the face
count.

:func:`ordinary_pages` turns huge pages off for a block of work (numpy's advice, and on Linux
the process's transparent huge pages, ``prctl(PR_SET_THP_DISABLE)``) and restores both after,
so that nothing outside linework's own stages changes.
"""

from __future__ import annotations

import contextlib
import sys

import numpy as np

_PR_SET_THP_DISABLE, _PR_GET_THP_DISABLE = 41, 42


def _hugepage_switch():
    """numpy's setter of the huge-page advice (it returns the previous value), or None."""
    for module in ("_core", "core"):  # numpy 2 and numpy 1
        multiarray = getattr(getattr(np, module, None), "multiarray", None)
        setter = getattr(multiarray, "_set_madvise_hugepage", None)
        if setter is not None:
            return setter
    return None


def _prctl():
    """libc's ``prctl`` on Linux, else None."""
    if not sys.platform.startswith("linux"):
        return None
    import ctypes

    try:
        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):  # a libc without it: keep the kernel's setting
        return None


@contextlib.contextmanager
def ordinary_pages():
    """Within the block, large allocations get ordinary pages, not transparent huge pages."""
    setter = _hugepage_switch()
    previous_advice = setter(False) if setter is not None else None
    prctl = _prctl()
    previous_thp = prctl(_PR_GET_THP_DISABLE, 0, 0, 0, 0) if prctl is not None else -1
    if previous_thp == 0:  # (-1: the call is refused, so leave it alone)
        prctl(_PR_SET_THP_DISABLE, 1, 0, 0, 0)
    try:
        yield
    finally:
        if previous_thp == 0:
            prctl(_PR_SET_THP_DISABLE, 0, 0, 0, 0)
        if setter is not None:
            setter(previous_advice)
