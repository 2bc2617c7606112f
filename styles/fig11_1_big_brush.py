"""Fig. 11, layer 1 of 2: the big brush of a Japanese ink drawing.

Grabli et al. (2004), §6 and Fig. 11: "an attempt to imitate the Japanese line-drawing style
using two style modules simulating different brushes. Both use line shortening and stroke
tapering. The large brush layer also uses density evaluation to avoid clutter."

The visible silhouettes are chained, cut at their sharpest turn (in the middle half of the
chain) while they wind through more than three quarter turns of high curvature
(``pyHigherNumberOfTurnsUP1D``), and only pieces longer than 80 pixels are kept, longest
first. A piece is drawn only where the ink already laid down is sparse
(``DensityLowerThanUP1D``: causal density, the strokes made so far counted). Each stroke is
smoothed into a Bézier curve, shortened by 12 pixels at each end (``TipRemoverShader``),
given a broad calligraphic width (``CalligraphicShader``) and tapered to fine tips
(``TaperShader``, defined here), in a dark ink.

Render (from the repository root)::

    linework render /work/ref/scenes/bunny.json -s styles/fig11_1_big_brush.py \
        -s styles/fig11_2_small_brush.py -o docs/figures/fig11_japanese_brush.png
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
    """Multiplies the thickness by a tip profile: (4 u (1 - u)) ** exponent, u the
    stroke parameter, so that the stroke swells from fine tips to its middle (the pressure
    of a brush put down and lifted).

    Parameters
    ----------
    exponent : float
        Smaller: fuller strokes with short tips.
    """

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
Operators.select(pyHigherLengthUP1D(80))
Operators.sort(pyLengthBP1D())
shaders = [
    SamplingShader(5),
    BezierCurveShader(3),
    SamplingShader(2),
    TipRemoverShader(12),
    CalligraphicShader(3.0, 14.0, Vector((1.0, 1.0)), False),
    TaperShader(0.6),
    ConstantColorShader(0.06, 0.05, 0.08, 0.92),
]
Operators.create(DensityLowerThanUP1D(0.2, 6.0), shaders)
