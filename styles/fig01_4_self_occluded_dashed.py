"""Fig. 1, layer 4 of 5: self-occluded lines of the emphasised parts, dashed.

Grabli et al. (2004), Fig. 1: "lines delineating self-occluded parts of these objects are
drawn with dashed lines". The selection keeps the hidden lines of the block and the pulley
that their own object hides (``pyIsOccludedByItselfUP1D``); ``DashedLineShader``, defined
here, makes the dashes by clearing ``attribute.visible`` on every other span of the
curvilinear abscissa (the stroke is resampled first so that spans end close to where they
should).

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
from freestyle.types import Operators, StrokeShader

EMPHASISED = ("block", "pulley")


class DashedLineShader(StrokeShader):
    """Dashes: ``dash`` pixels drawn, ``gap`` pixels hidden, along the stroke.

    Parameters
    ----------
    dash, gap : float
        Lengths in pixels along the curvilinear abscissa.
    """

    def __init__(self, dash, gap):
        StrokeShader.__init__(self)
        self._dash = float(dash)
        self._period = float(dash) + float(gap)

    def shade(self, stroke):
        for sv in stroke:
            # a vertex hidden marks the segments around it hidden: gaps open where they fall
            if sv.curvilinear_abscissa % self._period > self._dash:
                sv.attribute.visible = False


self_occluded = AndUP1D(
    AndUP1D(ObjectNamesUP1D(EMPHASISED), NotUP1D(QuantitativeInvisibilityUP1D(0))),
    pyIsOccludedByItselfUP1D(),
)
Operators.select(self_occluded)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(self_occluded))
shaders = [
    SamplingShader(1.5),
    ConstantThicknessShader(1.5),
    ConstantColorShader(0.15, 0.15, 0.2, 1.0),
    DashedLineShader(7, 5),
]
Operators.create(TrueUP1D(), shaders)
