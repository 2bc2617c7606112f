"""A chain: the visible external contour drawn as a pattern brush with corner tiles.

The visible external contour (as in ``skeletal_rope_outline.py``) is chained across natures
and objects, given a constant 11 px width, and drawn with linework's
``SkeletalStrokeShader``: the built-in ``chain`` definition (a flat link and the halves of the
next one seen edge on) repeated every 26 px as the side tile of a pattern brush, the gaps
spread so that the links end flush with the corners. ``chain`` names ``chain_corner`` (a
round ring) as its outer and inner corner tiles (``meta["pattern"]``), so every corner of the
contour that turns by more than 40° gets a ring centred on it, bent round the corner, and
the links run straight between the rings. Not smoothed: smoothing would round the corners
off (a rounded corner still counts while it turns within half a ring).

Render, from the repository root::

    linework render /work/ref/scenes/mech.json -s styles/skeletal_chain_pattern.py \
        -o docs/gallery/chain_pattern.png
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
    ConstantThicknessShader(11.0),
    ConstantColorShader(0.2, 0.2, 0.25, 1.0),
    SkeletalStrokeShader("chain", fit="repeat", repeat=26.0, remainder="space",
                         corner_angle=40.0),
]
Operators.create(TrueUP1D(), shaders)
