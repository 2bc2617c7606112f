"""Figs. 4-5, module 1 of 3: the external contour with a calligraphic thickness.

Grabli et al. (2004), §2.2 and Figs. 4-5: "the first module selects edges on the external
contour of the drawing, chains all edges on the external contour, assigns a calligraphic
(direction-dependent) thickness". The chaining (``ChainPredicateIterator`` with the
external-contour predicate) goes on through the contour whatever the object or nature; the
``CalligraphicShader`` makes the stroke thickest where it runs across a nib held at 45°.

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

from freestyle.chainingiterators import ChainPredicateIterator
from freestyle.predicates import (
    AndUP1D,
    ExternalContourUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueBP1D,
    TrueUP1D,
)
from freestyle.shaders import (
    BezierCurveShader,
    CalligraphicShader,
    ConstantColorShader,
    SamplingShader,
)
from freestyle.types import Operators
from mathutils import Vector

contour = AndUP1D(QuantitativeInvisibilityUP1D(0), ExternalContourUP1D())
Operators.select(contour)
Operators.bidirectional_chain(ChainPredicateIterator(contour, TrueBP1D()), NotUP1D(contour))
shaders = [
    SamplingShader(2),
    BezierCurveShader(2),
    # the calligraphic shader colours the stroke black (and white where clamped): colour after
    CalligraphicShader(1.5, 9.0, Vector((1.0, 1.0)), False),
    ConstantColorShader(0.05, 0.05, 0.1, 1.0),
]
Operators.create(TrueUP1D(), shaders)
