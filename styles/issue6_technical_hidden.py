"""Technical illustration, layer 1 of 2: hidden lines as dashes of little arrows.

The hidden lines (quantitative invisibility above 0) are chained along silhouettes, then cut
into short pieces at regular intervals with the two-predicate ``Operators.sequential_split``:
a piece starts every ``PERIOD`` pixels of curvilinear abscissa and stops ``DASH`` pixels later,
which leaves a gap between pieces. Each piece is drawn with linework's
``SkeletalStrokeShader`` using the built-in ``arrow`` definition, so the hidden lines read as
a dashed line of small arrows pointing along the chain.

Render the whole picture, from the repository root::

    linework render /work/ref/scenes/mech.json -s styles/issue6_technical_hidden.py \
        -s styles/issue6_technical_silhouettes.py -o docs/gallery/technical.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP1D,
    pyHigherLengthUP1D,
)
from freestyle.shaders import (
    ConstantColorShader,
    ConstantThicknessShader,
    SamplingShader,
    SkeletalStrokeShader,
)
from freestyle.types import Operators, UnaryPredicate0D

PERIOD = 20.0  # pixels from the start of one dash to the start of the next
DASH = 13.0  # pixels drawn
STEP = 1.0  # resampling step for the split, pixels


class AbscissaPhaseUP0D(UnaryPredicate0D):
    """True on the first sampled point past each ``offset + k * period`` of abscissa."""

    def __init__(self, period, offset, step):
        UnaryPredicate0D.__init__(self)
        self._period, self._offset, self._step = period, offset, step

    def __call__(self, inter):
        return (inter.t - self._offset) % self._period < self._step


hidden = NotUP1D(QuantitativeInvisibilityUP1D(0))
Operators.select(hidden)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(hidden))
Operators.sequential_split(
    AbscissaPhaseUP0D(PERIOD, 0.0, STEP), AbscissaPhaseUP0D(PERIOD, DASH, STEP), STEP
)
Operators.select(pyHigherLengthUP1D(DASH * 0.6))
shaders = [
    SamplingShader(1.0),
    ConstantThicknessShader(6.0),
    ConstantColorShader(0.2, 0.3, 0.55, 0.9),
    SkeletalStrokeShader("arrow", fit="stretch", colorize="tints"),
]
Operators.create(TrueUP1D(), shaders)
