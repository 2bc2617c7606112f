"""Fig. 13: chaining driven by depth, strokes coloured by depth.

Grabli et al. (2004), §6 and Fig. 13: "3D information can be used to drive advanced
chaining, with a chaining rule using depth information", to "draw strokes around
foreground, middle and far distance groups".

``DepthChainingIterator``, defined here, chains the visible lines of every object: at each
view vertex it takes, among the candidate edges, the one whose mean depth (the magnitude of
``GetProjectedZF1D``: the camera-space z, negative in front of the camera) is nearest the
current edge's, whatever its object or nature, and
stops where even that one lies farther in depth than ``max_step``. Chains thus run along
edges at one depth, across objects, and break where the depth jumps. Each stroke is then
coloured by its mean depth (``DepthColorShader``): near in dark red, far in light blue.

Render (from the repository root, after ``python examples/make_scenes.py /tmp/lw_scenes``)::

    linework render /tmp/lw_scenes/engine.json -s styles/fig13_chaining_by_depth.py \
        -o docs/figures/fig13_depth_chaining.png
"""

from freestyle.functions import GetProjectedZF1D
from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import ConstantThicknessShader, SamplingShader
from freestyle.types import (
    AdjacencyIterator,
    ChainingIterator,
    IntegrationType,
    Operators,
    StrokeShader,
)

_projected_z = GetProjectedZF1D(IntegrationType.MEAN)


def depth(inter):
    """Mean distance in front of the camera along a 1D element (camera-space z is negative
    in front of it; its magnitude grows with distance)."""
    return abs(_projected_z(inter))


class DepthChainingIterator(ChainingIterator):
    """Chains to the candidate edge nearest in depth; stops at a jump in depth.

    Parameters
    ----------
    max_step : float
        Largest difference of mean depth between two edges chained one after the other.
    """

    def __init__(self, max_step):
        ChainingIterator.__init__(self, True, True, None, True)
        self._max_step = max_step

    def init(self):
        pass  # nothing to reset per chain (Blender requires the method)

    def traverse(self, iter):
        here = depth(self.current_edge)
        winner, best = None, None
        it = AdjacencyIterator(iter)
        while not it.is_end:
            ve = it.object
            step = abs(depth(ve) - here)
            if best is None or step < best:
                winner, best = ve, step
            it.increment()
        if winner is None or best > self._max_step:
            return None
        return winner


class DepthColorShader(StrokeShader):
    """Colours the stroke by its mean depth, from ``near`` to ``far``.

    Parameters
    ----------
    z_near, z_far : float
        Depths mapped to the two colours (clamped between).
    near, far : tuple of 3 floats
    """

    def __init__(self, z_near, z_far, near, far):
        StrokeShader.__init__(self)
        self._z = (z_near, z_far)
        self._near, self._far = near, far

    def shade(self, stroke):
        z0, z1 = self._z
        u = min(max((depth(stroke) - z0) / (z1 - z0), 0.0), 1.0)
        color = tuple(a + u * (b - a) for a, b in zip(self._near, self._far, strict=True))
        for sv in stroke:
            sv.attribute.color = color


class DepthRange:
    """The range of mean depth over the visible ViewEdges (to scale the colours)."""

    def __init__(self):
        edges = [
            Operators.get_viewedge_from_index(i) for i in range(Operators.get_view_edges_size())
        ]
        values = [depth(ve) for ve in edges if ve.qi == 0]
        self.near, self.far = min(values), max(values)


visible = QuantitativeInvisibilityUP1D(0)
depths = DepthRange()
Operators.select(visible)
Operators.bidirectional_chain(DepthChainingIterator(0.02 * (depths.far - depths.near)))
shaders = [
    SamplingShader(3),
    ConstantThicknessShader(3.0),
    DepthColorShader(depths.near, depths.far, (0.6, 0.05, 0.05), (0.45, 0.7, 0.95)),
]
Operators.create(TrueUP1D(), shaders)
