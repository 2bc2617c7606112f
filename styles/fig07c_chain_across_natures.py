"""Fig. 7 (c): chaining across natures and occlusions, on the same object.

Grabli et al. (2004), §3.1 and Fig. 7: chaining may be "unconstrained", so that a chain that
starts on a selected edge goes on through edges that were not selected. The chains start on
the visible lines but follow any edge of the same object (``SameObjectChainingIterator``,
defined here, not restricted to the selection), whatever its nature (silhouette into crease
into border) and its visibility, up to a length of 600 pixels. The
hidden stretches are then left undrawn (``HideOccludedShader``, defined here, clears
``attribute.visible`` where the quantitative invisibility is not 0): one colour continues on
both sides of a gap, showing one stroke running behind the occluder.

Render the three figures (from the repository root)::

    linework render /work/ref/scenes/mech.json -s styles/fig07a_chain_per_viewedge.py \
        -o docs/figures/fig07a_per_viewedge.png
    linework render /work/ref/scenes/mech.json -s styles/fig07b_chain_silhouettes.py \
        -o docs/figures/fig07b_silhouettes.png
    linework render /work/ref/scenes/mech.json -s styles/fig07c_chain_across_natures.py \
        -o docs/figures/fig07c_across_natures.png
"""

from freestyle.functions import QuantitativeInvisibilityF0D
from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import ConstantThicknessShader, SamplingShader
from freestyle.types import (
    AdjacencyIterator,
    ChainingIterator,
    Interface0DIterator,
    Operators,
    StrokeShader,
)


class PaletteColorShader(StrokeShader):
    """Gives each new stroke the next colour of a fixed palette (strokes are told apart)."""

    COLORS = (
        (0.85, 0.1, 0.1), (0.1, 0.45, 0.85), (0.1, 0.65, 0.2), (0.9, 0.55, 0.0),
        (0.55, 0.2, 0.75), (0.0, 0.65, 0.7), (0.8, 0.2, 0.6), (0.45, 0.35, 0.2),
    )  # fmt: skip

    def __init__(self):
        StrokeShader.__init__(self)
        self._count = 0

    def shade(self, stroke):
        r, g, b = self.COLORS[self._count % len(self.COLORS)]
        self._count += 1
        for sv in stroke:
            sv.attribute.color = (r, g, b)


class HideOccludedShader(StrokeShader):
    """Hides the vertices that something occludes (quantitative invisibility > 0)."""

    def __init__(self):
        StrokeShader.__init__(self)
        self._qi = QuantitativeInvisibilityF0D()

    def shade(self, stroke):
        it = Interface0DIterator(stroke.stroke_vertices_begin())
        for sv in stroke:
            if self._qi(it) > 0:
                sv.attribute.visible = False
            it.increment()


class SameObjectChainingIterator(ChainingIterator):
    """Chains to the next ViewEdge of the same object, whatever its nature or visibility.

    Among the candidates on the same object, one of the current edge's nature is preferred
    (a silhouette goes on as a silhouette where it can). Edges outside the selection may be
    taken; each edge is chained once. A chain stops once longer than ``max_length`` pixels.
    """

    def __init__(self, max_length):
        ChainingIterator.__init__(self, False, True, None, True)
        self._max_length = max_length
        self._walked = 0.0

    def init(self):
        self._walked = 0.0

    def traverse(self, iter):
        current = self.current_edge
        winner = None
        it = AdjacencyIterator(iter)
        while not it.is_end:
            ve = it.object
            if ve.viewshape.id == current.viewshape.id:
                same_nature = (ve.nature & current.nature) != 0
                if winner is None or (same_nature and not (winner.nature & current.nature)):
                    winner = ve
            it.increment()
        if winner is not None:
            self._walked += winner.length_2d
            if self._walked > self._max_length:
                return None
        return winner


Operators.select(QuantitativeInvisibilityUP1D(0))
# unrestricted: a chain may leave the selection (hidden lines, any nature) but not its object
Operators.bidirectional_chain(SameObjectChainingIterator(600))
shaders = [
    SamplingShader(2),
    ConstantThicknessShader(3),
    PaletteColorShader(),
    HideOccludedShader(),
]
Operators.create(TrueUP1D(), shaders)
