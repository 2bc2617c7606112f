"""Sketchy pencil construction lines drawn with a skeletal pencil mark.

As ``fig01_1_construction_lines.py``: every visible line is chained three times
(``pySketchyChainSilhouetteIterator``, which lets a chain reuse ViewEdges), each pass gets its
own spatial noise, smoothing and a stretched backbone so the strokes overshoot their corners
like a pencil under-drawing. Each stroke is drawn thin and grey with linework's
``SkeletalStrokeShader`` using the built-in ``taper`` definition (a lens: the pencil pressed
in the middle and lifted at both ends), its black tinted to the stroke's grey.

Render, from the repository root::

    linework render /work/ref/scenes/mech.json -s styles/issue6_pencil_construction.py \
        -o docs/gallery/pencil_construction.png
"""

from freestyle.chainingiterators import pySketchyChainSilhouetteIterator
from freestyle.predicates import NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import (
    BackboneStretcherShader,
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    SkeletalStrokeShader,
    SmoothingShader,
    SpatialNoiseShader,
)
from freestyle.types import Operators

visible = QuantitativeInvisibilityUP1D(0)
Operators.select(visible)
Operators.bidirectional_chain(pySketchyChainSilhouetteIterator(3, True), NotUP1D(visible))
shaders = [
    SamplingShader(4),
    SpatialNoiseShader(4, 80, 2, True, True),
    SmoothingShader(60, 0.1, 0, 0.2, 0, 0, 0, 1),
    BackboneStretcherShader(12),
    ConstantThicknessShader(1.6),
    ConstantColorShader(0.35, 0.35, 0.38, 0.7),
    SkeletalStrokeShader("taper", fit="stretch", colorize="tints"),
]
Operators.create(TrueUP1D(), shaders)
