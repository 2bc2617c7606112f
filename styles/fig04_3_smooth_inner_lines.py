"""Figs. 4-5, module 3 of 3: the inner lines, smooth, with a smoothly varying width.

Grabli et al. (2004), §2.2 and Figs. 4-5: "the third module selects all visible edges that
are not external contour, chains along silhouettes and crease lines, assigns smoothly
varying width to the strokes". The chains are smoothed (``SmoothingShader``), and their
thickness rises from thin tips to a full middle (``pyNonLinearVaryingThicknessShader``).

Render on the engine (Fig. 4) and on two other models (Fig. 5), from the repository root,
after ``python examples/make_scenes.py /tmp/lw_scenes``::

    linework render /tmp/lw_scenes/engine.json -s styles/fig04_1_external_contour.py \
        -s styles/fig04_2_sketchy_guiding_lines.py -s styles/fig04_3_smooth_inner_lines.py \
        -o docs/figures/fig04_engine.png
    linework render /work/ref/scenes/bunny.json -s styles/fig04_1_external_contour.py \
        -s styles/fig04_2_sketchy_guiding_lines.py -s styles/fig04_3_smooth_inner_lines.py \
        -o docs/figures/fig05_bunny.png
    linework render /work/ref/scenes/mech.json -s styles/fig04_1_external_contour.py \
        -s styles/fig04_2_sketchy_guiding_lines.py -s styles/fig04_3_smooth_inner_lines.py \
        -o docs/figures/fig05_mech.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (
    AndUP1D,
    ExternalContourUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    SamplingShader,
    SmoothingShader,
    pyNonLinearVaryingThicknessShader,
)
from freestyle.types import Operators

inner = AndUP1D(QuantitativeInvisibilityUP1D(0), NotUP1D(ExternalContourUP1D()))
Operators.select(inner)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(inner))
shaders = [
    SamplingShader(2),
    SmoothingShader(100, 0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0),
    pyNonLinearVaryingThicknessShader(0.5, 3.0, 0.6),
    ConstantColorShader(0.1, 0.1, 0.15, 1.0),
]
Operators.create(TrueUP1D(), shaders)
