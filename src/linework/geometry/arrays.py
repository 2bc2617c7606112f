"""Small vectorised array helpers."""

from __future__ import annotations

import numpy as np


def scatter_add(index, values, n):
    """Sum rows of ``values`` into ``n`` bins by ``index`` (a fast ``np.add.at``).

    Parameters
    ----------
    index : ndarray of shape (M,), int
    values : ndarray of shape (M,) or (M, K)
    n : int
        Number of bins.

    Returns
    -------
    ndarray of shape (n,) or (n, K)
    """
    index = np.asarray(index).ravel()
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 1:
        return np.bincount(index, weights=values, minlength=n)[:n]
    out = np.empty((n, values.shape[1]))
    for k in range(values.shape[1]):
        out[:, k] = np.bincount(index, weights=values[:, k], minlength=n)[:n]
    return out


def normalize(v, axis=-1):
    """Unit vectors along ``axis``; zero vectors stay zero.

    Parameters
    ----------
    v : ndarray of shape (..., K)

    Returns
    -------
    ndarray of shape (..., K)
    """
    v = np.asarray(v, dtype=np.float64)
    length = np.linalg.norm(v, axis=axis, keepdims=True)
    return np.divide(v, length, out=np.zeros_like(v), where=length > 0)


def dot(a, b):
    """Row-wise dot product of two (N, K) arrays, shape (N,)."""
    return np.einsum("ij,ij->i", a, b)
