"""Fig. 14, module 1 of 8 (blueprint): ellipses around the large contours.

Grabli et al. (2004), §6 and Fig. 14: "a complex style made of eight style modules". Three
draw a blueprint (two build bounding shapes out of strokes, a coarse approximation of the
shape; one draws temporary pencil strokes with smoothing and noise); two "mark the
beginning of [the] definitive drawing, by selecting small strokes (among silhouettes and
suggestive contours) in high density areas and displaying them in a dark tone"; the last
three "display longer strokes in a lighter tone, also using density information and a fade
along the Y axis". The colours are blueprint blues.

This module: the visible contours, chained around each object
(``ChainPredicateIterator`` with ``SameShapeIdBP1D``), the ones longer than 200 pixels
replaced by two jittered ellipses fitting their bounding box (``pyBluePrintEllipsesShader``),
roughened with Perlin noise, thin and pale.

Render the eight modules into one picture (from the repository root; suggestive contours
on)::

    linework render /work/ref/scenes/bunny.json --suggestive \
        -s styles/fig14_1_blueprint_ellipses.py -s styles/fig14_2_blueprint_squares.py \
        -s styles/fig14_3_construction_lines.py -s styles/fig14_4_short_dense_silhouettes.py \
        -s styles/fig14_5_short_suggestive.py -s styles/fig14_6_long_silhouettes.py \
        -s styles/fig14_7_long_external_contour.py -s styles/fig14_8_long_hidden_hints.py \
        -o docs/figures/fig14_eight_modules.png
"""

from freestyle.chainingiterators import ChainPredicateIterator
from freestyle.predicates import (
    AndUP1D,
    ContourUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    SameShapeIdBP1D,
    TrueUP1D,
    pyHigherLengthUP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    pyBluePrintEllipsesShader,
    pyPerlinNoise1DShader,
)
from freestyle.types import Operators

contour = AndUP1D(QuantitativeInvisibilityUP1D(0), ContourUP1D())
Operators.select(contour)
Operators.bidirectional_chain(ChainPredicateIterator(contour, SameShapeIdBP1D()), NotUP1D(contour))
Operators.select(pyHigherLengthUP1D(200))
shaders = [
    ConstantThicknessShader(1.2),
    pyBluePrintEllipsesShader(2, 8, 12),
    pyPerlinNoise1DShader(0.1, 4, 4),
    ConstantColorShader(0.45, 0.62, 0.85, 0.45),
]
Operators.create(TrueUP1D(), shaders)
