"""Technical illustration, layer 2 of 2: visible silhouettes and creases as wood-cut marks.

The visible silhouettes, borders and creases are chained (``ChainSilhouetteIterator``),
lightly resampled and drawn with linework's ``SkeletalStrokeShader`` using the starter
library's ``wood_cut`` definition stretched over each stroke: a black gouged line with the
chipped edges of a wood engraving. Layered over ``issue6_technical_hidden.py``.

Render the whole picture, from the repository root::

    linework render /work/ref/scenes/mech.json -s styles/issue6_technical_hidden.py \
        -s styles/issue6_technical_silhouettes.py -o docs/gallery/technical.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (
    AndUP1D,
    NotUP1D,
    OrUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP1D,
    pyNatureUP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    SkeletalStrokeShader,
)
from freestyle.types import Nature, Operators

lines = AndUP1D(
    QuantitativeInvisibilityUP1D(0),
    OrUP1D(
        OrUP1D(pyNatureUP1D(Nature.SILHOUETTE), pyNatureUP1D(Nature.BORDER)),
        pyNatureUP1D(Nature.CREASE),
    ),
)
Operators.select(lines)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(lines))
shaders = [
    SamplingShader(2),
    ConstantThicknessShader(4.0),
    ConstantColorShader(0.05, 0.05, 0.05, 1.0),
    SkeletalStrokeShader("wood_cut", fit="stretch", colorize="tints"),
]
Operators.create(TrueUP1D(), shaders)
