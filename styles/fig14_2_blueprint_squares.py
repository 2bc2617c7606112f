"""Fig. 14, module 2 of 8 (blueprint): boxes around the medium-sized lines.

Grabli et al. (2004), §6 and Fig. 14: "a complex style made of eight style modules". Three
draw a blueprint (two build bounding shapes out of strokes, a coarse approximation of the
shape; one draws temporary pencil strokes with smoothing and noise); two "mark the
beginning of [the] definitive drawing, by selecting small strokes (among silhouettes and
suggestive contours) in high density areas and displaying them in a dark tone"; the last
three "display longer strokes in a lighter tone, also using density information and a fade
along the Y axis". The colours are blueprint blues.

This module: the visible silhouettes, chained along their own nature, the ones between 60
and 400 pixels long replaced by the overshooting sides of their bounding box
(``pyBluePrintSquaresShader``), thin and pale: the coarse block-out of the parts.

Render the eight modules into one picture (from the repository root; suggestive contours
on)::

    linework render /work/ref/scenes/bunny.json --suggestive \
        -s styles/fig14_1_blueprint_ellipses.py -s styles/fig14_2_blueprint_squares.py \
        -s styles/fig14_3_construction_lines.py -s styles/fig14_4_short_dense_silhouettes.py \
        -s styles/fig14_5_short_suggestive.py -s styles/fig14_6_long_silhouettes.py \
        -s styles/fig14_7_long_external_contour.py -s styles/fig14_8_long_hidden_hints.py \
        -o docs/figures/fig14_eight_modules.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (
    AndUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP1D,
    pyHigherLengthUP1D,
    pyNatureUP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    pyBluePrintSquaresShader,
    pyPerlinNoise1DShader,
)
from freestyle.types import Nature, Operators

outline = AndUP1D(QuantitativeInvisibilityUP1D(0), pyNatureUP1D(Nature.SILHOUETTE))
Operators.select(outline)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(outline))
Operators.select(AndUP1D(pyHigherLengthUP1D(60), NotUP1D(pyHigherLengthUP1D(400))))
shaders = [
    ConstantThicknessShader(1.0),
    pyBluePrintSquaresShader(1, 12, 4),
    pyPerlinNoise1DShader(0.15, 3, 4),
    ConstantColorShader(0.5, 0.66, 0.88, 0.4),
]
Operators.create(TrueUP1D(), shaders)
