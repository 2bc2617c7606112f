"""Fig. 14, module 6 of 8 (long strokes): long flowing silhouettes in a lighter blue.

Grabli et al. (2004), §6 and Fig. 14: "a complex style made of eight style modules". Three
draw a blueprint (two build bounding shapes out of strokes, a coarse approximation of the
shape; one draws temporary pencil strokes with smoothing and noise); two "mark the
beginning of [the] definitive drawing, by selecting small strokes (among silhouettes and
suggestive contours) in high density areas and displaying them in a dark tone"; the last
three "display longer strokes in a lighter tone, also using density information and a fade
along the Y axis". The colours are blueprint blues.

This module: the visible silhouettes, chained, cut only at their sharpest turns, the pieces
longer than 60 pixels drawn longest first as smooth flowing strokes in a lighter blue,
where the drawing so far is not already dense (``DensityLowerThanUP1D``: causal density,
the dark short strokes of modules 4-5 counted), fading towards the bottom of the picture
(``FadeAlongYShader``, defined here).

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
    pyParameterUP0D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    SmoothingShader,
)
from freestyle.types import Nature, Operators, StrokeShader


class FadeAlongYShader(StrokeShader):
    """Multiplies the alpha by a ramp along the picture's Y axis: full at ``y_full`` and
    above, ``low`` at ``y_faint`` and below (pixels, Freestyle's y going up).

    Parameters
    ----------
    y_full, y_faint : float
    low : float
    """

    def __init__(self, y_full, y_faint, low):
        StrokeShader.__init__(self)
        self._y1, self._y0, self._low = float(y_full), float(y_faint), float(low)

    def shade(self, stroke):
        for sv in stroke:
            u = (sv.point[1] - self._y0) / (self._y1 - self._y0)
            u = min(max(u, 0.0), 1.0)
            sv.attribute.alpha = sv.attribute.alpha * (self._low + u * (1.0 - self._low))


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
Operators.recursive_split(
    pyInverseCurvature2DAngleF0D(), pyParameterUP0D(0.2, 0.8), pyHigherNumberOfTurnsUP1D(3, 0.5), 2
)
Operators.select(pyHigherLengthUP1D(60))
Operators.sort(pyLengthBP1D())
shaders = [
    SamplingShader(2),
    SmoothingShader(100, 0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0),
    ConstantThicknessShader(2.2),
    TaperShader(0.4),
    ConstantColorShader(0.25, 0.42, 0.72, 0.85),
    FadeAlongYShader(420, 120, 0.25),
]
Operators.create(DensityLowerThanUP1D(0.3, 3.0), shaders)
