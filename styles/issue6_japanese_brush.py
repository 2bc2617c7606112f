"""A Japanese ink brush (Grabli et al. 2004, Fig. 11) drawn with a skeletal brush definition.

As ``fig11_1_big_brush.py``: the visible silhouettes are chained, cut at their sharpest turn
while they wind through many high-curvature turns, and only long pieces (over 40 pixels) are
kept, longest first, where the ink laid so far is sparse. Each piece is smoothed, shortened at
both ends, given a swelling calligraphic width (``CalligraphicShader``) tapered to fine tips
(``TaperShader``) and drawn in dark ink with linework's ``SkeletalStrokeShader`` using the
starter library's ``round_brush`` definition stretched over the whole stroke, so the mark has
the soft, slightly uneven edge of a loaded round brush rather than a clean ribbon
(``water_ink`` works too, with a paler wet fringe).

Render, from the repository root::

    linework render /work/ref/scenes/mech.json -s styles/issue6_japanese_brush.py \
        -o docs/gallery/japanese_brush.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.functions import pyInverseCurvature2DAngleF0D
from freestyle.predicates import (
    AndUP1D,
    DensityLowerThanUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    pyHigherLengthUP1D,
    pyHigherNumberOfTurnsUP1D,
    pyLengthBP1D,
    pyNatureUP1D,
)
from freestyle.shaders import (
    BezierCurveShader,
    CalligraphicShader,
    ConstantColorShader,
    SamplingShader,
    SkeletalStrokeShader,
    TipRemoverShader,
)
from freestyle.types import Nature, Operators, StrokeShader, UnaryPredicate0D
from mathutils import Vector


class MiddleUP0D(UnaryPredicate0D):
    """True at the points whose parameter u along their chain lies in [lo, hi]."""

    def __init__(self, lo, hi):
        UnaryPredicate0D.__init__(self)
        self._lo, self._hi = lo, hi

    def __call__(self, inter):
        return self._lo <= inter.u <= self._hi


class TaperShader(StrokeShader):
    """Multiplies the thickness by (4 u (1 - u)) ** exponent: fine tips, a full middle."""

    def __init__(self, exponent):
        StrokeShader.__init__(self)
        self._exponent = float(exponent)

    def shade(self, stroke):
        for sv in stroke:
            u = sv.u
            k = max(4.0 * u * (1.0 - u), 0.0) ** self._exponent
            right, left = sv.attribute.thickness
            sv.attribute.thickness = (right * k, left * k)


outline = AndUP1D(QuantitativeInvisibilityUP1D(0), pyNatureUP1D(Nature.SILHOUETTE))
Operators.select(outline)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(outline))
Operators.recursive_split(
    pyInverseCurvature2DAngleF0D(), MiddleUP0D(0.2, 0.8), pyHigherNumberOfTurnsUP1D(3, 0.5), 2
)
Operators.select(pyHigherLengthUP1D(40))
Operators.sort(pyLengthBP1D())
shaders = [
    SamplingShader(5),
    BezierCurveShader(3),
    SamplingShader(2),
    TipRemoverShader(10),
    CalligraphicShader(3.0, 16.0, Vector((1.0, 1.0)), False),
    TaperShader(0.5),
    ConstantColorShader(0.05, 0.04, 0.07, 0.95),
    SkeletalStrokeShader("round_brush", fit="stretch", colorize="tints"),
]
Operators.create(DensityLowerThanUP1D(0.3, 6.0), shaders)
