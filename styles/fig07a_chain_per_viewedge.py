"""Fig. 7 (a): no chaining, one stroke per ViewEdge.

Grabli et al. (2004), §3.1 and Fig. 7 compare chaining rules on the same selection. Here the
visible lines are not chained at all: the stopping predicate ``TrueUP1D`` ends every chain
at its first ViewEdge, so each ViewEdge (the line between two view vertices: a T-vertex, a
cusp, a corner where natures meet) becomes its own stroke. Each stroke gets the next colour
of a palette and loses 3 pixels at each tip, so that where one stroke ends and the next
begins shows.

Render the three figures (from the repository root)::

    linework render /work/ref/scenes/mech.json -s styles/fig07a_chain_per_viewedge.py \
        -o docs/figures/fig07a_per_viewedge.png
    linework render /work/ref/scenes/mech.json -s styles/fig07b_chain_silhouettes.py \
        -o docs/figures/fig07b_silhouettes.png
    linework render /work/ref/scenes/mech.json -s styles/fig07c_chain_across_natures.py \
        -o docs/figures/fig07c_across_natures.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import ConstantThicknessShader, SamplingShader, TipRemoverShader
from freestyle.types import Operators, StrokeShader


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


Operators.select(QuantitativeInvisibilityUP1D(0))
# a stopping predicate that always holds: every chain is the single ViewEdge it starts on
Operators.bidirectional_chain(ChainSilhouetteIterator(), TrueUP1D())
shaders = [
    SamplingShader(2),
    TipRemoverShader(3),
    ConstantThicknessShader(3),
    PaletteColorShader(),
]
Operators.create(TrueUP1D(), shaders)
