"""Fig. 14, module 7 of 8 (long strokes): the external contour as one calligraphic stroke.

Grabli et al. (2004), §6 and Fig. 14: "a complex style made of eight style modules". Three
draw a blueprint (two build bounding shapes out of strokes, a coarse approximation of the
shape; one draws temporary pencil strokes with smoothing and noise); two "mark the
beginning of [the] definitive drawing, by selecting small strokes (among silhouettes and
suggestive contours) in high density areas and displaying them in a dark tone"; the last
three "display longer strokes in a lighter tone, also using density information and a fade
along the Y axis". The colours are blueprint blues.

This module: the external contour, chained all around
(``pyExternalContourChainingIterator``), drawn as long Bézier-smoothed strokes with a
calligraphic width (``CalligraphicShader``) in the lighter blue, fading towards the bottom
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

from freestyle.chainingiterators import pyExternalContourChainingIterator
from freestyle.predicates import (
    AndUP1D,
    ExternalContourUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP1D,
)
from freestyle.shaders import (
    BezierCurveShader,
    CalligraphicShader,
    ConstantColorShader,
    SamplingShader,
)
from freestyle.types import Operators, StrokeShader
from mathutils import Vector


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


contour = AndUP1D(QuantitativeInvisibilityUP1D(0), ExternalContourUP1D())
Operators.select(contour)
Operators.bidirectional_chain(pyExternalContourChainingIterator(), NotUP1D(contour))
shaders = [
    SamplingShader(3),
    BezierCurveShader(3),
    CalligraphicShader(1.0, 4.5, Vector((1.0, 1.0)), False),
    ConstantColorShader(0.2, 0.36, 0.66, 0.9),
    FadeAlongYShader(420, 120, 0.3),
]
Operators.create(TrueUP1D(), shaders)
