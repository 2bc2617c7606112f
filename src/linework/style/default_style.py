"""The style module ``linework render`` uses when none is given: visible lines, chained along
silhouettes, drawn in black at a constant thickness."""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import ConstantColorShader, ConstantThicknessShader, SamplingShader
from freestyle.types import Operators

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.create(
    TrueUP1D(),
    [SamplingShader(2.0), ConstantThicknessShader(1.5), ConstantColorShader(0.0, 0.0, 0.0)],
)
