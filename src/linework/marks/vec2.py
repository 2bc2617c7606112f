"""Lengths of 2-d vectors given by their components, for the skeletal marks' hot paths.

``np.hypot`` guards against overflow and underflow and rounds to the last bit, at about five
times the cost of ``sqrt(x² + y²)`` per element. The marks' coordinates are drawing pixels,
far from either limit, and their lengths feed tolerances far above a bit's rounding; a
drawing's marks take some forty thousand lengths.
"""

from __future__ import annotations

import numpy as np


def hypot(x, y):
    """``sqrt(x² + y²)`` elementwise (arrays of one shape, or broadcastable)."""
    return np.sqrt(x * x + y * y)


__all__ = ["hypot"]
