"""Figs. 4-5, module 2 of 3: sketchy guiding lines, split at points of high curvature.

Grabli et al. (2004), §2.2 and Figs. 4-5: "the second module selects all visible edges,
chains edges along silhouettes, splits chains of edges at points of high curvature, alters
the stroke geometry making them tangent to their center, assigns a sketchy texture and
standard thickness". Chains are split recursively at their point of highest 2D curvature
(``recursive_split`` minimising ``pyInverseCurvature2DAngleF0D``, the split point kept in the
middle half by ``MiddleUP0D`` defined here) while longer than 60 pixels; each piece is
then replaced by its straight guiding line (``GuidingLinesShader``), stretched a little
past its ends and roughened with noise, in a light pencil tone.

Render on the engine (Fig. 4) and on two other models (Fig. 5), from the repository root,
after ``python examples/make_scenes.py /tmp/lw_scenes``::

    linework render /tmp/lw_scenes/engine.json -s styles/fig04_1_external_contour.py \
        -s styles/fig04_2_sketchy_guiding_lines.py -s styles/fig04_3_smooth_inner_lines.py \
        -o docs/figures/fig04_engine.png
    linework render /work/ref/scenes/bunny.json -s styles/fig04_1_external_contour.py \
        -s styles/fig04_2_sketchy_guiding_lines.py -s styles/fig04_3_smooth_inner_lines.py \
        -o docs/figures/fig05_bunny.png
    linework render /work/ref/scenes/mech.json -s styles/fig04_1_external_contour.py \
        -s styles/fig04_2_sketchy_guiding_lines.py -s styles/fig04_3_smooth_inner_lines.py \
        -o docs/figures/fig05_mech.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.functions import pyInverseCurvature2DAngleF0D
from freestyle.predicates import (
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP1D,
    pyHigherLengthUP1D,
)
from freestyle.shaders import (
    BackboneStretcherShader,
    ConstantColorShader,
    ConstantThicknessShader,
    GuidingLinesShader,
    SamplingShader,
    SpatialNoiseShader,
)
from freestyle.types import Operators, UnaryPredicate0D


class MiddleUP0D(UnaryPredicate0D):
    """True at the points whose parameter u along their chain lies in [lo, hi]."""

    def __init__(self, lo, hi):
        UnaryPredicate0D.__init__(self)
        self._lo, self._hi = lo, hi

    def __call__(self, inter):
        return self._lo <= inter.u <= self._hi


visible = QuantitativeInvisibilityUP1D(0)
Operators.select(visible)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(visible))
Operators.recursive_split(
    pyInverseCurvature2DAngleF0D(), MiddleUP0D(0.25, 0.75), pyHigherLengthUP1D(60), 2
)
shaders = [
    SamplingShader(3),
    GuidingLinesShader(0),
    BackboneStretcherShader(6),
    SpatialNoiseShader(1.5, 40, 2, True, True),
    ConstantThicknessShader(1.2),
    ConstantColorShader(0.45, 0.45, 0.5, 0.8),
]
Operators.create(TrueUP1D(), shaders)
