"""A style module for showing the media and textures of the mark backend.

The medium and the texture come from the environment (``LINEWORK_MEDIUM``: opaque, humid or
dry; ``LINEWORK_TEXTURE``: a built-in texture name, or empty for none), so that one module
draws every variant; ``examples/render_media.sh`` renders them all. Thick, translucent strokes
with sketchy overlaps show how each medium combines marks.
"""

import os

from freestyle.chainingiterators import pySketchyChainSilhouetteIterator
from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import (
    ConstantColorShader,
    IncreasingThicknessShader,
    SamplingShader,
    SpatialNoiseShader,
    StrokeTextureShader,
)
from freestyle.types import Operators

medium = os.environ.get("LINEWORK_MEDIUM", "opaque")
texture = os.environ.get("LINEWORK_TEXTURE") or None

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(pySketchyChainSilhouetteIterator(2, True))
Operators.create(
    TrueUP1D(),
    [
        SamplingShader(3),
        SpatialNoiseShader(6, 150, 2, True, True),
        IncreasingThicknessShader(3, 10),
        ConstantColorShader(0.15, 0.2, 0.45, 0.6),
        StrokeTextureShader(texture, medium),
    ],
)
