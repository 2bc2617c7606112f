"""``freestyle.predicates``: unary and binary predicates on points and lines."""

from __future__ import annotations

import numpy as np

from linework.freestyle.functions import QuantitativeInvisibilityF1D
from linework.freestyle.types import (
    BinaryPredicate1D,
    UnaryPredicate0D,
    UnaryPredicate1D,
)


class TrueUP1D(UnaryPredicate1D):
    """Always true."""

    def __call__(self, inter):
        return True

    def _evaluate_viewedges(self, ctx, idx):
        return np.ones(len(idx), bool)


class FalseUP1D(UnaryPredicate1D):
    """Always false."""

    def __call__(self, inter):
        return False

    def _evaluate_viewedges(self, ctx, idx):
        return np.zeros(len(idx), bool)


class TrueUP0D(UnaryPredicate0D):
    """Always true."""

    def __call__(self, it):
        return True


class FalseUP0D(UnaryPredicate0D):
    """Always false."""

    def __call__(self, it):
        return False


class NotUP1D(UnaryPredicate1D):
    """The negation of a unary 1D predicate."""

    def __init__(self, predicate):
        self._p = predicate

    def __call__(self, inter):
        return not self._p(inter)

    def _evaluate_viewedges(self, ctx, idx):
        fast = getattr(self._p, "_evaluate_viewedges", None)
        if fast is None:
            return np.array([not self._p(e) for e in _edges(ctx, idx)], bool)
        return ~np.asarray(fast(ctx, idx), bool)


class AndUP1D(UnaryPredicate1D):
    """Both unary 1D predicates hold."""

    def __init__(self, first, second):
        self._a, self._b = first, second

    def __call__(self, inter):
        return bool(self._a(inter)) and bool(self._b(inter))


class OrUP1D(UnaryPredicate1D):
    """Either unary 1D predicate holds."""

    def __init__(self, first, second):
        self._a, self._b = first, second

    def __call__(self, inter):
        return bool(self._a(inter)) or bool(self._b(inter))


class QuantitativeInvisibilityUP1D(UnaryPredicate1D):
    """The element's quantitative invisibility equals ``qi`` (default 0: visible)."""

    def __init__(self, qi=0):
        self._qi = int(qi)

    def __call__(self, inter):
        return QuantitativeInvisibilityF1D()(inter) == self._qi

    def _evaluate_viewedges(self, ctx, idx):
        return ctx.viewmap.ve_qi[idx] == self._qi


class TrueBP1D(BinaryPredicate1D):
    """Always true."""

    def __call__(self, a, b):
        return True


class FalseBP1D(BinaryPredicate1D):
    """Always false."""

    def __call__(self, a, b):
        return False


def _edges(ctx, idx):
    from linework.style.elements import ViewEdge

    return [ViewEdge(ctx.viewmap, int(i)) for i in idx]


__all__ = [
    "AndUP1D",
    "FalseBP1D",
    "FalseUP0D",
    "FalseUP1D",
    "NotUP1D",
    "OrUP1D",
    "QuantitativeInvisibilityUP1D",
    "TrueBP1D",
    "TrueUP0D",
    "TrueUP1D",
]
