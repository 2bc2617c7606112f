"""Fig. 14, module 4 of 8 (short strokes): dark short strokes where the view is dense.

Grabli et al. (2004), §6 and Fig. 14: "a complex style made of eight style modules". Three
draw a blueprint (two build bounding shapes out of strokes, a coarse approximation of the
shape; one draws temporary pencil strokes with smoothing and noise); two "mark the
beginning of [the] definitive drawing, by selecting small strokes (among silhouettes and
suggestive contours) in high density areas and displaying them in a dark tone"; the last
three "display longer strokes in a lighter tone, also using density information and a fade
along the Y axis". The colours are blueprint blues.

This module: the visible silhouettes, chained and cut every 18 pixels (``EveryUP0D``,
defined here); the pieces that lie where the view map is dense (its complete density at
level 2 above 0.3: ``pyHighViewMapDensityUP1D``, the a-priori density) are drawn as short,
tapered, dark-blue strokes: the definitive drawing begins in the busy, detailed regions.

Render the eight modules into one picture (from the repository root; suggestive contours
on)::

    linework render /work/ref/scenes/bunny.json --suggestive \
        -s styles/fig14_1_blueprint_ellipses.py -s styles/fig14_2_blueprint_squares.py \
        -s styles/fig14_3_construction_lines.py -s styles/fig14_4_short_dense_silhouettes.py \
        -s styles/fig14_5_short_suggestive.py -s styles/fig14_6_long_silhouettes.py \
        -s styles/fig14_7_long_external_contour.py -s styles/fig14_8_long_hidden_hints.py \
        -o docs/figures/fig14_eight_modules.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (
    AndUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    pyHighViewMapDensityUP1D,
    pyNatureUP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    SpatialNoiseShader,
)
from freestyle.types import (
    Interface0DIterator,
    Nature,
    Operators,
    StrokeShader,
    UnaryPredicate0D,
)


class EveryUP0D(UnaryPredicate0D):
    """True at the first point past every multiple of ``period`` pixels of curvilinear
    abscissa (``Interface0DIterator.t``)."""

    def __init__(self, period):
        UnaryPredicate0D.__init__(self)
        self._period = float(period)

    def __call__(self, inter):
        if inter.is_begin:
            return False
        before = Interface0DIterator(inter)  # a copy, moved one point back
        before.decrement()
        return inter.t // self._period != before.t // self._period


class TaperShader(StrokeShader):
    """Multiplies the thickness by (4 u (1 - u)) ** exponent: fine tips, full middle."""

    def __init__(self, exponent):
        StrokeShader.__init__(self)
        self._exponent = float(exponent)

    def shade(self, stroke):
        for sv in stroke:
            k = max(4.0 * sv.u * (1.0 - sv.u), 0.0) ** self._exponent
            right, left = sv.attribute.thickness
            sv.attribute.thickness = (right * k, left * k)


outline = AndUP1D(QuantitativeInvisibilityUP1D(0), pyNatureUP1D(Nature.SILHOUETTE))
Operators.select(outline)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(outline))
Operators.sequential_split(EveryUP0D(18), 2)
shaders = [
    SamplingShader(2),
    SpatialNoiseShader(1.0, 30, 2, True, True),
    ConstantThicknessShader(2.6),
    TaperShader(0.7),
    ConstantColorShader(0.05, 0.12, 0.35, 0.95),
]
Operators.create(pyHighViewMapDensityUP1D(0.3, 2), shaders)
