"""Fig. 11, layer 2 of 2: the small brush of a Japanese ink drawing.

Grabli et al. (2004), §6 and Fig. 11 (see ``fig11_1_big_brush.py``). The second brush
draws the visible lines the big brush left: every visible line, chained, cut at sharp
turns, shortened by 4 pixels at each end and tapered, thin, where the causal density (the
big brush's strokes and this brush's own) is still low, in a lighter ink.

Render (from the repository root)::

    linework render /work/ref/scenes/bunny.json -s styles/fig11_1_big_brush.py \
        -s styles/fig11_2_small_brush.py -o docs/figures/fig11_japanese_brush.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.functions import pyInverseCurvature2DAngleF0D
from freestyle.predicates import (
    DensityLowerThanUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    pyHigherLengthUP1D,
    pyHigherNumberOfTurnsUP1D,
    pyLengthBP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    SmoothingShader,
    TipRemoverShader,
)
from freestyle.types import Operators, StrokeShader, UnaryPredicate0D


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


visible = QuantitativeInvisibilityUP1D(0)
Operators.select(visible)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(visible))
Operators.recursive_split(
    pyInverseCurvature2DAngleF0D(), MiddleUP0D(0.2, 0.8), pyHigherNumberOfTurnsUP1D(2, 0.4), 2
)
Operators.select(pyHigherLengthUP1D(30))
Operators.sort(pyLengthBP1D())
shaders = [
    SamplingShader(2),
    SmoothingShader(60, 0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0),
    TipRemoverShader(4),
    ConstantThicknessShader(3.0),
    TaperShader(0.8),
    ConstantColorShader(0.25, 0.22, 0.25, 0.85),
]
Operators.create(DensityLowerThanUP1D(0.25, 4.0), shaders)
