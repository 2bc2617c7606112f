"""Fig. 8: several overlapping strokes per chain, for a sketchy building.

Grabli et al. (2004), §3.1 and Fig. 8: a chain "might be depicted with multiple strokes of
smaller size". The visible lines of the engine are chained along silhouettes and creases,
then ``sequential_split`` with ``EveryUP0D(45)``, a user predicate defined here, cuts each
chain every 45 pixels of curvilinear abscissa (the parameter intervals are regular in
length, whatever the chain). Each piece becomes one stroke: stretched 6 pixels past both of
its ends so that neighbours overlap as a hand's repeated short strokes do, displaced a
little by noise, tapered at both ends, in a pencil grey.

Render (from the repository root, after ``python examples/make_scenes.py /tmp/lw_scenes``)::

    linework render /tmp/lw_scenes/engine.json -s styles/fig08_strokes_per_chain.py \
        -o docs/figures/fig08_strokes_per_chain.png
"""

from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import (
    BackboneStretcherShader,
    ConstantColorShader,
    SamplingShader,
    SpatialNoiseShader,
    pyNonLinearVaryingThicknessShader,
)
from freestyle.types import Interface0DIterator, Operators, UnaryPredicate0D


class EveryUP0D(UnaryPredicate0D):
    """True where the curvilinear abscissa passes ``offset`` plus a multiple of ``period``.

    The abscissa (``Interface0DIterator.t``, pixels from the chain's start) is compared
    with the previous point's: the predicate holds at the first point past each mark.

    Parameters
    ----------
    period, offset : float
        Pixels.
    """

    def __init__(self, period, offset=0.0):
        UnaryPredicate0D.__init__(self)
        self._period = float(period)
        self._offset = float(offset)

    def _mark(self, t):
        return (t - self._offset) // self._period

    def __call__(self, inter):
        if inter.is_begin:
            return False
        before = Interface0DIterator(inter)  # a copy, moved one point back
        before.decrement()
        return self._mark(inter.t) != self._mark(before.t)


visible = QuantitativeInvisibilityUP1D(0)
Operators.select(visible)
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(visible))
# a cut every 45 px along each chain (sampled every 2 px to find the cuts)
Operators.sequential_split(EveryUP0D(45), 2)
shaders = [
    SamplingShader(2),
    BackboneStretcherShader(6),
    SpatialNoiseShader(2.5, 60, 2, True, True),
    pyNonLinearVaryingThicknessShader(0.4, 2.2, 0.7),
    ConstantColorShader(0.2, 0.2, 0.25, 0.85),
]
Operators.create(TrueUP1D(), shaders)
