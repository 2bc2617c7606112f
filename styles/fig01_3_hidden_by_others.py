"""Fig. 1, layer 3 of 5: lines of the emphasised parts hidden by *other* objects.

Grabli et al. (2004), Fig. 1: "we also draw lines that are hidden by other objects through a
selection using the visibility information about occluders". The selection keeps the
block's and the pulley's lines that are hidden (quantitative invisibility > 0) and that no
part of their own object hides (``NotUP1D(pyIsOccludedByItselfUP1D())``): what the pipe, the
cylinders or the other emphasised part cover. They are drawn thin, solid and mid-grey.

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
    TrueUP1D,
    pyIsOccludedByItselfUP1D,
)
from freestyle.shaders import ConstantColorShader, ConstantThicknessShader, SamplingShader
from freestyle.types import Operators

EMPHASISED = ("block", "pulley")

hidden_by_others = AndUP1D(
    AndUP1D(ObjectNamesUP1D(EMPHASISED), NotUP1D(QuantitativeInvisibilityUP1D(0))),
    NotUP1D(pyIsOccludedByItselfUP1D()),
)
Operators.select(hidden_by_others)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(hidden_by_others))
shaders = [
    SamplingShader(3),
    ConstantThicknessShader(1.2),
    ConstantColorShader(0.35, 0.35, 0.4, 1.0),
]
Operators.create(TrueUP1D(), shaders)
