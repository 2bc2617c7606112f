"""Fig. 7 (b): chaining along lines of the same nature (``ChainSilhouetteIterator``).

Grabli et al. (2004), §3.1 and Fig. 7. The visible ViewEdges are chained by the standard
rule: go on through a T-vertex along the same line, and at other vertices to the one next
edge of the same nature (silhouette with silhouette, crease with crease); stop at the first
hidden edge. Strokes now span several ViewEdges (compare Fig. 7 (a)); each gets the next
colour of a palette and loses 3 pixels at each tip.

Render the three figures (from the repository root)::

    linework render /work/ref/scenes/mech.json -s styles/fig07a_chain_per_viewedge.py \
        -o docs/figures/fig07a_per_viewedge.png
    linework render /work/ref/scenes/mech.json -s styles/fig07b_chain_silhouettes.py \
        -o docs/figures/fig07b_silhouettes.png
    linework render /work/ref/scenes/mech.json -s styles/fig07c_chain_across_natures.py \
        -o docs/figures/fig07c_across_natures.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D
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


visible = QuantitativeInvisibilityUP1D(0)
Operators.select(visible)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(visible))
shaders = [
    SamplingShader(2),
    TipRemoverShader(3),
    ConstantThicknessShader(3),
    PaletteColorShader(),
]
Operators.create(TrueUP1D(), shaders)
