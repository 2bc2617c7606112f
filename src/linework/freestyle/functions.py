"""``freestyle.functions``: 0D and 1D functions (values at points and over lines)."""

from __future__ import annotations

import numpy as np

from linework.freestyle.types import (
    CurvePoint,
    IntegrationType,
    Interface0DIterator,
    Nature,
    UnaryFunction0DDouble,
    UnaryFunction0DUnsigned,
    UnaryFunction1DDouble,
    UnaryFunction1DUnsigned,
)
from linework.style.vector import Vector


def integrate(func, it, it_end=None, integration_type=IntegrationType.MEAN):
    """Integrate a 0D function over the points from ``it`` to ``it_end`` (the end if None).

    Parameters
    ----------
    func : UnaryFunction0D
    it, it_end : Interface0DIterator
    integration_type : IntegrationType
        MEAN, MIN, MAX, FIRST or LAST.
    """
    it = Interface0DIterator(it)
    stop = it_end._k if it_end is not None else it._n
    values = []
    while not it.is_end and it._k < stop:
        values.append(func(it))
        it.increment()
    if not values:
        return 0
    kind = int(integration_type)
    if kind == IntegrationType.FIRST:
        return values[0]
    if kind == IntegrationType.LAST:
        return values[-1]
    if kind == IntegrationType.MIN:
        return min(values)
    if kind == IntegrationType.MAX:
        return max(values)
    first = values[0]
    if isinstance(first, Vector):
        return Vector(np.mean([np.asarray(v) for v in values], axis=0))
    return (
        type(first)(sum(values) / len(values))
        if isinstance(first, float)
        else sum(values) / len(values)
    )


def _fedge_at(it):
    """The FEdge that the point at ``it`` lies on (towards the next point)."""
    p = it.object
    fe = getattr(p, "fedge", None)
    if fe is not None:
        return fe
    nxt = it.incremented()
    if not nxt.is_end:
        fe = p.get_fedge(nxt.object)
        if fe is not None:
            return fe
    prv = it.decremented()
    if prv._k >= 0:
        return prv.object.get_fedge(p)
    return None


class QuantitativeInvisibilityF0D(UnaryFunction0DUnsigned):
    """The QI of the ViewEdge that the point lies on."""

    def __call__(self, it):
        fe = _fedge_at(it)
        return fe.viewedge.qi if fe is not None else 0


class QuantitativeInvisibilityF1D(UnaryFunction1DUnsigned):
    """The QI of a 1D element (its ViewEdge's for a ViewEdge, integrated otherwise)."""

    def __call__(self, inter):
        qi = getattr(inter, "qi", None)
        if qi is not None and not callable(qi):
            return qi
        return integrate(
            QuantitativeInvisibilityF0D(), inter.vertices_begin(), None, self.integration_type
        )


class GetProjectedZF0D(UnaryFunction0DDouble):
    """Projected depth (window z in [0, 1]) of the point."""

    def __call__(self, it):
        return it.object.projected_z


class GetProjectedZF1D(UnaryFunction1DDouble):
    """Projected depth integrated over a 1D element."""

    def __call__(self, inter):
        return integrate(GetProjectedZF0D(), inter.vertices_begin(), None, self.integration_type)


__all__ = [
    "CurvePoint",
    "GetProjectedZF0D",
    "GetProjectedZF1D",
    "IntegrationType",
    "Nature",
    "QuantitativeInvisibilityF0D",
    "QuantitativeInvisibilityF1D",
    "Vector",
    "integrate",
]
