"""Fig. 14, module 3 of 8 (blueprint): temporary pencil strokes.

Grabli et al. (2004), §6 and Fig. 14: "a complex style made of eight style modules". Three
draw a blueprint (two build bounding shapes out of strokes, a coarse approximation of the
shape; one draws temporary pencil strokes with smoothing and noise); two "mark the
beginning of [the] definitive drawing, by selecting small strokes (among silhouettes and
suggestive contours) in high density areas and displaying them in a dark tone"; the last
three "display longer strokes in a lighter tone, also using density information and a fade
along the Y axis". The colours are blueprint blues.

This module: "temporary pencil strokes, trying to mimic hand-drawn style by making use of
smoothing and noising shaders". Every visible line is chained twice
(``pySketchyChainSilhouetteIterator(2)``), each pass smoothed, noised and stretched past its
ends, very thin and pale.

Render the eight modules into one picture (from the repository root; suggestive contours
on)::

    linework render /work/ref/scenes/bunny.json --suggestive \
        -s styles/fig14_1_blueprint_ellipses.py -s styles/fig14_2_blueprint_squares.py \
        -s styles/fig14_3_construction_lines.py -s styles/fig14_4_short_dense_silhouettes.py \
        -s styles/fig14_5_short_suggestive.py -s styles/fig14_6_long_silhouettes.py \
        -s styles/fig14_7_long_external_contour.py -s styles/fig14_8_long_hidden_hints.py \
        -o docs/figures/fig14_eight_modules.png
"""

from freestyle.chainingiterators import pySketchyChainSilhouetteIterator
from freestyle.predicates import NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import (
    BackboneStretcherShader,
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    SmoothingShader,
    SpatialNoiseShader,
)
from freestyle.types import Operators

visible = QuantitativeInvisibilityUP1D(0)
Operators.select(visible)
Operators.bidirectional_chain(pySketchyChainSilhouetteIterator(2, True), NotUP1D(visible))
shaders = [
    SamplingShader(4),
    SmoothingShader(80, 0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0),
    SpatialNoiseShader(5, 120, 2, True, True),
    BackboneStretcherShader(10),
    ConstantThicknessShader(0.7),
    ConstantColorShader(0.5, 0.6, 0.8, 0.5),
]
Operators.create(TrueUP1D(), shaders)
