"""``Operators.create`` with the built-in causal-density predicate, chain after chain.

A density predicate reads the drawing so far (:mod:`linework.style.density`), so ``create``
asks it of one chain at a time, each after the strokes of the chains chosen before it are
made. What does not depend on the drawing is the same for every chain, and is made here once
for all of them: the points each chain is sampled at, their positions, the pixels and
Gaussian weights of their windows (:class:`~linework.style.density.PreparedQueries`). For each
chain there remain the reading of the coverage and the integration, with the operations of
the general path (``pyDensityUP1D`` -> ``DensityF1D`` -> ``integrate`` -> ``DensityF0D`` ->
``CausalDensity.density``) in the same order, so the choice is the same.
"""

from __future__ import annotations

import math

import numpy as np


class DensityPlan:
    """Whether the built-in ``pyDensityUP1D`` holds for each chain, asked in order.

    Made by :func:`density_plan`; :meth:`holds` for chain ``k`` answers what calling the
    predicate on it would, at the time it is called.
    """

    def __init__(self, ctx, pred, chains, queries, counts, kind, points):
        from linework.freestyle.functions import _reduce
        from linework.style.density import CausalDensity
        from linework.style.operators import _call_predicate

        self._ctx = ctx
        self._pred = pred
        self._chains = chains
        self._queries = queries
        which = np.flatnonzero(counts > 0).tolist()  # the chains with points: sets of queries
        self._set_of = dict(zip(which, range(len(which)), strict=True))
        self._kind = kind
        self._provider = None
        self._reduce = _reduce
        self._CausalDensity = CausalDensity
        self._call_predicate = _call_predicate
        self.points = points  # the chains' own (a, b, t, counts), for their strokes

    def holds(self, k):
        """Whether the predicate holds for chain ``k`` now (the drawing as it is)."""
        pred = self._pred
        q = self._set_of.get(k)
        if q is None:  # no point: integrate gives 0 without asking the density
            return bool(0.0 < pred._threshold)
        provider = self._provider
        if provider is None:  # (made on first use, then the same one)
            ctx = self._ctx
            provider = ctx.causal_density() if hasattr(ctx, "causal_density") else ctx.density
            self._provider = provider
        if type(provider) is not self._CausalDensity:  # another one: as the general path
            return self._call_predicate(pred, self._chains[k])
        values = provider.prepared_density(self._queries, q)
        if self._kind == 0:  # MEAN: np.mean's sum and division, without its wrappers
            value = float(np.add.reduce(values) / len(values))
        else:
            value = float(self._reduce(values, self._kind, False))
        return bool(value < pred._threshold)


def density_plan(pred, elements, ctx):
    """A :class:`DensityPlan` for ``create(pred, ...)`` over ``elements``, or None.

    It applies to Blender's ``pyDensityUP1D`` left as it is (its ``DensityF1D`` of a
    ``DensityF0D``) over plain Chains of one view map; anything else takes the general path.
    """
    from linework.freestyle.functions import DensityF0D, DensityF1D, _Geom
    from linework.freestyle.predicates import pyDensityUP1D
    from linework.style.curve import Chain, _PointSequence
    from linework.style.density import PreparedQueries
    from linework.style.pieces import curve_points, sample_curves

    if type(pred) is not pyDensityUP1D or type(pred._func) is not DensityF1D:
        return None
    func = pred._func
    if type(func._func) is not DensityF0D:
        return None
    if not elements or any(type(e) is not Chain or e._vm is None for e in elements):
        return None
    vm = elements[0]._vm
    if any(e._vm is not vm for e in elements):
        return None
    try:
        kind = int(func.integration_type)
    except (TypeError, ValueError):
        return None
    sigma = func._func._sigma
    if kind not in range(6) or not (math.isfinite(sigma) and sigma >= 0):
        return None  # (the general path says what is wrong)
    a, b, t, counts = points = curve_points(elements)
    sampling = func._sampling
    if sampling > 0:  # as each chain's points_begin(sampling): chains of 2 points or more
        a, b, t, counts = sample_curves(vm, a, b, t, counts, sampling)
    # the points integrate() asks about: all of them, or the first or the last
    ends = np.cumsum(counts)
    starts = ends - counts
    some = counts > 0
    if kind == 3:  # IntegrationType.FIRST
        rows = starts[some]
    elif kind == 4:  # IntegrationType.LAST
        rows = ends[some] - 1
    else:
        rows = np.arange(int(ends[-1]) if len(ends) else 0)
    q_counts = counts[some] if kind not in (3, 4) else np.ones(int(some.sum()), np.int64)
    xy = _Geom(_PointSequence(vm, a, b, t)).xy(rows)
    queries = PreparedQueries(xy[:, 0], xy[:, 1], q_counts, sigma)
    return DensityPlan(ctx, pred, elements, queries, counts, kind, points)
