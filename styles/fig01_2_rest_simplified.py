"""Fig. 1, layer 2 of 5: the rest of the engine, simplified to its longest strokes.

Grabli et al. (2004), Fig. 1: "the remainder of the scene is simplified, drawing only the
longest strokes in a lighter tone". The emphasised parts are the block and the pulley; the
rest (the three cylinders and the pipe) keeps only its visible lines, chained along
silhouettes and creases, sorted longest first (``pyLengthBP1D``), of which the first eight
are drawn (``pyNFirstUP1D``) in a light grey.

Render the whole figure: see ``fig01_1_construction_lines.py``::

    linework render /tmp/lw_scenes/engine.json -s styles/fig01_1_construction_lines.py \
        -s styles/fig01_2_rest_simplified.py -s styles/fig01_3_hidden_by_others.py \
        -s styles/fig01_4_self_occluded_dashed.py -s styles/fig01_5_silhouettes_creases.py \
        -o docs/figures/fig01_engine.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (
    AndUP1D,
    NotUP1D,
    ObjectNamesUP1D,
    QuantitativeInvisibilityUP1D,
    pyLengthBP1D,
    pyNFirstUP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    TipRemoverShader,
)
from freestyle.types import Operators

EMPHASISED = ("block", "pulley")
N_LONGEST = 8

rest = AndUP1D(QuantitativeInvisibilityUP1D(0), ObjectNamesUP1D(EMPHASISED, True))
Operators.select(rest)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(rest))
Operators.sort(pyLengthBP1D())  # longest first, so that pyNFirstUP1D keeps the longest
shaders = [
    SamplingShader(3),
    TipRemoverShader(2),
    ConstantThicknessShader(2.0),
    ConstantColorShader(0.62, 0.62, 0.62, 1.0),
]
Operators.create(pyNFirstUP1D(N_LONGEST), shaders)
