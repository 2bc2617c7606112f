"""Fig. 10, layer 1 of 2: the nut's external contour, rippled, before smoothing.

Grabli et al. (2004), Fig. 10 shows a user-defined anisotropic smoothing shader on the
external contour of a gear, without smoothing (top) and with it (bottom). This layer is the
"without": the visible external contour of the nut (a ten-sided prism, with sharp corners),
given a repeatable ripple of 3 pixels (``WavyOffsetShader``, defined here) that stands in
for a noisy outline, drawn thin and light. Layer 2 draws the same rippled contour smoothed.

Render (from the repository root)::

    linework render /work/ref/scenes/nut.json -s styles/fig10_1_contour_rippled.py \
        -s styles/fig10_2_anisotropic_diffusion.py -o docs/figures/fig10_diffusion.png
"""

import numpy as np
from freestyle.chainingiterators import ChainPredicateIterator
from freestyle.predicates import (
    AndUP1D,
    ExternalContourUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueBP1D,
    TrueUP1D,
)
from freestyle.shaders import ConstantColorShader, ConstantThicknessShader, SamplingShader
from freestyle.types import Operators, StrokeShader
from mathutils import Vector


class WavyOffsetShader(StrokeShader):
    """Displaces each vertex along the stroke normal by a fixed sum of two sines of its
    curvilinear abscissa: a repeatable ripple (the same in every module that uses it).

    Parameters
    ----------
    amplitude : float
        Pixels.
    """

    def __init__(self, amplitude):
        StrokeShader.__init__(self)
        self._amplitude = float(amplitude)

    def shade(self, stroke):
        p = np.array([(sv.point[0], sv.point[1]) for sv in stroke])
        if len(p) < 3:
            return
        s = np.array([sv.curvilinear_abscissa for sv in stroke])
        t = np.gradient(p, axis=0)
        t /= np.maximum(np.hypot(t[:, 0], t[:, 1]), 1e-12)[:, None]
        normal = np.column_stack([-t[:, 1], t[:, 0]])
        ripple = np.sin(2 * np.pi * s / 80.0) + 0.5 * np.sin(2 * np.pi * s / 55.0 + 1.3)
        q = p + (self._amplitude * ripple)[:, None] * normal
        for sv, (x, y) in zip(stroke, q, strict=True):
            sv.point = Vector((x, y))
        stroke.update_length()


contour = AndUP1D(QuantitativeInvisibilityUP1D(0), ExternalContourUP1D())
Operators.select(contour)
Operators.bidirectional_chain(ChainPredicateIterator(contour, TrueBP1D()), NotUP1D(contour))
shaders = [
    SamplingShader(2),
    WavyOffsetShader(3.0),
    ConstantThicknessShader(1.5),
    ConstantColorShader(0.85, 0.35, 0.3, 1.0),
]
Operators.create(TrueUP1D(), shaders)
