"""``freestyle.types``: the elements, iterators, operators and rule bases of the API."""

from __future__ import annotations

import numpy as np

from linework.style.context import current_context
from linework.style.curve import (
    Chain,
    Curve,
    CurvePoint,
    MediumType,
    Stroke,
    StrokeAttribute,
    StrokeVertex,
)
from linework.style.elements import (
    FEdge,
    FEdgeSharp,
    FEdgeSmooth,
    Id,
    Interface0D,
    Interface1D,
    Material,
    Nature,
    NonTVertex,
    SShape,
    SVertex,
    TVertex,
    ViewEdge,
    ViewShape,
    ViewVertex,
)
from linework.style.iterators import (
    AdjacencyIterator,
    BBox,
    ChainingIterator,
    CurvePointIterator,
    Interface0DIterator,
    Iterator,
    StrokeVertexIterator,
    SVertexIterator,
    ViewEdgeIterator,
    orientedViewEdgeIterator,
)
from linework.style.noise import Noise
from linework.style.operators import Operators
from linework.style.vector import Vector


class IntegrationType(int):
    """How a 1D function integrates a 0D function over an element's points."""


IntegrationType.MEAN = IntegrationType(0)
IntegrationType.MIN = IntegrationType(1)
IntegrationType.MAX = IntegrationType(2)
IntegrationType.FIRST = IntegrationType(3)
IntegrationType.LAST = IntegrationType(4)
# linework's addition (§2.6 of the paper names it among the statistics): how much the values
# vary along the element, their (population) variance
IntegrationType.VARIANCE = IntegrationType(5)


class _Rule:
    """Common base: a ``name`` (the class name) and a clear error when not defined."""

    @property
    def name(self):
        return type(self).__name__

    def __call__(self, *args):
        raise NotImplementedError(f"{self.name} does not define __call__")


class UnaryPredicate0D(_Rule):
    """A test on a point, given as an Interface0DIterator (its 1D element is the context)."""


class UnaryPredicate1D(_Rule):
    """A test on a 1D element (ViewEdge, Chain, Stroke …)."""


class BinaryPredicate0D(_Rule):
    """A relation between two points."""


class BinaryPredicate1D(_Rule):
    """A relation between two 1D elements (``sort`` uses it as "comes before")."""


class UnaryFunction0D(_Rule):
    """A value at a point, given as an Interface0DIterator."""


class UnaryFunction1D(_Rule):
    """A value of a 1D element, integrating a 0D function over its points.

    Parameters
    ----------
    integration_type : IntegrationType
        MEAN (default), MIN, MAX, FIRST or LAST.
    """

    def __init__(self, integration_type=IntegrationType.MEAN):
        self._integration = IntegrationType(int(integration_type))

    @property
    def integration_type(self):
        return getattr(self, "_integration", IntegrationType.MEAN)

    @integration_type.setter
    def integration_type(self, value):
        self._integration = IntegrationType(int(value))


def _typed(base, name, doc):
    return type(name, (base,), {"__doc__": doc, "__module__": __name__})


UnaryFunction0DDouble = _typed(
    UnaryFunction0D, "UnaryFunction0DDouble", "A 0D function returning a float."
)
UnaryFunction0DEdgeNature = _typed(
    UnaryFunction0D, "UnaryFunction0DEdgeNature", "A 0D function returning a Nature."
)
UnaryFunction0DFloat = _typed(
    UnaryFunction0D, "UnaryFunction0DFloat", "A 0D function returning a float."
)
UnaryFunction0DId = _typed(UnaryFunction0D, "UnaryFunction0DId", "A 0D function returning an Id.")
UnaryFunction0DMaterial = _typed(
    UnaryFunction0D, "UnaryFunction0DMaterial", "A 0D function returning a Material."
)
UnaryFunction0DUnsigned = _typed(
    UnaryFunction0D, "UnaryFunction0DUnsigned", "A 0D function returning an int."
)
UnaryFunction0DVec2f = _typed(
    UnaryFunction0D, "UnaryFunction0DVec2f", "A 0D function returning a 2D Vector."
)
UnaryFunction0DVec3f = _typed(
    UnaryFunction0D, "UnaryFunction0DVec3f", "A 0D function returning a 3D Vector."
)
UnaryFunction0DVectorViewShape = _typed(
    UnaryFunction0D,
    "UnaryFunction0DVectorViewShape",
    "A 0D function returning a list of ViewShapes.",
)
UnaryFunction0DViewShape = _typed(
    UnaryFunction0D, "UnaryFunction0DViewShape", "A 0D function returning a ViewShape."
)
UnaryFunction1DDouble = _typed(
    UnaryFunction1D, "UnaryFunction1DDouble", "A 1D function returning a float."
)
UnaryFunction1DEdgeNature = _typed(
    UnaryFunction1D, "UnaryFunction1DEdgeNature", "A 1D function returning a Nature."
)
UnaryFunction1DFloat = _typed(
    UnaryFunction1D, "UnaryFunction1DFloat", "A 1D function returning a float."
)
UnaryFunction1DUnsigned = _typed(
    UnaryFunction1D, "UnaryFunction1DUnsigned", "A 1D function returning an int."
)
UnaryFunction1DVec2f = _typed(
    UnaryFunction1D, "UnaryFunction1DVec2f", "A 1D function returning a 2D Vector."
)
UnaryFunction1DVec3f = _typed(
    UnaryFunction1D, "UnaryFunction1DVec3f", "A 1D function returning a 3D Vector."
)
UnaryFunction1DVectorViewShape = _typed(
    UnaryFunction1D,
    "UnaryFunction1DVectorViewShape",
    "A 1D function returning a list of ViewShapes.",
)
UnaryFunction1DVoid = _typed(
    UnaryFunction1D, "UnaryFunction1DVoid", "A 1D function run for its effect."
)


class StrokeShader(_Rule):
    """Changes a stroke: its geometry, attributes or mark. Subclasses define ``shade``."""

    def shade(self, stroke):
        raise NotImplementedError(f"{self.name} does not define shade()")


class ViewMap:
    """The view map of the running style module, as Freestyle exposes it."""

    def __init__(self):
        self._vm = current_context().viewmap

    @property
    def scene_bbox(self):
        lo, hi = self._vm.scene.mesh.bounds
        return BBox(Vector(lo), Vector(hi))

    def get_closest_viewedge(self, x, y):
        vm = self._vm
        fe = self._closest_fedge_index(x, y)
        return None if fe is None else ViewEdge(vm, int(vm.fe_viewedge[fe]))

    def get_closest_fedge(self, x, y):
        fe = self._closest_fedge_index(x, y)
        return None if fe is None else FEdge.make(self._vm, fe)

    def _closest_fedge_index(self, x, y):
        vm = self._vm
        if vm.n_fedges == 0:
            return None
        p = vm.sv_point2d[:, :2]
        a, b = p[vm.fe_vertices[:, 0]], p[vm.fe_vertices[:, 1]]
        q = np.array([x, y], float)
        d = b - a
        den = np.einsum("ij,ij->i", d, d)
        t = np.clip(
            np.divide(np.einsum("ij,ij->i", q - a, d), den, out=np.zeros(len(d)), where=den > 0),
            0,
            1,
        )
        dist = np.linalg.norm(a + t[:, None] * d - q, axis=1)
        return int(np.argmin(dist))


__all__ = [
    "AdjacencyIterator", "BBox", "BinaryPredicate0D", "BinaryPredicate1D", "Chain",
    "ChainingIterator", "Curve", "CurvePoint", "CurvePointIterator", "FEdge", "FEdgeSharp",
    "FEdgeSmooth", "Id", "IntegrationType", "Interface0D", "Interface0DIterator", "Interface1D",
    "Iterator", "Material", "MediumType", "Nature", "Noise", "NonTVertex", "Operators", "SShape",
    "SVertex", "SVertexIterator", "Stroke", "StrokeAttribute", "StrokeShader", "StrokeVertex",
    "StrokeVertexIterator", "TVertex", "UnaryFunction0D", "UnaryFunction0DDouble",
    "UnaryFunction0DEdgeNature", "UnaryFunction0DFloat", "UnaryFunction0DId",
    "UnaryFunction0DMaterial", "UnaryFunction0DUnsigned", "UnaryFunction0DVec2f",
    "UnaryFunction0DVec3f", "UnaryFunction0DVectorViewShape", "UnaryFunction0DViewShape",
    "UnaryFunction1D", "UnaryFunction1DDouble", "UnaryFunction1DEdgeNature",
    "UnaryFunction1DFloat", "UnaryFunction1DUnsigned", "UnaryFunction1DVec2f",
    "UnaryFunction1DVec3f", "UnaryFunction1DVectorViewShape", "UnaryFunction1DVoid",
    "UnaryPredicate0D", "UnaryPredicate1D", "ViewEdge", "ViewEdgeIterator", "ViewMap",
    "ViewShape", "ViewVertex", "orientedViewEdgeIterator",
]  # fmt: skip
