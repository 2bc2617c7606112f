"""A rope outline: the visible external contour drawn with a skeletal stroke, repeated.

The visible external contour (as in ``fig04_1_external_contour.py``) is chained across
natures and objects, smoothed, given a constant 7 px width, and drawn with linework's
``SkeletalStrokeShader``: the built-in ``taper`` definition (a lens) repeated every 16 px, the
last lens of each stroke stretched to end with it, so the contour reads as a twisted cord of
beads bending round the model. Sharp corners get the skeletal round joints and fold
avoidance. ``SkeletalStrokeShader("rope", fit="repeat", repeat=9.0)`` gives slanted strands
instead.

Render, from the repository root::

    linework render /work/ref/scenes/mech.json -s styles/skeletal_rope_outline.py \
        -o /tmp/rope_mech.png
    linework render -s styles/skeletal_rope_outline.py -o /tmp/rope_demo.png
"""

from freestyle.chainingiterators import ChainPredicateIterator
from freestyle.predicates import (
    AndUP1D,
    ExternalContourUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueBP1D,
    TrueUP1D,
)
from freestyle.shaders import (
    BezierCurveShader,
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    SkeletalStrokeShader,
)
from freestyle.types import Operators

contour = AndUP1D(QuantitativeInvisibilityUP1D(0), ExternalContourUP1D())
Operators.select(contour)
Operators.bidirectional_chain(ChainPredicateIterator(contour, TrueBP1D()), NotUP1D(contour))
shaders = [
    SamplingShader(2),
    BezierCurveShader(2),
    ConstantThicknessShader(7.0),
    ConstantColorShader(0.25, 0.15, 0.05, 1.0),
    SkeletalStrokeShader("taper", fit="repeat", repeat=16.0),
]
Operators.create(TrueUP1D(), shaders)
