"""Memory settings for the big array passes.

numpy asks the kernel for transparent huge pages (``madvise(MADV_HUGEPAGE)``) on every array of
4 MiB or more. Where the kernel's huge-page defragmentation is ``madvise`` (this machine,
and the default of many distributions) a page fault in such an array may stall while the kernel
compacts memory to find 2 MiB of contiguous pages. On a 1.3-million-face mesh, whose
temporaries are tens of MiB, that made building the view map's topology in a fresh process
1.7 times slower than with ordinary pages (1.3 s against 0.75 s, measured); on a mesh four
times smaller the arrays are reused and the difference vanishes, so the stall is what made
the time grow faster than the face count.

:func:`ordinary_pages` turns the advice off for a block of work and restores it after, so that
nothing outside linework's own stages changes.
"""

from __future__ import annotations

import contextlib

import numpy as np


def _hugepage_switch():
    """numpy's setter of the huge-page advice (it returns the previous value), or None."""
    for module in ("_core", "core"):  # numpy 2 and numpy 1
        multiarray = getattr(getattr(np, module, None), "multiarray", None)
        setter = getattr(multiarray, "_set_madvise_hugepage", None)
        if setter is not None:
            return setter
    return None


@contextlib.contextmanager
def ordinary_pages():
    """Within the block, numpy allocates large arrays without advising huge pages."""
    setter = _hugepage_switch()
    if setter is None:
        yield
        return
    previous = setter(False)
    try:
        yield
    finally:
        setter(previous)
