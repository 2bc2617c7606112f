"""Fig. 1, layer 1 of 5: sketchy construction lines under the engine.

Grabli et al. (2004), Fig. 1: the engine is drawn with five style modules. This first layer
lays down light, thin "construction lines": every visible silhouette is chained three times
(``pySketchyChainSilhouetteIterator``, which lets a chain reuse ViewEdges), each pass gets its
own spatial noise and a stretched backbone, so the strokes overshoot their corners as in a
pencil under-drawing.

Render the whole figure (from the repository root, after
``python examples/make_scenes.py /tmp/lw_scenes``)::

    linework render /tmp/lw_scenes/engine.json -s styles/fig01_1_construction_lines.py \
        -s styles/fig01_2_rest_simplified.py -s styles/fig01_3_hidden_by_others.py \
        -s styles/fig01_4_self_occluded_dashed.py -s styles/fig01_5_silhouettes_creases.py \
        -o docs/figures/fig01_engine.png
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
# three rounds over each chain: overlapping strokes, the look of repeated pencil passes
Operators.bidirectional_chain(pySketchyChainSilhouetteIterator(3, True), NotUP1D(visible))
shaders = [
    SamplingShader(4),
    SpatialNoiseShader(4, 80, 2, True, True),
    SmoothingShader(60, 0.1, 0, 0.2, 0, 0, 0, 1),
    BackboneStretcherShader(14),  # overshoot the corners: construction lines cross there
    ConstantThicknessShader(0.8),
    ConstantColorShader(0.55, 0.6, 0.7, 0.6),
]
Operators.create(TrueUP1D(), shaders)
